// Names of the constants declared in the .lcm files, taken from the generated tables, so an enum
// and its names are written once (in the .lcm file).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "aerie_msgs/all_types.hpp"

namespace aerie {

// The name of the first constant of T equal to `value` whose name starts with `prefix`, or
// "UNKNOWN(value)".
template <class T>
std::string constant_name(std::int64_t value, std::string_view prefix = {}) {
  for (const auto& c : aerie_msgs::Constants<T>::entries) {
    if (c.value == value && c.name.starts_with(prefix)) return std::string(c.name);
  }
  return "UNKNOWN(" + std::to_string(value) + ")";
}

// The value of T's constant called `name`, if there is one.
template <class T>
std::optional<std::int64_t> constant_value(std::string_view name) {
  for (const auto& c : aerie_msgs::Constants<T>::entries) {
    if (c.name == name) return c.value;
  }
  return std::nullopt;
}

// For the enum types (mission_state_t, rtk_fix_t, ...): the name of their value.
template <class T>
requires requires(T e) { e.value; }
std::string name_of(const T& e) { return constant_name<T>(e.value); }

}  // namespace aerie
