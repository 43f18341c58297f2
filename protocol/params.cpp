#include "protocol/params.hpp"

#include <array>
#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace aerie::params {

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  if (ec != std::errc()) return std::to_string(v);
  return std::string(buf.data(), end);
}

std::string format_list(std::span<const double> v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ", ";
    s += format_number(v[i]);
  }
  s += ']';
  return s;
}

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

std::string Range::text() const {
  const bool lo = std::isfinite(min), hi = std::isfinite(max);
  if (!lo && !hi) return "any";
  if (lo && hi) {
    if (!min_open && !max_open) return format_number(min) + " .. " + format_number(max);
    return std::string(min_open ? "(" : "[") + format_number(min) + ", " + format_number(max) +
           (max_open ? ")" : "]");
  }
  if (lo) return (min_open ? "> " : ">= ") + format_number(min);
  return (max_open ? "< " : "<= ") + format_number(max);
}

void print_table(std::ostream& out, std::span<const Spec> specs) {
  auto cell = [](const std::string& s) {
    std::string c;
    for (char ch : s) {
      if (ch == '|') c += '\\';
      c += ch;
    }
    return c;
  };
  out << "| name | type | unit | default | range | description |\n";
  out << "| --- | --- | --- | --- | --- | --- |\n";
  for (const Spec& s : specs) {
    out << "| `" << s.name << "` | " << cell(s.type) << " | " << cell(s.unit) << " | "
        << cell(s.default_value) << " | " << cell(s.range) << " | " << cell(s.description)
        << " |\n";
  }
}

void check_new_name(std::span<const Spec> specs, const std::string& name) {
  if (name.empty() || name.front() == '.' || name.back() == '.' ||
      name.find("..") != std::string::npos)
    throw std::invalid_argument("parameter name '" + name + "' is not a dotted path");
  for (const Spec& s : specs) {
    if (s.name == name) throw std::invalid_argument("parameter '" + name + "' declared twice");
    if (s.name.starts_with(name + ".") || name.starts_with(s.name + "."))
      throw std::invalid_argument("parameter '" + name + "' and '" + s.name +
                                  "': one is a section of the other");
  }
}

namespace {

struct Node {
  std::string key;
  const Spec* spec = nullptr;  // a leaf
  std::vector<std::unique_ptr<Node>> children;

  Node& child(const std::string& k) {
    for (auto& c : children)
      if (c->key == k) return *c;
    children.push_back(std::make_unique<Node>());
    children.back()->key = k;
    return *children.back();
  }
};

void emit(std::ostream& out, const Node& n, int depth) {
  const std::string indent(static_cast<std::size_t>(2 * depth), ' ');
  for (const auto& c : n.children) {
    if (c->spec) {
      const Spec& s = *c->spec;
      out << indent << "# " << s.description;
      if (!s.unit.empty() && s.unit != "-") out << " [" << s.unit << "]";
      if (!s.range.empty() && s.range != "any") out << " (" << s.range << ")";
      out << '\n' << indent << c->key << ": " << s.default_value << '\n';
    } else {
      out << indent << c->key << ":\n";
      emit(out, *c, depth + 1);
    }
  }
}

}  // namespace

std::string yaml_of(std::span<const Spec> specs) {
  Node root;
  for (const Spec& s : specs) {
    Node* n = &root;
    std::string_view name = s.name;
    for (std::size_t dot; (dot = name.find('.')) != std::string_view::npos;) {
      n = &n->child(std::string(name.substr(0, dot)));
      name.remove_prefix(dot + 1);
    }
    n->child(std::string(name)).spec = &s;
  }
  std::ostringstream out;
  emit(out, root, 0);
  return out.str();
}

}  // namespace aerie::params
