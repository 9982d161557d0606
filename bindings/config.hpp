// SPDX-License-Identifier: Apache-2.0
// Config structs in Python from their field tables: one attribute per field (with its doc),
// keyword construction (nested sections as config objects or dicts), and a repr that lists
// every field.
#pragma once

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include "agronav/core/fields.hpp"
#include "common.hpp"

namespace agronav::py_bindings {

template <typename C>
void set_fields(C* config, const py::dict& values, const std::string& where);

/// Sets one field of *config by name from a Python value (a dict for a nested section). The value
/// goes through the bound attribute, so that one rebound with its own conversion (a polygon as a
/// (K, 2) array) converts the same way here.
template <typename C>
void set_field(C* config, const std::string& key, const py::handle& value,
               const std::string& where) {
  bool known = false;
  for_each_field<C>([&](const auto& f) {
    if (key != f.name) return;
    known = true;
    if constexpr (has_fields_v<field_type<decltype(f)>>) {
      if (py::isinstance<py::dict>(value)) {
        set_fields(&(config->*(f.member)), value.cast<py::dict>(), where + "." + key);
        return;
      }
    }
    try {
      py::cast(config, py::return_value_policy::reference).attr(f.name) = value;
    } catch (const py::error_already_set& e) {
      if (!e.matches(PyExc_TypeError)) throw;
      throw std::invalid_argument(where + "." + key + ": cannot take " +
                                  std::string(py::str(py::repr(value))));
    }
  });
  if (!known) {
    std::vector<std::string> names;
    for_each_field<C>([&](const auto& f) { names.emplace_back(f.name); });
    throw std::invalid_argument(where + ": unknown setting '" + key + "'" +
                                did_you_mean(key, names));
  }
}

template <typename C>
void set_fields(C* config, const py::dict& values, const std::string& where) {
  for (const auto& kv : values) {
    set_field(config, py::cast<std::string>(kv.first), kv.second, where);
  }
}

/// "Name(a=1.0, b=True, nested=Other(...))" from the bound attributes of `self`, in table order.
template <typename C>
std::string config_repr(const py::object& self) {
  std::string out = std::string(ConfigFields<C>::name) + "(";
  bool first = true;
  for_each_field<C>([&](const auto& f) {
    out += (first ? "" : ", ") + std::string(f.name) + "=" +
           std::string(py::str(py::repr(self.attr(f.name))));
    first = false;
  });
  return out + ")";
}

/// The doc of field `name` of C, for an attribute bound again by hand.
template <typename C>
const char* field_doc(const std::string& name) {
  const char* doc = nullptr;
  for_each_field<C>([&](const auto& f) {
    if (name == f.name) doc = f.doc;
  });
  if (doc == nullptr) throw std::logic_error(name + " is no field of " + ConfigFields<C>::name);
  return doc;
}

/// Binds config C under its table's name: C(**settings), one read-write attribute per field,
/// __repr__ and copies. An attribute that needs its own conversion (a polygon as a (K, 2) array)
/// may be bound again on the returned class: keywords and repr go through it.
template <typename C>
py::class_<C> bind_config(py::module_& m, const char* doc) {
  py::class_<C> cls(m, ConfigFields<C>::name, doc);
  cls.def(py::init([](const py::KWArgs<py::object>& kw) {
            C c;
            set_fields(&c, kw, ConfigFields<C>::name);
            return c;
          }),
          "Defaults from C++; keyword arguments override fields by name (a nested section "
          "takes its config object or a dict).");
  for_each_field<C>([&](const auto& f) { cls.def_readwrite(f.name, f.member, f.doc); });
  cls.def("__repr__", [](const py::object& self) { return config_repr<C>(self); });
  cls.def("__copy__", [](const C& c) { return C(c); });
  cls.def("__deepcopy__", [](const C& c, const py::dict&) { return C(c); }, py::arg("memo"));
  return cls;
}

/// Names of the read-write attributes of a bound class, in the order they were bound.
inline std::vector<std::string> attribute_names(const py::handle& type) {
  std::vector<std::string> names;
  const auto property = py::module_::import("builtins").attr("property");
  for (const auto& kv : type.attr("__dict__").attr("items")()) {
    const auto item = kv.cast<py::tuple>();
    const auto name = item[0].cast<std::string>();
    if (name.rfind('_', 0) != 0 && py::isinstance(item[1], property) &&
        !item[1].attr("fset").is_none()) {
      names.push_back(name);
    }
  }
  return names;
}

/// Sets attributes of the bound object `view` by name (a dict sets a nested config's own
/// attributes); an unknown name or a value of the wrong type raises ValueError naming it.
inline void set_attributes(const py::object& view, const py::dict& values,
                           const std::string& where) {
  const auto names = attribute_names(py::type::of(view));
  for (const auto& kv : values) {
    const auto key = py::cast<std::string>(kv.first);
    if (std::find(names.begin(), names.end(), key) == names.end()) {
      throw std::invalid_argument(where + ": unknown setting '" + key + "'" +
                                  did_you_mean(key, names));
    }
    const py::object current = view.attr(key.c_str());
    if (py::isinstance<py::dict>(kv.second) && !attribute_names(py::type::of(current)).empty()) {
      set_attributes(current, kv.second.cast<py::dict>(), where + "." + key);
      continue;
    }
    try {
      view.attr(key.c_str()) = kv.second;
    } catch (const py::error_already_set& e) {
      if (!e.matches(PyExc_TypeError)) throw;
      throw std::invalid_argument(where + "." + key + ": cannot take " +
                                  std::string(py::str(py::repr(kv.second))));
    }
  }
}

/// "Name(a=1.0, b=True, nested=Other(...))" from the bound attributes of `self`.
inline std::string attributes_repr(const py::object& self) {
  const auto type = py::type::of(self);
  std::string out = type.attr("__name__").cast<std::string>() + "(";
  bool first = true;
  for (const auto& name : attribute_names(type)) {
    out += (first ? "" : ", ") + name + "=" +
           std::string(py::str(py::repr(self.attr(name.c_str()))));
    first = false;
  }
  return out + ")";
}

/// For a config bound by hand (def_readwrite, def_property): C(**settings) over the defaults from
/// C++, and a repr that lists every attribute. Call it after the attributes are bound.
template <typename C, typename... Options>
void def_attribute_config(py::class_<C, Options...>& cls) {
  const std::string name = cls.attr("__name__").template cast<std::string>();
  cls.def(py::init([name](const py::KWArgs<py::object>& kw) {
            C c;
            set_attributes(py::cast(&c, py::return_value_policy::reference), kw, name);
            return c;
          }),
          "Defaults from C++; keyword arguments override attributes by name (a nested config "
          "takes its config object or a dict).");
  cls.def("__repr__", [](const py::object& self) { return attributes_repr(self); });
}

}  // namespace agronav::py_bindings
