// Everything a lockstep SIL run needs around the agents, in one object: the world on the
// executor, one SimHal per MAV of the scenario (its camera enabled when the scenario's is), the
// base receiver's RTCM fed to every HAL (while `rtcm_link_up`; a test cuts it to simulate a relay
// fault), and ground truth + clock on the bus.
//
//   aerie::LockstepExecutor ex;
//   aerie::InProcessBus bus(ex);
//   aerie::sim::LockstepRig rig(aerie::sim::Scenario::load("deploy/scenarios/ch3.yaml"), ex, bus);
//   MyAgent agent(rig.hal(1), bus, ex);   // the agent sees only the Hal and the bus
//   ex.run_for(std::chrono::minutes(5));
//   rig.world().write_log(std::cout);
//
// Agents that take corrections from the ground station's relay instead set
// `direct_rtcm = false` and feed the HAL themselves (send_rtcm).
#pragma once

#include <map>
#include <memory>

#include "aerie_msgs/header_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "protocol/bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"
#include "sim/rtcm_base.hpp"
#include "sim/sim_hal.hpp"
#include "sim/world.hpp"

namespace aerie::sim {

class LockstepRig {
 public:
  // @pre ex and bus outlive the rig. @throws as World and Scenario.
  LockstepRig(Scenario scenario, LockstepExecutor& ex, Bus& bus, bool direct_rtcm = true)
      : world_(std::move(scenario)),
        base_(world_.scenario().base.position, world_.scenario().base.station_id,
              world_.scenario().base.arp_period_s, world_.scenario().base.observation_period_s,
              hal::derive_seed(world_.scenario().seed, 50)) {
    world_.start(ex);
    for (const MavStart& m : world_.scenario().mavs) {
      auto hal = std::make_unique<SimHal>(world_, ex, m.id);
      // The scenario's camera (renders only while the agent takes frames).
      if (const hal::CameraParams& c = world_.scenario().camera_for(m.id); c.enabled)
        hal->enable_camera(c);
      hals_.emplace(m.id, std::move(hal));
    }
    base_.on_frame([this, direct_rtcm](std::span<const std::uint8_t> f) {
      if (on_rtcm) on_rtcm(f);
      if (!direct_rtcm || !rtcm_link_up) return;
      for (auto& [id, h] : hals_) h->send_rtcm(f);
    });
    base_.start(ex);
    publisher_ = std::make_unique<WorldPublisher>(world_, bus, ex, signer_, 0);
  }

  World& world() { return world_; }
  RtcmBase& base() { return base_; }
  // @throws std::out_of_range for an id not in the scenario.
  SimHal& hal(int mav_id) { return *hals_.at(mav_id); }

  bool rtcm_link_up = true;
  // Every base frame, e.g. to hand to a relay under test.
  std::function<void(std::span<const std::uint8_t>)> on_rtcm;

 private:
  // The simulator signs its clock with its simulation key (protocol/simulation_keys.hpp).
  Signer signer_{aerie_msgs::header_t::SIMULATOR, simulation_key(aerie_msgs::header_t::SIMULATOR)};
  World world_;
  RtcmBase base_;
  std::map<int, std::unique_ptr<SimHal>> hals_;
  std::unique_ptr<WorldPublisher> publisher_;
};

}  // namespace aerie::sim
