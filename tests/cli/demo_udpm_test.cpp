// `aerie demo` in its multi-process mode: aerie-sim, aerie-gs and three aerie-agent processes over
// real LCM udpm (in this test's private network namespace), following the simulator's clock at
// --rate 5, the ground station relaying the simulated base's RTCM stream over TCP and killed
// with SIGKILL 60 s after START. Every agent must still finish and land; summary.json is
// checked. A demo ended by a signal stops every process it started (SIGTERM: in order, with its
// summary; SIGKILL: the kernel ends them), and its flight log stays on one time base.
#include <gtest/gtest.h>
#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "groundstation/flight_log.hpp"
#include "protocol/child_process.hpp"
#include "protocol/sqlite.hpp"
#include "protocol/udpm_sandbox.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

std::string file_text(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(DemoMultiProcess, ThreeAgentsFinishAndLandAfterTheGroundStationIsKilled) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("aerie_demo_udpm_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  ChildProcess demo({AERIE_BIN_DIR "/aerie", "demo", "--rate", "5", "--agents", "3", "--kill-gs-at",
                     "60", "--duration", "400", "--no-pickup", "--bus", test::udpm_url(7771),
                     "--out", out.string()});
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

// Asked for more than the machine carries (40x on two shared cores), the simulator holds the world
// while an agent lags its clock (back-pressure) and says so, so the mission flies as it does at
// 5x: before, agents fell seconds behind, their estimators diverged and MAVs crashed.
TEST(DemoMultiProcess, AtRate40TheSimulatorHoldsForItsAgentsAndTheMissionFlies) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("aerie_demo_rate40_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  ChildProcess demo({AERIE_BIN_DIR "/aerie", "demo", "--rate", "40", "--agents", "3", "--duration",
                     "300", "--no-pickup", "--bus", test::udpm_url(7775), "--out", out.string()});
  const std::optional<ExitStatus> rc = demo.wait_for(240s);
  ASSERT_TRUE(rc.has_value()) << "aerie demo did not finish in 240 s";
  EXPECT_EQ(*rc, 0);
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in) << "no summary.json";
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_EQ(s["collisions"], 0);
  EXPECT_EQ(s["crashes"], 0);
  EXPECT_GE(s["min_separation_m"].get<double>(), 2.0);
  EXPECT_GE(s["coverage_ratio"].get<double>(), 0.99);
  for (const auto& a : s["agents"]) {
    EXPECT_GT(a["rtk_fix_fraction"].get<double>(), 0.9) << a.dump();
    EXPECT_LT(a["position_rmse_m"].get<double>(), 0.1) << a.dump();
  }
  const double achieved = s["sim_time_s"].get<double>() / s["wall_time_s"].get<double>();
  const std::string sim_log = file_text(out / "aerie-sim.log");
  if (achieved < 0.8 * 40)
    EXPECT_NE(sim_log.find("back-pressure held the world"), std::string::npos)
        << "ran at " << achieved << "x of 40x without saying why";
  std::printf("demo at --rate 40: achieved %.1fx, coverage %.4f, min separation %.2f m\n", achieved,
              s["coverage_ratio"].get<double>(), s["min_separation_m"].get<double>());
  std::filesystem::remove_all(out);
}

// The processes other than `except` whose command line names `dir` (each process of one demo run
// is given files in its output folder).
std::vector<pid_t> processes_of_run(const std::filesystem::path& dir, pid_t except) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const pid_t pid = std::stoi(name);
    if (pid == except) continue;
    std::string cmd = file_text(e.path() / "cmdline");
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(dir.string() + "/") != std::string::npos) out.push_back(pid);
  }
  return out;
}

// Polls `done` every 100 ms for at most `limit`: the wait for a process or a file, not a timing.
bool wait_until(const std::function<bool()>& done, std::chrono::seconds limit) {
  const auto end = std::chrono::steady_clock::now() + limit;
  while (!done()) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  return true;
}

