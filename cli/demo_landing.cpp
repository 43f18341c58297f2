#include "cli/demo_landing.hpp"

#include <fmt/format.h>

namespace aerie::cli {

namespace {
nlohmann::json or_null(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
std::string or_dash(const std::optional<double>& v, const char* format) {
  return v ? fmt::format(fmt::runtime(format), *v) : std::string("-");
}
}  // namespace

std::filesystem::path scenario_path(const std::filesystem::path& source_dir,
                                    const std::filesystem::path& given) {
  if (given.empty() || given.has_extension() || given.has_parent_path() ||
      std::filesystem::exists(given))
    return given;
  return source_dir / "deploy" / "scenarios" / (given.string() + ".yaml");
}

void add_landing_summary(nlohmann::json& j, const sil::LandingScore& s, std::optional<int> aborts) {
  j["landed"] = s.landed;
  j["landing_time_s"] = or_null(s.landing_time_s);
  j["platform_speed_kmh"] = or_null(s.platform_speed_kmh);
  j["touchdown_offset_m"] = or_null(s.touchdown_offset_m);
  j["touchdown_rel_speed_mps"] = or_null(s.touchdown_rel_speed_mps);
  j["aborts"] = aborts ? nlohmann::json(*aborts) : nlohmann::json(nullptr);
  j["unsafe_descents"] = s.unsafe_descents;
}

void print_landing(const sil::LandingScore& s, std::optional<int> aborts) {
  fmt::print(
      "landing: {}; start to motors off {} s; platform at {} km/h; touchdown {} m from the "
      "centre at {} m/s relative; aborts {}; unsafe descents {}; crashes {}\n",
      s.landed ? "landed on the platform" : "NOT landed", or_dash(s.landing_time_s, "{:.1f}"),
      or_dash(s.platform_speed_kmh, "{:.1f}"), or_dash(s.touchdown_offset_m, "{:.2f}"),
      or_dash(s.touchdown_rel_speed_mps, "{:.2f}"),
      aborts ? std::to_string(*aborts) : std::string("-"), s.unsafe_descents, s.crashes);
}

bool landing_succeeded(const sil::LandingScore& s) {
  return s.landed && s.crashes == 0 && s.unsafe_descents == 0;
}

}  // namespace aerie::cli
