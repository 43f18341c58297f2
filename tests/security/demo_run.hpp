// One `aerie demo` in its multi-process mode (aerie-sim, aerie-gs and one aerie-agent per MAV
// over LCM udpm) for the security tests to attack: started, its processes found, its artefacts
// (summary.json, the logs, flight.db) read once it ended.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "protocol/child_process.hpp"

namespace aerie::test::security {

struct DemoRunOptions {
  std::filesystem::path out;  // the run's directory (emptied first)
  std::string bus_url;
  int agents = 3;
  double rate = 5;          // simulated / wall time
  double duration_s = 300;  // [s] simulated at most (it ends earlier once every MAV landed)
  bool pickup = false;      // aerie demo without --no-pickup: the MAVs pick discs too
  int passes = 0;           // aerie demo --passes: each MAV's passes over its region, 0: no limit
};

class DemoRun {
 public:
  // Starts `aerie demo`; its output goes to OUT/demo.log.
  explicit DemoRun(DemoRunOptions options);
  // Stops it (SIGTERM, then SIGKILL) if it still runs.
  ~DemoRun();
  DemoRun(const DemoRun&) = delete;
  DemoRun& operator=(const DemoRun&) = delete;

  const std::filesystem::path& out() const { return options_.out; }
  pid_t pid() const { return demo_->pid(); }
  bool running() { return demo_->running(); }
  // The demo's aerie-agent processes (empty until started).
  std::vector<pid_t> agent_pids() const;
  // Whether every agent process of the demo runs.
  bool started() const;

  // Waits for it to end (at most `timeout`); nullopt if it still runs.
  std::optional<ExitStatus> wait(std::chrono::milliseconds timeout);
  // summary.json of the run (throws when missing).
  nlohmann::json summary() const;
  // The text of OUT/NAME ("" when missing).
  std::string file(const std::string& name) const;

 private:
  DemoRunOptions options_;
  std::unique_ptr<ChildProcess> demo_;
};

}  // namespace aerie::test::security
