// The simulator's end of the HAL in multi-process runs: serves one MAV's SimHal over the bus to
// an agent in another process, whose RemoteHal (agent/hal/sim/remote_hal.hpp) is its other end.
//
// Every sensor sample the SimHal produces (on the simulator's executor, in simulated time) is
// published at once, in the sampling reaction, on the MAV's channels (protocol/channels.hpp):
// AERIE_SIM_IMU_<id> (sim_imu_t, `imu_batch` samples per message), AERIE_SIM_VIO_<id>,
// AERIE_SIM_GNSS_<id>, AERIE_SIM_RANGE_<id>, AERIE_SIM_BATTERY_<id>, AERIE_SIM_GRIPPER_<id>, and
// the autopilot's arming state AERIE_SIM_AUTOPILOT_<id> (sim_autopilot_t) every
// 1/autopilot_rate_hz and right after each arm request. header.utime is simulated time.
//
// sim_actuator_t messages on AERIE_SIM_ACTUATOR_<id> are applied to the SimHal (command, arm,
// set_magnet, send_rtcm) in the bus reaction that delivers them, i.e. between two simulated
// events. Messages older than the newest applied one (header.seq not greater) are dropped, except
// that seq 1 starts a new agent session; gaps in header.seq are counted as lost.
//
// The camera is not served: frames are rendered in the agent process from the published ground
// truth (hal::RemoteCamera, agent/hal/sim/remote_camera.hpp), which reports how far it got
// (sim_link::kKindCameraDone, camera_done_stamp()) so that the world can wait for it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace aerie::sim {

struct HalServerOptions {
  int imu_batch = 1;              // [-] IMU samples per sim_imu_t, >= 1
  double autopilot_rate_hz = 50;  // [Hz] sim_autopilot_t, simulated time, > 0
};

class HalServer {
 public:
  // Counts since construction.
  struct Stats {
    std::uint64_t imu_messages = 0, imu_samples = 0, vio = 0, gnss = 0, range = 0, battery = 0,
                  gripper = 0, autopilot = 0;  // published
    std::uint64_t actuator_received = 0;       // applied
    std::uint64_t actuator_lost = 0;           // header.seq gaps
    std::uint64_t actuator_stale = 0;          // dropped: not newer than the last applied
    std::uint64_t actuator_undecodable = 0;
    std::uint64_t actuator_invalid = 0;  // decoded, refused by check_message()
    std::uint64_t rtcm_bytes = 0;        // passed to the receiver
  };

  // @pre world, ex and bus outlive the server; bus messages are dispatched on the thread that
  //      runs ex, never during one of ex's reactions (PacedLockstep guarantees both).
  // @throws std::invalid_argument as SimHal (no MAV mav_id) or for bad options.
  HalServer(World& world, Executor& ex, Bus& bus, int mav_id, HalServerOptions options = {});
  ~HalServer();
  HalServer(const HalServer&) = delete;
  HalServer& operator=(const HalServer&) = delete;

  int mav_id() const;
  // The served HAL (e.g. to feed it RTCM directly, or for tests to read its true biases).
  SimHal& hal();
  const Stats& stats() const;
  // The header.utime of the newest attitude command applied while the MAV is armed: the agent's
  // simulated time when it computed it (nullopt while disarmed or before the first command).
  std::optional<Time> flying_command_stamp() const;
  // The newest simulated time up to which the agent's camera driver is done with its frames
  // (hal::sim_link::kKindCameraDone; nullopt before the first report: an agent without a camera).
  std::optional<Time> camera_done_stamp() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace aerie::sim
