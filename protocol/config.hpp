// YAML configuration with errors a user can act on: every error names the file, the line and
// column, and the key (as a dotted path, "fleet.agents[2].altitude_m"); keys nobody asked for are
// refused, so a typo never silently falls back to a default. protocol/params.hpp declares
// parameters on top of it (type, unit, range, description) and binds them to plain structs.
//
//   aerie::Config cfg = aerie::Config::load("fleet.yaml");
//   double fov = cfg.get_or<double>("fov_deg", 90.0);
//   for (const aerie::Config& a : cfg.children("agents")) a.get<int>("id");
//   cfg.reject_unknown();  // throws for the first key not read above
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/input_error.hpp"

namespace aerie {

class ConfigError : public InputError {
 public:
  ConfigError(std::string source, int line, int column, std::string key, std::string what);
  const std::string& source() const { return source_; }
  int line() const { return line_; }      // 1-based; 0 when unknown
  int column() const { return column_; }  // 1-based; 0 when unknown
  const std::string& key() const { return key_; }

 private:
  std::string source_;
  int line_;
  int column_;
  std::string key_;
};

class Config {
 public:
  // @throws ConfigError for a missing or unreadable file, a YAML syntax error, or a document
  //         whose top level is not a map.
  static Config load(const std::filesystem::path& file);
  // As load(), from text; `source` names it in errors.
  static Config parse(const std::string& text, const std::string& source);

  bool has(std::string_view key) const;

  // The value at `key`, converted to T (bool, integers, double, std::string, or std::vector of
  // those). @throws ConfigError when the key is missing, has no value, or does not convert.
  template <class T>
  T get(std::string_view key) const {
    const YAML::Node n = value(key);
    return convert<T>(n, key);
  }

  template <class T>
  T get_or(std::string_view key, T fallback) const {
    if (!has(key)) return fallback;
    return get<T>(key);
  }

  // The map at `key`. @throws ConfigError when missing or not a map.
  Config child(std::string_view key) const;
  std::optional<Config> child_if(std::string_view key) const;
  // The maps of the sequence at `key`. @throws ConfigError when missing, not a sequence, or an
  // item is not a map.
  std::vector<Config> children(std::string_view key) const;

  // @throws ConfigError naming the first key, in this map and the maps read through child() and
  // children(), that nothing asked for; the message lists the valid keys of its map: every key
  // asked for there (through has(), get(), child(), ...), whether the file gives it or not.
  void reject_unknown() const;

  // A ConfigError at `key` (or at this map if `key` is empty), for the caller's own checks of
  // a value ("must be positive").
  ConfigError error(std::string_view key, const std::string& what) const;

  const std::string& source() const { return doc_->source; }
  const std::string& path() const { return path_; }

 private:
  struct Doc {
    std::string source;
    std::set<std::string> read;        // full paths asked for
    std::set<std::string> structured;  // full paths read as maps or sequences of maps
  };
  Config(std::shared_ptr<Doc> doc, YAML::Node node, std::string path);
  std::string full(std::string_view key) const;
  YAML::Node value(std::string_view key) const;
  void check_unknown(const YAML::Node& node, const std::string& path) const;
  ConfigError error_at(const YAML::Node& node, const std::string& key,
                       const std::string& what) const;

  template <class T>
  T convert(const YAML::Node& n, std::string_view key) const {
    try {
      return n.as<T>();
    } catch (const YAML::Exception&) {
      throw error_at(n, full(key), "expected " + type_name<T>() + ", got '" + text_of(n) + "'");
    }
  }
  template <class T>
  static std::string type_name();
  static std::string text_of(const YAML::Node& n);

  std::shared_ptr<Doc> doc_;
  YAML::Node node_;
  std::string path_;
};

template <>
std::string Config::type_name<bool>();
template <>
std::string Config::type_name<int>();
template <>
std::string Config::type_name<std::int64_t>();
template <>
std::string Config::type_name<std::uint32_t>();
template <>
std::string Config::type_name<double>();
template <>
std::string Config::type_name<std::string>();
template <>
std::string Config::type_name<std::vector<double>>();
template <>
std::string Config::type_name<std::vector<int>>();
template <>
std::string Config::type_name<std::vector<std::string>>();
template <>
std::string Config::type_name<std::vector<std::vector<double>>>();

}  // namespace aerie
