#include "sil/fault_plan.hpp"

#include <fmt/format.h>

#include <cctype>
#include <charconv>
#include <cmath>
#include <stdexcept>

namespace aerie::sil {

namespace {

// The whole of `text` as a finite number, or nullopt.
std::optional<double> parse_number(std::string_view text) {
  double v = 0;
  const char* end = text.data() + text.size();
  const auto [p, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || p != end || !std::isfinite(v)) return std::nullopt;
  return v;
}

std::string known_kinds() {
  std::string all;
  for (std::size_t i = 0; i < enum_names(FaultKind{}).size(); ++i) {
    if (i > 0) all += ", ";
    all += fault_kind_name(static_cast<FaultKind>(i));
  }
  return all;
}

}  // namespace

std::string fault_kind_name(FaultKind kind) {
  std::string s(name_of(kind));
  for (char& c : s) c = c == '_' ? '-' : static_cast<char>(std::tolower(c));
  return s;
}

Fault parse_fault(std::string_view spec) {
  const std::string quoted = fmt::format("fault '{}'", spec);
  const std::size_t at = spec.find('@');
  if (at == std::string_view::npos)
    throw std::invalid_argument(quoted + ": expected KIND@T[:ARG], e.g. gs-killed@300");
  const std::string_view kind_name = spec.substr(0, at);
  std::string_view rest = spec.substr(at + 1);
  std::string_view arg;
  const std::size_t colon = rest.find(':');
  const bool has_arg = colon != std::string_view::npos;
  if (has_arg) {
    arg = rest.substr(colon + 1);
    rest = rest.substr(0, colon);
  }
  Fault f;
  bool known = false;
  for (std::size_t i = 0; i < enum_names(FaultKind{}).size(); ++i) {
    if (fault_kind_name(static_cast<FaultKind>(i)) == kind_name) {
      f.kind = static_cast<FaultKind>(i);
      known = true;
    }
  }
  if (!known)
    throw std::invalid_argument(
        fmt::format("{}: unknown kind '{}' (known: {})", quoted, kind_name, known_kinds()));
  const std::optional<double> t = parse_number(rest);
  if (!t || *t < 0)
    throw std::invalid_argument(fmt::format(
        "{}: the time '{}' is not a finite number of seconds >= 0 after START", quoted, rest));
  f.at_s = *t;
  if (!has_arg) return f;
  const std::optional<double> v = parse_number(arg);
  switch (f.kind) {
    case FaultKind::kMavLost:
      if (!v || *v < 1 || *v != std::floor(*v) || *v > 1e6)
        throw std::invalid_argument(
            fmt::format("{}: the MAV id '{}' is not a positive integer", quoted, arg));
      f.mav_id = static_cast<int>(*v);
      return f;
    case FaultKind::kPacketLoss:
      if (!v || *v < 0 || *v > 1)
        throw std::invalid_argument(
            fmt::format("{}: the loss probability '{}' is not in [0, 1]", quoted, arg));
      f.loss_probability = *v;
      return f;
    default:
      throw std::invalid_argument(
          fmt::format("{}: {} takes no argument after ':'", quoted, kind_name));
  }
}

std::string to_spec(const Fault& f) {
  std::string s = fmt::format("{}@{}", fault_kind_name(f.kind), f.at_s);
  if (f.kind == FaultKind::kMavLost && f.mav_id) s += fmt::format(":{}", *f.mav_id);
  if (f.kind == FaultKind::kPacketLoss) s += fmt::format(":{}", f.loss_probability);
  return s;
}

}  // namespace aerie::sil
