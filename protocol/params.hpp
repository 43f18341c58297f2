// Parameters declared once, as a table: each with its dotted YAML name, type, unit, range and a
// one-sentence description, bound to a field of a plain config struct. The table reads a YAML
// file over the struct (through aerie::Config, so every error is `file:line:col: key '...':
// what is wrong`), refuses unknown keys listing the valid keys of their map, refuses values of
// the wrong type or out of range, and prints its own documentation. The default of a parameter
// is the struct's member initialiser: it is written once, there.
//
//   params::Table<ControllerConfig> t;
//   t.add("mpc.horizon_s", "s", params::Range::between(0.1, 10), "Prediction horizon.",
//         &ControllerConfig::horizon_s);
//   ControllerConfig c = t.load("controller.yaml");  // keys the file omits keep their defaults
//   params::print_table(std::cout, t.specs());
//
// Loaders that cannot be a table (lists of maps, presets, values that depend on each other) can
// still document their keys as a list of Spec and print it with print_table().
#pragma once

#include <charconv>
#include <filesystem>
#include <functional>
#include <limits>
#include <optional>
#include <ostream>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "protocol/config.hpp"
#include "protocol/time.hpp"

namespace aerie::params {

// What the documentation shows of one parameter (or one key of a file).
struct Spec {
  std::string name;           // dotted YAML path; "[]" stands for every item of a list
  std::string type;           // real, integer, bool, string, real[3], list, map, ...
  std::string unit;           // SI unit, "-" for none
  std::string default_value;  // as a file would give it; empty when there is none
  std::string range;          // "0.1 .. 10", "> 0", "ch3 | ch1"; "any" when unbounded
  std::string description;    // one sentence
};

// A Markdown table with the columns name, type, unit, default, range, description.
void print_table(std::ostream& out, std::span<const Spec> specs);

// Shortest text that reads back to the same double ("0.1", "1e-07", "30").
std::string format_number(double v);
// A YAML flow list of such numbers: "[0.0049, 0.0049, 0.01]".
std::string format_list(std::span<const double> v);

// The closed or open interval a numeric parameter (every element of a vector one) must lie in.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;  // min itself is excluded
  bool max_open = false;

  static Range any() { return {}; }
  static Range between(double lo, double hi) { return {lo, hi, false, false}; }
  static Range positive() { return {0, std::numeric_limits<double>::infinity(), true, false}; }
  static Range at_least(double lo) { return {lo, std::numeric_limits<double>::infinity()}; }
  bool contains(double v) const;
  std::string text() const;
};

// How a field type is read, checked and shown. Specialise it for further field types.
template <class V>
struct Value;

template <>
struct Value<double> {
  static std::string type() { return "real"; }
  static double read(const Config& c, std::string_view key) { return c.get<double>(key); }
  static std::vector<double> numbers(double v) { return {v}; }
  static std::string show(double v) { return format_number(v); }
};

template <>
struct Value<int> {
  static std::string type() { return "integer"; }
  static int read(const Config& c, std::string_view key) { return c.get<int>(key); }
  static std::vector<double> numbers(int v) { return {static_cast<double>(v)}; }
  static std::string show(int v) { return std::to_string(v); }
};

template <>
struct Value<bool> {
  static std::string type() { return "bool"; }
  static bool read(const Config& c, std::string_view key) { return c.get<bool>(key); }
  static std::vector<double> numbers(bool) { return {}; }
  static std::string show(bool v) { return v ? "true" : "false"; }
};

template <>
struct Value<std::string> {
  static std::string type() { return "string"; }
  static std::string read(const Config& c, std::string_view key) { return c.get<std::string>(key); }
  static std::vector<double> numbers(const std::string&) { return {}; }
  static std::string show(const std::string& v) { return v; }
};

// A Duration is written in seconds.
template <>
struct Value<Duration> {
  static std::string type() { return "real"; }
  static Duration read(const Config& c, std::string_view key) {
    return from_seconds(c.get<double>(key));
  }
  static std::vector<double> numbers(Duration v) { return {to_seconds(v)}; }
  static std::string show(Duration v) { return format_number(to_seconds(v)); }
};

