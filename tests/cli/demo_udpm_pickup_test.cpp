// `aerie demo` in its multi-process mode sees and picks: aerie-sim, aerie-gs and three aerie-agent
// processes over real LCM udpm (in this test's private network namespace), each agent's sim
// backend rendering its camera from the ground truth aerie-sim publishes (`--scenario`, passed on
// by the demo). A short trial must detect a disc, pick one and deliver one into the drop box:
// the whole Challenge 3 chain (camera, detector, tracker, servo, gripper, the ground station's
// drop-box semaphore) across processes, one MAV at a time in the box's airspace. At --rate 2
// (80 s of wall time) to leave the shared machine's cores some room; the first disc of seed 1 is
// picked about 25 s after START in lockstep.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "protocol/child_process.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(DemoMultiProcess, AgentsSeeDiscsAndPickThem) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("aerie_demo_pick_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  ChildProcess demo({AERIE_BIN_DIR "/aerie", "demo", "--seed", "1", "--rate", "2", "--agents", "3",
                     "--duration", "160", "--bus", test::udpm_url(7773), "--out", out.string()});
  const std::optional<ExitStatus> rc = demo.wait_for(150s);
  ASSERT_TRUE(rc.has_value()) << "aerie demo did not finish in 150 s";
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in) << "no summary.json";
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["mode"], "multi-process");
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["crashes"], 0);
  EXPECT_GE(s["detections"].get<int>(), 1) << s.dump(2);
  EXPECT_GE(s["picks"].get<int>(), 1) << s.dump(2);
  // With the ground station up a disc goes into the box under its lease, not into the zone.
  EXPECT_GE(s["discs_in_box"].get<int>(), 1) << s.dump(2);
  EXPECT_EQ(s["dropbox_violations"], 0);
  if (HasFailure())
    std::printf("aerie-agent-1.log:\n%s\n", text_of(out / "aerie-agent-1.log").c_str());
  // Every agent rendered its camera (the sim backend logs its frames at exit).
  for (int id = 1; id <= 3; ++id) {
    const std::string log = text_of(out / ("aerie-agent-" + std::to_string(id) + ".log"));
    EXPECT_EQ(log.find("has no camera"), std::string::npos) << "agent " << id;
    EXPECT_NE(log.find("camera: "), std::string::npos) << "agent " << id << ":\n" << log;
  }
  std::printf(
      "multi-process trial of %.0f s: %d detections, %d pick attempts, %d picks, %d delivered "
      "(%d in the box, %d in the zone)\n",
      s["sim_time_s"].get<double>(), s["detections"].get<int>(), s["pick_attempts"].get<int>(),
      s["picks"].get<int>(), s["discs_delivered"].get<int>(), s["discs_in_box"].get<int>(),
      s["discs_in_zone"].get<int>());
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace aerie
