#include "agent/hal/hal_factory.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "agent/hal/sim/remote_hal.hpp"
#include "protocol/sim_clock_executor.hpp"

namespace aerie::hal {
namespace {

// What a backend is given to create the HAL of one MAV.
struct HalContext {
  Bus& bus;
  RealtimeExecutor& io;
  SimClockExecutor* sim_clock;  // set exactly when the backend's clock is kSimulator
  int mav_id;
};

struct Backend {
  BackendInfo info;
  std::unique_ptr<Hal> (*make)(const HalContext& c);
};

const std::array<Backend, 1> kBackends = {{
    {{"sim", "the MAV aerie-sim serves on the bus", ProcessClock::kSimulator},
     [](const HalContext& c) -> std::unique_ptr<Hal> {
       return std::make_unique<RemoteHal>(c.bus, *c.sim_clock, c.mav_id);
     }},
}};

const std::array<BackendInfo, kBackends.size()> kInfos = [] {
  std::array<BackendInfo, kBackends.size()> infos{};
  std::transform(kBackends.begin(), kBackends.end(), infos.begin(),
                 [](const Backend& b) { return b.info; });
  return infos;
}();

const Backend& find(std::string_view name) {
  auto it = std::find_if(kBackends.begin(), kBackends.end(),
                         [&](const Backend& b) { return b.info.name == name; });
  if (it == kBackends.end())
    throw std::invalid_argument("no HAL backend named '" + std::string(name) + "'");
  return *it;
}

}  // namespace

std::span<const BackendInfo> backends() { return kInfos; }

std::vector<std::string> backend_names() {
  std::vector<std::string> names;
  for (const BackendInfo& b : kInfos) names.emplace_back(b.name);
  return names;
}

std::string backends_help() {
  std::string help = "hardware backend: ";
  for (std::size_t i = 0; i < kInfos.size(); ++i) {
    if (i > 0) help += ", ";
    help += std::string(kInfos[i].name) + " (" + std::string(kInfos[i].description) + ")";
  }
  return help;
}

int run_on_hal(std::string_view name, const NodeProcessOptions& options, int mav_id,
               const Roster& roster, const HalNodeSetup& setup) {
  const Backend& backend = find(name);
  auto fly = [&](Bus& bus, Executor& ex, RealtimeExecutor& io,
                 SimClockExecutor* sim_clock) -> std::shared_ptr<void> {
    struct Held {
      std::unique_ptr<Hal> hal;
      std::shared_ptr<void> nodes;  // destroyed before the HAL they fly on
    };
    auto held = std::make_shared<Held>();
    held->hal = backend.make(HalContext{bus, io, sim_clock, mav_id});
    held->nodes = setup(*held->hal, bus, ex, io);
    return held;
  };
  switch (backend.info.clock) {
    case ProcessClock::kSimulator:
      return run_sim_node_process(options, roster,
                                  [&](Bus& bus, SimClockExecutor& ex, RealtimeExecutor& io) {
                                    return fly(bus, ex, io, &ex);
                                  });
    case ProcessClock::kWall:
      return run_node_process(
          options, [&](Bus& bus, RealtimeExecutor& io) { return fly(bus, io, io, nullptr); });
  }
  throw std::logic_error("HAL backend with an unknown clock");
}

}  // namespace aerie::hal
