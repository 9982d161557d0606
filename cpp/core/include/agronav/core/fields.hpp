// SPDX-License-Identifier: Apache-2.0
// Field tables of config structs: each config names its members once (name, member pointer, what
// it means with its unit, and for a number the range it must lie in), and that one table drives
// YAML reading and writing, range validation, the Python attributes, keyword construction and
// repr. A struct member holding another config is a nested section.
#pragma once

#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace agronav {

/// The closed interval a number must lie in; unbounded unless given.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  /// False for NaN.
  constexpr bool contains(double v) const { return v >= lo && v <= hi; }
};

/// One member of config C.
template <typename C, typename T>
struct Field {
  using type = T;
  const char* name;
  T C::*member;
  const char* doc;
  Range range;  ///< the values that mean something (numbers); the config's reader checks it
};

template <typename C, typename T>
constexpr Field<C, T> field(const char* name, T C::*member, const char* doc, Range range = {}) {
  return {name, member, doc, range};
}

/// The member type of field `f`: `field_type<decltype(f)>`.
template <typename F>
using field_type = typename std::decay_t<F>::type;

/// Specialised for each config struct C with `static constexpr const char* name` and
/// `static constexpr auto fields = std::make_tuple(field(...), ...)`, in dump order.
template <typename C>
struct ConfigFields;

/// True for a type that has a field table (a nested config section).
template <typename T, typename = void>
struct has_fields : std::false_type {};
template <typename T>
struct has_fields<T, std::void_t<decltype(ConfigFields<T>::fields)>> : std::true_type {};
template <typename T>
inline constexpr bool has_fields_v = has_fields<T>::value;

/// Calls f(field) for every field of C, in table order.
template <typename C, typename F>
void for_each_field(F&& f) {
  std::apply([&](const auto&... fs) { (f(fs), ...); }, ConfigFields<C>::fields);
}

/// " (did you mean 'x'?)" for the candidate closest to `name` by edit distance (a prefix counts
/// as close), or "" when none is close.
std::string did_you_mean(const std::string& name, const std::vector<std::string>& candidates);

}  // namespace agronav
