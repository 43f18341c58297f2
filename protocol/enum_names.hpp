// Names of enums, written once.
//
// Two kinds of enum have names:
// - the constants declared in the .lcm files (mission_state_t, rtk_fix_t, ...): their names come
//   from the generated tables (constant_name, constant_value, name_of);
// - Aerie's own C++ enums, declared with AERIE_ENUM (namespace scope) or AERIE_NESTED_ENUM (inside
//   a class): the enumerators are written once, and each name is derived from its enumerator at
//   compile time, kCamelCase -> CAMEL_CASE (kWaitingToReconnect -> "WAITING_TO_RECONNECT"). The
//   macro defines the enum class (enumerators 0, 1, 2, ... in order; explicit values are refused
//   at compile time), name_of(value) and enum_names(value) (every name, in order).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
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

}  // namespace aerie

// For the enum types (mission_state_t, rtk_fix_t, ...): the name of their value. Declared in the
// messages' namespace so that argument-dependent lookup finds it from any namespace, also where a
// local name_of (an AERIE_ENUM's) hides aerie::name_of.
namespace aerie_msgs {
template <class T>
requires requires(T e) { e.value; }
std::string name_of(const T& e) { return ::aerie::constant_name<T>(e.value); }
}  // namespace aerie_msgs

namespace aerie {

using aerie_msgs::name_of;

namespace detail {

// A string literal as a template argument.
template <std::size_t N>
struct EnumeratorList {
  char text[N]{};
  constexpr EnumeratorList(const char (&s)[N]) {  // NOLINT: implicit by design
    for (std::size_t i = 0; i < N; ++i) text[i] = s[i];
  }
};

constexpr bool is_upper(char c) { return c >= 'A' && c <= 'Z'; }
constexpr bool is_lower_or_digit(char c) {
  return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
}
constexpr bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

// The names of "kOne, kTwoWords" as "ONE", "TWO_WORDS", in one buffer with offsets.
template <std::size_t N, std::size_t Count>
struct EnumNameTable {
  std::array<char, 2 * N> chars{};
  std::array<std::size_t, Count + 1> offsets{};
  constexpr std::array<std::string_view, Count> views() const {
    std::array<std::string_view, Count> v{};
    for (std::size_t i = 0; i < Count; ++i)
      v[i] = std::string_view(chars.data() + offsets[i], offsets[i + 1] - offsets[i]);
    return v;
  }
};

template <std::size_t N>
constexpr std::size_t count_enumerators(const EnumeratorList<N>& list) {
  std::size_t count = 1;
  for (std::size_t i = 0; i + 1 < N; ++i) count += list.text[i] == ',' ? 1 : 0;
  return count;
}

template <std::size_t N, std::size_t Count>
constexpr EnumNameTable<N, Count> make_enum_names(const EnumeratorList<N>& list) {
  EnumNameTable<N, Count> t{};
  std::size_t out = 0, name = 0, i = 0;
  const auto end = N - 1;  // the terminating NUL
  while (name < Count) {
    while (i < end && is_space(list.text[i])) ++i;
    // "Enumerator names start with k" is the project's style; the k is not part of the name.
    if (i + 1 < end && list.text[i] == 'k' && is_upper(list.text[i + 1])) ++i;
    t.offsets[name] = out;
    bool previous_lower = false;
    for (; i < end && list.text[i] != ',' && !is_space(list.text[i]); ++i) {
      const char c = list.text[i];
      if (c == '=') throw "AERIE_ENUM: enumerators take no explicit values";
      if (is_upper(c) && previous_lower) t.chars[out++] = '_';
      t.chars[out++] = c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
      previous_lower = is_lower_or_digit(c);
    }
    while (i < end && is_space(list.text[i])) ++i;
    if (i < end && list.text[i] == '=') throw "AERIE_ENUM: enumerators take no explicit values";
    if (i < end && list.text[i] == ',') ++i;
    ++name;
  }
  t.offsets[Count] = out;
  return t;
}

template <EnumeratorList L>
inline constexpr auto enum_name_table = make_enum_names<sizeof(L.text), count_enumerators(L)>(L);

template <EnumeratorList L>
inline constexpr auto enum_name_views = enum_name_table<L>.views();

}  // namespace detail

// The enum whose name is `name` among `names` (as enum_names returns them), if any.
template <class E>
std::optional<E> enum_from_name(std::string_view name) {
  const auto names = enum_names(E{});
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<E>(i);
  return std::nullopt;
}

}  // namespace aerie

#define AERIE_ENUM_FUNCTIONS_(specifier, Name, ...)                    \
  specifier std::span<const std::string_view> enum_names(Name) {       \
    return ::aerie::detail::enum_name_views<#__VA_ARGS__>;             \
  }                                                                    \
  specifier std::string_view name_of(Name value) {                     \
    const auto names = ::aerie::detail::enum_name_views<#__VA_ARGS__>; \
    const auto i = static_cast<std::size_t>(value);                    \
    return i < names.size() ? names[i] : std::string_view("?");        \
  }

// enum class Name : Underlying { enumerators... } with name_of and enum_names, at namespace scope.
#define AERIE_ENUM(Name, Underlying, ...)          \
  enum class Name : Underlying { __VA_ARGS__ };    \
  AERIE_ENUM_FUNCTIONS_(inline, Name, __VA_ARGS__) \
  static_assert(true)

// The same inside a class (name_of and enum_names are found by argument-dependent lookup).
#define AERIE_NESTED_ENUM(Name, Underlying, ...)   \
  enum class Name : Underlying { __VA_ARGS__ };    \
  AERIE_ENUM_FUNCTIONS_(friend, Name, __VA_ARGS__) \
  static_assert(true)