// Starts a three-agent demo into `out` and returns it once the mission is under way: the
// simulator, the ground station and the three agents running, two progress lines printed.
std::unique_ptr<ChildProcess> demo_under_way(const std::filesystem::path& out, int port) {
  std::filesystem::remove_all(out);
  std::filesystem::create_directories(out);
  ChildOptions o;
  o.argv = {AERIE_BIN_DIR "/aerie",
            "demo",
            "--rate",
            "5",
            "--agents",
            "3",
            "--duration",
            "400",
            "--bus",
            test::udpm_url(port),
            "--out",
            out.string()};
  o.log = out / "demo.out";
  auto demo = std::make_unique<ChildProcess>(std::move(o));
  const bool under_way = wait_until(
      [&] {
        const std::string text = file_text(out / "demo.out");
        const auto first = text.find("t=");
        return !demo->running() ||
               (first != std::string::npos && text.find("t=", first + 1) != std::string::npos);
      },
      std::chrono::seconds(120));
  EXPECT_TRUE(under_way && demo->running()) << file_text(out / "demo.out");
  EXPECT_EQ(processes_of_run(out, demo->pid()).size(), 5u);
  return demo;
}

TEST(DemoMultiProcess, TerminatedDemoStopsEveryProcessAndWritesItsSummary) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("aerie_demo_term_" + std::to_string(::getpid()));
  auto demo = demo_under_way(out, 7772);
  ASSERT_FALSE(HasFailure());
  demo->signal(SIGTERM);
  const std::optional<ExitStatus> rc = demo->wait_for(60s);
  ASSERT_TRUE(rc.has_value()) << "aerie demo did not end after SIGTERM";
  EXPECT_TRUE(rc->exited()) << *rc;  // it handled the signal
  EXPECT_EQ(rc->code, 1);            // the mission did not complete
  EXPECT_EQ(processes_of_run(out, demo->pid()), std::vector<pid_t>{});
  std::ifstream in(out / "summary.json");
  ASSERT_TRUE(in) << "no summary.json";
  const nlohmann::json s = nlohmann::json::parse(in);
  EXPECT_TRUE(s["interrupted"].get<bool>());
  EXPECT_EQ(s["interrupted_by"], "SIGTERM");
  EXPECT_FALSE(s["all_landed"].get<bool>());
  EXPECT_GT(s["sim_time_s"].get<double>(), 30.0);
  EXPECT_TRUE(std::filesystem::exists(out / "events.log"));  // the simulator ended in order

  // The flight log: every row on the flight's one time base, inside the flight's span.
  const TelemetryDb db = open_log(out / "flight.db");
  const FlightInfo f = flight(db, 1);
  ASSERT_TRUE(f.end_utime.has_value()) << "the recorder did not stop cleanly";
  const auto outside = [&](const std::string& table, const std::string& column) {
    return db.sql().query_int("SELECT count(*) FROM " + table + " WHERE " + column + " < " +
                              std::to_string(f.start_utime) + " OR " + column + " > " +
                              std::to_string(*f.end_utime));
  };
  EXPECT_EQ(outside("messages", "recv_utime"), 0);
  EXPECT_EQ(outside("events", "utime"), 0);
  const FlightSummary sum = summarize(db, 1);
  const double span_s = static_cast<double>(sum.last_utime - sum.first_utime) * 1e-6;
  EXPECT_GT(sum.messages, 1000u);
  EXPECT_LT(span_s, s["wall_time_s"].get<double>() + 1) << span_s;
  ASSERT_TRUE(sum.first_sim_utime.has_value());
  const double sim_span_s = static_cast<double>(*sum.last_sim_utime - *sum.first_sim_utime) * 1e-6;
  EXPECT_GT(sim_span_s, 0.0);
  EXPECT_LT(sim_span_s, s["sim_time_s"].get<double>() + 1);
  std::printf(
      "SIGTERM after %.1f s simulated: every process stopped, flight log %.1f s wall, %.1f "
      "s simulated, %llu messages\n",
      s["sim_time_s"].get<double>(), span_s,
      static_cast<double>(*sum.last_sim_utime - *sum.first_sim_utime) * 1e-6,
      static_cast<unsigned long long>(sum.messages));
  std::filesystem::remove_all(out);
}

TEST(DemoMultiProcess, KilledDemoTakesEveryProcessWithIt) {
  if (!test::udpm_skip_reason().empty()) GTEST_SKIP() << test::udpm_skip_reason();
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("aerie_demo_kill_" + std::to_string(::getpid()));
  auto demo = demo_under_way(out, 7773);
  ASSERT_FALSE(HasFailure());
  const pid_t pid = demo->pid();
  EXPECT_EQ(demo->kill(), 128 + SIGKILL);
  // The kernel sends each child SIGKILL as the demo dies (PR_SET_PDEATHSIG); their ends are
  // reaped by init, so they are waited for here.
  EXPECT_TRUE(wait_until([&] { return processes_of_run(out, pid).empty(); }, 30s))
      << processes_of_run(out, pid).size() << " processes of the run left";
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace aerie
