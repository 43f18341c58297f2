// What every Aerie daemon does around its nodes: a real-time executor with the LCM bus attached,
// stopped cleanly by SIGINT or SIGTERM (or after a given time), errors reported in one line.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "protocol/lcm_bus.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/sim_clock_executor.hpp"

namespace aerie {

struct NodeProcessOptions {
  std::string bus_url = LcmBus::kDefaultUrl;
  std::optional<double> duration_s;  // stop after this much wall time; run until a signal if unset
};

// Creates the process's nodes on the bus and executor; what it returns owns them.
using NodeSetup = std::function<std::shared_ptr<void>(Bus&, RealtimeExecutor&)>;

// Opens the bus, lets `setup` create the process's nodes on it (they live until run returns),
// runs the executor, and returns the exit code (protocol/exit_codes.hpp): 0 after a signal or the
// duration; when the bus cannot be opened or setup throws, the reason is logged and the code is
// exit_code_of() the exception (2 for bad input, 1 otherwise).
int run_node_process(const NodeProcessOptions& options, const NodeSetup& setup);

// Creates the nodes of a process that follows a simulator's clock; what it returns owns them.
// `driver` is the real-time executor underneath (for sockets and wall-clock I/O).
using SimNodeSetup =
    std::function<std::shared_ptr<void>(Bus&, SimClockExecutor&, RealtimeExecutor& driver)>;

// As run_node_process, for an agent or ground station in a multi-process simulation: the nodes
// run on a SimClockExecutor that follows sim_clock_t on the bus (sim/README.md), driven by the
// real-time executor that runs the bus; the clock messages are verified against `roster` (the
// simulator's key). options.duration_s is still wall time; SIGINT/SIGTERM and
// SimClockExecutor::stop() end the run.
int run_sim_node_process(const NodeProcessOptions& options, const Roster& roster,
                         const SimNodeSetup& setup);

}  // namespace aerie
