// The HAL backends an agent process can fly on, chosen by name at start (`aerie-agent --hal
// NAME`), and the clock each one makes the whole process follow: the simulator's backend
// (agent/hal/sim/remote_hal.hpp) follows the simulated clock on the bus; drivers of real
// hardware follow the wall clock. A new backend is its own file pair plus one entry in the
// table in hal_factory.cpp; the program around it does not change.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "agent/hal/hal.hpp"
#include "agent/hal/sim/camera_params.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/node_process.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"

namespace aerie::hal {

// Which time the nodes of a process run on.
enum class ProcessClock : std::uint8_t {
  kSimulator,  // a SimClockExecutor following sim_clock_t and the sensor stamps (sim/README.md)
  kWall,       // the RealtimeExecutor itself: steady timers, the system clock
};

struct BackendInfo {
  std::string_view name;         // the `--hal` value
  std::string_view description;  // what it flies, for --help
  ProcessClock clock;
};

// Every backend, in the order --help lists them.
std::span<const BackendInfo> backends();
// Their names, for a command-line check.
std::vector<std::string> backend_names();
// "hardware backend: NAME (DESCRIPTION), ..." for --help.
std::string backends_help();

// What a backend is configured with beyond the MAV's id (aerie-agent's options).
struct HalOptions {
  // `sim`: the cameras of the scenario file aerie-sim runs (load_scenario_cameras of
  // `aerie-agent --scenario FILE`). With them the backend renders the MAV's camera in this
  // process (RemoteCamera) when the scenario enables it; without them it delivers no frame.
  std::optional<ScenarioCameras> sim_cameras;
};

// Creates the nodes that fly on `hal`; what it returns owns them and is destroyed before the
// HAL. `ex` is the executor of the backend's clock; `io` the real-time executor underneath that
// runs the bus (for sockets and other wall-clock I/O; the same object as `ex` on kWall).
using HalNodeSetup =
    std::function<std::shared_ptr<void>(Hal& hal, Bus& bus, Executor& ex, RealtimeExecutor& io)>;

// Runs the process of MAV `mav_id` on the backend `name` configured by `hal_options`, as
// run_node_process (kWall) or
// run_sim_node_process (kSimulator) does: opens the bus, creates the HAL and the nodes of
// `setup` on it, runs until a signal or options.duration_s, and returns the exit code (0 after a
// signal or the duration, 1 when the bus cannot be opened or the HAL or setup throws). A
// kSimulator backend's clock messages are verified against `roster`.
// @throws std::invalid_argument for a name not in backends(), before anything is opened.
int run_on_hal(std::string_view name, const NodeProcessOptions& options,
               const HalOptions& hal_options, int mav_id, const Roster& roster,
               const HalNodeSetup& setup);

}  // namespace aerie::hal
