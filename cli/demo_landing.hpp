// `aerie demo` on Challenge 1 (a scenario whose platform drives the figure eight): its default
// files and its part of summary.json.
//
//   scenario  `--scenario NAME` without a file of that name is deploy/scenarios/NAME.yaml
//             (`--scenario ch1`);
//   defaults  a scenario with the platform flies deploy/arenas/mbzirc_ch1.yaml and
//             deploy/fleets/mbzirc1.yaml (its platform_track makes the missions
//             TASK_LAND_ON_PLATFORM on the track's pose) unless --arena / --fleet say otherwise;
//   summary   landed, landing_time_s, platform_speed_kmh, touchdown_offset_m,
//             touchdown_rel_speed_mps, unsafe_descents (sil/landing_score.hpp), aborts (the
//             agents' landing tasks: LAND -> ABORT; null where the demo cannot see the agents,
//             in multi-process mode). Unmeasured figures are null.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "sil/landing_score.hpp"

namespace aerie::cli {

// The scenario file `given` names, relative to `source_dir` when it is a bare name.
std::filesystem::path scenario_path(const std::filesystem::path& source_dir,
                                    const std::filesystem::path& given);

// The default arena and fleet files of a Challenge 1 run, relative to deploy/'s parent.
inline constexpr const char* kCh1Arena = "deploy/arenas/mbzirc_ch1.yaml";
inline constexpr const char* kCh1Fleet = "deploy/fleets/mbzirc1.yaml";

// Challenge 1's keys, added to `summary`.
void add_landing_summary(nlohmann::json& summary, const sil::LandingScore& score,
                         std::optional<int> aborts);
// One line on stdout.
void print_landing(const sil::LandingScore& score, std::optional<int> aborts);
// A landing without crash and without an unsafe descent.
bool landing_succeeded(const sil::LandingScore& score);

}  // namespace aerie::cli
