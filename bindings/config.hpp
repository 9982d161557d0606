// SPDX-License-Identifier: Apache-2.0
// Config structs in Python from their field tables: one attribute per field (with its doc),
// keyword construction (nested sections as config objects or dicts), and a repr that lists
// every field.
#pragma once

#include <string>
#include <vector>

#include "agronav/core/fields.hpp"
#include "common.hpp"

namespace agronav::py_bindings {

template <typename C>
void set_fields(C* config, const py::dict& values, const std::string& where);

/// Sets one field of *config by name from a Python value (a dict for a nested section).
template <typename C>
void set_field(C* config, const std::string& key, const py::handle& value,
               const std::string& where) {
  bool known = false;
  for_each_field<C>([&](const auto& f) {
    if (key != f.name) return;
    known = true;
    using T = std::remove_reference_t<decltype(config->*(f.member))>;
    if constexpr (has_fields_v<T>) {
      if (py::isinstance<py::dict>(value)) {
        set_fields(&(config->*(f.member)), value.cast<py::dict>(), where + "." + key);
        return;
      }
    }
    try {
      config->*(f.member) = value.cast<T>();
    } catch (const py::cast_error&) {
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

/// "Name(a=1.0, b=True, nested=Other(...))".
template <typename C>
std::string config_repr(const C& c) {
  std::string out = std::string(ConfigFields<C>::name) + "(";
  bool first = true;
  for_each_field<C>([&](const auto& f) {
    out += (first ? "" : ", ") + std::string(f.name) + "=";
    using T = std::remove_cv_t<std::remove_reference_t<decltype(c.*(f.member))>>;
    if constexpr (has_fields_v<T>) {
      out += config_repr(c.*(f.member));
    } else {
      out += std::string(py::str(py::repr(py::cast(c.*(f.member)))));
    }
    first = false;
  });
  return out + ")";
}

/// Binds config C under its table's name: C(**settings), one read-write attribute per field,
/// __repr__ and value equality of the fields.
template <typename C>
py::class_<C> bind_config(py::module_& m, const char* doc) {
  py::class_<C> cls(m, ConfigFields<C>::name, doc);
  cls.def(py::init([](const py::kwargs& kw) {
            C c;
            set_fields(&c, kw, ConfigFields<C>::name);
            return c;
          }),
          "Defaults from C++; keyword arguments override fields by name (a nested section "
          "takes its config object or a dict).");
  for_each_field<C>([&](const auto& f) { cls.def_readwrite(f.name, f.member, f.doc); });
  cls.def("__repr__", &config_repr<C>);
  cls.def("__copy__", [](const C& c) { return C(c); });
  cls.def("__deepcopy__", [](const C& c, const py::dict&) { return C(c); }, py::arg("memo"));
  return cls;
}

}  // namespace agronav::py_bindings
