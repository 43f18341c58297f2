// `aerie demo` in its multi-process mode: aerie-sim, aerie-gs and three aerie-agent processes over
// real LCM udpm (in this test's private network namespace), following the simulator's clock at
// --rate 5, the ground station relaying the simulated base's RTCM stream over TCP and killed
// with SIGKILL 60 s after START. Every agent must still finish and land; summary.json is
// checked.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "protocol/child_process.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

TEST(DemoMultiProcess, ThreeAgentsFinishAndLandAfterTheGroundStationIsKilled) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("aerie_demo_udpm_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  ChildProcess demo({AERIE_BIN_DIR "/aerie", "demo", "--rate", "5", "--agents", "3", "--kill-gs-at",
                     "60", "--duration", "400", "--bus", test::udpm_url(7771), "--out",
                     out.string()});
  const std::optional<ExitStatus> rc = demo.wait_for(240s);
  ASSERT_TRUE(rc.has_value()) << "aerie demo did not finish in 240 s";
  EXPECT_EQ(*rc, 0);
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in) << "no summary.json";
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["mode"], "multi-process");
  EXPECT_TRUE(s["all_landed"].get<bool>());
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["crashes"], 0);
  EXPECT_GE(s["min_separation_m"].get<double>(), 2.0);
  EXPECT_GE(s["coverage_ratio"].get<double>(), 0.99);
  EXPECT_FALSE(s["ground_station_killed_at_s"].is_null());
  ASSERT_EQ(s["agents"].size(), 3u);
  for (const auto& a : s["agents"]) {
    EXPECT_EQ(a["final_state"], "LANDED") << a.dump();
    EXPECT_GT(a["distance_m"].get<double>(), 200.0) << a.dump();
    EXPECT_GT(a["rtk_fix_fraction"].get<double>(), 0.0) << a.dump();  // fixed until the kill
    EXPECT_LT(a["rtk_fix_fraction"].get<double>(), 1.0) << a.dump();  // and lost after it
    EXPECT_LT(a["position_rmse_m"].get<double>(), 0.5) << a.dump();
  }
  const double ratio = s["sim_time_s"].get<double>() / s["wall_time_s"].get<double>();
  std::printf(
      "multi-process demo: %.1f s simulated in %.1f s wall (%.1fx), coverage %.4f, "
      "min separation %.2f m, makespan %.1f s\n",
      s["sim_time_s"].get<double>(), s["wall_time_s"].get<double>(), ratio,
      s["coverage_ratio"].get<double>(), s["min_separation_m"].get<double>(),
      s["exploration_makespan_s"].get<double>());
  for (const char* log : {"aerie-sim.log", "aerie-gs.log", "aerie-agent-1.log", "events.log"})
    EXPECT_TRUE(std::filesystem::exists(out / log)) << log;
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace aerie
