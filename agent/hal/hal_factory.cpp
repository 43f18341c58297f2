#include "agent/hal/hal_factory.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <spdlog/spdlog.h>

#include "agent/hal/sim/remote_camera.hpp"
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
  const HalOptions& options;
};

// A backend's HAL and the drivers behind it (destroyed before the HAL).
struct MadeHal {
  std::unique_ptr<Hal> hal;
  std::shared_ptr<void> drivers;
};

struct Backend {
  BackendInfo info;
  MadeHal (*make)(const HalContext& c);
};

// The sim backend's camera driver; says at the end what it rendered.
struct SimCamera {
  explicit SimCamera(std::unique_ptr<RemoteCamera> c) : camera(std::move(c)) {}
  SimCamera(const SimCamera&) = delete;
  SimCamera& operator=(const SimCamera&) = delete;
  std::unique_ptr<RemoteCamera> camera;
  ~SimCamera() {
    const RemoteCamera::Stats s = camera->stats();
    spdlog::info(
        "camera: {} frames ({} waited for the truth, {} without the MAV in the truth, {} dropped "
        "while rendering), {} truth messages; rendering (on its own thread) {:.1f} ms per frame "
        "on average, {:.1f} ms at most",
        s.frames, s.late, s.no_mav, s.dropped, s.truth_messages,
        s.frames > 0 ? 1e3 * s.render_s / static_cast<double>(s.frames) : 0.0,
        1e3 * s.render_max_s);
  }
};

MadeHal make_sim(const HalContext& c) {
  auto hal = std::make_unique<RemoteHal>(c.bus, *c.sim_clock, c.mav_id);
  std::shared_ptr<SimCamera> camera;
  if (!c.options.sim_cameras)
    spdlog::warn("sim backend without --scenario: MAV {} has no camera", c.mav_id);
  else if (!c.options.sim_cameras->camera_for(c.mav_id).enabled)
    spdlog::info("sim backend: the scenario's camera of MAV {} is off", c.mav_id);
  else
    camera = std::make_shared<SimCamera>(std::make_unique<RemoteCamera>(
        *hal, c.bus, *c.sim_clock, *c.options.sim_cameras, RenderThreading::kOwnThread));
  return {std::move(hal), std::move(camera)};
}

const std::array<Backend, 1> kBackends = {{
    {{"sim", "the MAV aerie-sim serves on the bus", ProcessClock::kSimulator}, make_sim},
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

int run_on_hal(std::string_view name, const NodeProcessOptions& options,
               const HalOptions& hal_options, int mav_id, const Roster& roster,
               const HalNodeSetup& setup) {
  const Backend& backend = find(name);
  auto fly = [&](Bus& bus, Executor& ex, RealtimeExecutor& io,
                 SimClockExecutor* sim_clock) -> std::shared_ptr<void> {
    struct Held {
      MadeHal made;
      std::shared_ptr<void> nodes;  // destroyed before the HAL they fly on and its drivers
    };
    auto held = std::make_shared<Held>();
    held->made = backend.make(HalContext{bus, io, sim_clock, mav_id, hal_options});
    held->nodes = setup(*held->made.hal, bus, ex, io);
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
