#include "protocol/config.hpp"

#include "protocol/bounded_read.hpp"

#include <cstdint>
#include <fstream>
#include <sstream>

namespace aerie {
namespace {

std::string format(const std::string& source, int line, int column, const std::string& key,
                   const std::string& what) {
  std::ostringstream s;
  s << source;
  if (line > 0) s << ':' << line << ':' << column;
  s << ": ";
  if (!key.empty()) s << "key '" << key << "': ";
  s << what;
  return s.str();
}

}  // namespace

ConfigError::ConfigError(std::string source, int line, int column, std::string key,
                         std::string what)
    : InputError(format(source, line, column, key, what)),
      source_(std::move(source)),
      line_(line),
      column_(column),
      key_(std::move(key)) {}

Config::Config(std::shared_ptr<Doc> doc, YAML::Node node, std::string path)
    : doc_(std::move(doc)), node_(std::move(node)), path_(std::move(path)) {}

Config Config::parse(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source, e.mark.line + 1, e.mark.column + 1, "", e.msg);
  }
  if (!root.IsMap()) {
    throw ConfigError(source, root.IsDefined() && !root.IsNull() ? root.Mark().line + 1 : 0,
                      root.IsDefined() && !root.IsNull() ? root.Mark().column + 1 : 0, "",
                      "the document must be a map of keys");
  }
  auto doc = std::make_shared<Doc>();
  doc->source = source;
  return Config(std::move(doc), root, "");
}

Config Config::load(const std::filesystem::path& file) {
  std::string text;
  try {
    text = read_file_at_most(file, kMaxConfigFileBytes);
  } catch (const FileReadError& e) {
    // The error names the file already; ConfigError puts it first again.
    const std::string what = e.what();
    const std::string prefix = file.string() + ": ";
    throw ConfigError(file.string(), 0, 0, "",
                      what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what);
  }
  return parse(text, file.string());
}

std::string Config::full(std::string_view key) const {
  if (path_.empty()) return std::string(key);
  if (key.empty()) return path_;
  return path_ + "." + std::string(key);
}

bool Config::has(std::string_view key) const {
  doc_->read.insert(full(key));
  const YAML::Node n = node_[std::string(key)];
  return n.IsDefined() && !n.IsNull();
}

ConfigError Config::error_at(const YAML::Node& node, const std::string& key,
                             const std::string& what) const {
  const YAML::Mark m = node.Mark();
  const bool known = !m.is_null();
  return ConfigError(doc_->source, known ? m.line + 1 : 0, known ? m.column + 1 : 0, key, what);
}

ConfigError Config::error(std::string_view key, const std::string& what) const {
  if (!key.empty()) {
    const YAML::Node n = node_[std::string(key)];
    if (n.IsDefined()) return error_at(n, full(key), what);
  }
  return error_at(node_, full(key), what);
}

YAML::Node Config::value(std::string_view key) const {
  doc_->read.insert(full(key));
  const YAML::Node n = node_[std::string(key)];
  if (!n.IsDefined()) throw error_at(node_, full(key), "missing");
  if (n.IsNull()) throw error_at(n, full(key), "has no value");
  return n;
}

Config Config::child(std::string_view key) const {
  const YAML::Node n = value(key);
  if (!n.IsMap()) throw error_at(n, full(key), "expected a map of keys");
  doc_->structured.insert(full(key));
  return Config(doc_, n, full(key));
}

std::optional<Config> Config::child_if(std::string_view key) const {
  if (!has(key)) return std::nullopt;
  return child(key);
}

std::vector<Config> Config::children(std::string_view key) const {
  const YAML::Node n = value(key);
  if (!n.IsSequence()) throw error_at(n, full(key), "expected a list");
  doc_->structured.insert(full(key));
  std::vector<Config> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    const std::string p = full(key) + "[" + std::to_string(i) + "]";
    if (!n[i].IsMap()) throw error_at(n[i], p, "expected a map of keys");
    doc_->read.insert(p);
    doc_->structured.insert(p);
    out.push_back(Config(doc_, n[i], p));
  }
  return out;
}

void Config::check_unknown(const YAML::Node& node, const std::string& path) const {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar())  // a list or map as a key ({[1, 2]: x}): no key can match it
        throw error_at(kv.first, path, "a key must be a name, not " + text_of(kv.first));
      const std::string k = kv.first.Scalar();
      const std::string p = path.empty() ? k : path + "." + k;
      if (!doc_->read.contains(p)) {
        const std::string prefix = path.empty() ? "" : path + ".";
        std::string valid;
        for (const std::string& r : doc_->read) {
          if (!r.starts_with(prefix)) continue;
          const std::string_view rest = std::string_view(r).substr(prefix.size());
          if (rest.empty() || rest.find_first_of(".[") != std::string_view::npos) continue;
          valid += (valid.empty() ? "" : ", ") + std::string(rest);
        }
        throw error_at(
            kv.first, p,
            "unknown key" + (valid.empty() ? std::string() : " (valid here: " + valid + ")"));
      }
      if (doc_->structured.contains(p)) check_unknown(kv.second, p);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string p = path + "[" + std::to_string(i) + "]";
      if (doc_->structured.contains(p)) check_unknown(node[i], p);
    }
  }
}

void Config::reject_unknown() const { check_unknown(node_, path_); }

std::string Config::text_of(const YAML::Node& n) {
  if (n.IsScalar()) return n.Scalar();
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "nothing";
}

template <>
std::string Config::type_name<bool>() {
  return "true or false";
}
template <>
std::string Config::type_name<int>() {
  return "an integer";
}
template <>
std::string Config::type_name<std::int64_t>() {
  return "an integer";
}
template <>
std::string Config::type_name<std::uint32_t>() {
  return "a non-negative integer";
}
template <>
std::string Config::type_name<double>() {
  return "a number";
}
template <>
std::string Config::type_name<std::string>() {
  return "a string";
}
template <>
std::string Config::type_name<std::vector<double>>() {
  return "a list of numbers";
}
template <>
std::string Config::type_name<std::vector<int>>() {
  return "a list of integers";
}
template <>
std::string Config::type_name<std::vector<std::string>>() {
  return "a list of strings";
}
template <>
std::string Config::type_name<std::vector<std::vector<double>>>() {
  return "a list of lists of numbers";
}

}  // namespace aerie