namespace detail {
template <class Obj, class M, class... Rest>
auto& follow(Obj& o, M m, Rest... rest) {
  if constexpr (sizeof...(Rest) == 0)
    return o.*m;
  else
    return follow(o.*m, rest...);
}
}  // namespace detail

template <class T>
class Table {
 public:
  // Declares parameter `name` (dotted: "control.mpc.horizon_s"), bound to the field reached from
  // T through the member pointers `path` (&AgentConfig::control, &ControllerConfig::horizon_s).
  // @throws std::invalid_argument for a name declared twice, or one that is also a section.
  template <class... Members>
  Table& add(std::string name, std::string unit, Range range, std::string description,
             Members... path) {
    using V = std::remove_cvref_t<decltype(detail::follow(std::declval<T&>(), path...))>;
    Entry e;
    e.spec = Spec{name, Value<V>::type(), std::move(unit), {}, {}, std::move(description)};
    e.range = range;
    e.read = [range, path...](const Config& section, std::string_view key, T& values) {
      const V v = Value<V>::read(section, key);
      for (double x : Value<V>::numbers(v)) {
        if (!range.contains(x)) {
          std::string what = Value<V>::show(v);
          what += " is out of range (";
          what += range.text();
          what += ')';
          throw section.error(key, what);
        }
      }
      detail::follow(values, path...) = v;
    };
    e.show = [path...](const T& values) {
      return Value<V>::show(detail::follow(const_cast<T&>(values), path...));
    };
    declare(std::move(e));
    return *this;
  }

  // Every parameter the file gives replaces its field in `values`; the others keep theirs.
  // @throws ConfigError for a key no parameter has (listing the valid keys of its map), a value
  //         of the wrong type or out of range, a section that is not a map.
  void apply(const Config& file, T& values) const {
    for (const Entry& e : entries_) read_at(file, e.spec.name, e, values);
    file.reject_unknown();
  }

  // apply() on a file over `values`. @throws ConfigError as apply(), or when the file cannot be
  // read or parsed.
  T load(const std::filesystem::path& file, T values = T{}) const {
    apply(Config::load(file), values);
    return values;
  }

  // The documentation, with the defaults of `values`.
  std::vector<Spec> specs(const T& values = T{}) const {
    std::vector<Spec> out;
    for (const Entry& e : entries_) {
      Spec s = e.spec;
      s.default_value = e.show(values);
      s.range = e.range.text();
      out.push_back(std::move(s));
    }
    return out;
  }

  // A YAML file setting every parameter to its value in `values`, each with its description,
  // unit and range as a comment.
  std::string yaml(const T& values = T{}) const;

  std::size_t size() const { return entries_.size(); }

 private:
  struct Entry {
    Spec spec;
    Range range;
    std::function<void(const Config&, std::string_view, T&)> read;
    std::function<std::string(const T&)> show;
  };
  void declare(Entry e);
  // Reads `e` at the rest of its dotted `name` below `section`, if the file gives it.
  static void read_at(const Config& section, std::string_view name, const Entry& e, T& values) {
    const std::size_t dot = name.find('.');
    if (dot == std::string_view::npos) {
      if (section.has(name)) e.read(section, name, values);
    } else if (const std::optional<Config> inner = section.child_if(name.substr(0, dot))) {
      read_at(*inner, name.substr(dot + 1), e, values);
    }
  }

  std::vector<Entry> entries_;
};

// The YAML text of `specs` with their defaults (names nested by their dots, in declaration
// order; a section is written where its first parameter is).
std::string yaml_of(std::span<const Spec> specs);
// @throws std::invalid_argument when `name` is already declared in `specs`, or one of them is a
//         section of the other.
void check_new_name(std::span<const Spec> specs, const std::string& name);

template <class T>
std::string Table<T>::yaml(const T& values) const {
  const std::vector<Spec> s = specs(values);
  return yaml_of(s);
}

template <class T>
void Table<T>::declare(Entry e) {
  std::vector<Spec> names;
  for (const Entry& x : entries_) names.push_back(x.spec);
  check_new_name(names, e.spec.name);
  entries_.push_back(std::move(e));
}

}  // namespace aerie::params
