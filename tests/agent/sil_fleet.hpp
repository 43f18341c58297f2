// A whole mission in one lockstep process, for the agent's SIL tests: the simulator rig, one
// real AgentNode per MAV of the scenario on its SimHal, and a ground station made of the real
// MissionManager (planning with coverage/), its heartbeat, and a correction feed that carries
// the simulated base's RTCM frames to the agents on both relay links (an rtcm_t per frame on
// the bus, and the same rtcm_t handed to each agent's second-link input). Only the test side
// reads ground truth: `truth` samples it every 0.1 s.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "aerie_msgs/command_kind_t.hpp"
#include "aerie_msgs/estimator_health_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "agent/agent_node.hpp"
#include "coverage/arena.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/mission_manager.hpp"
#include "protocol/channels.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/signing.hpp"
#include "sim/lockstep_rig.hpp"

namespace aerie::testing {

inline constexpr std::int32_t kGroundStation = aerie_msgs::header_t::GROUND_STATION;

// Deterministic pre-shared keys (tests only): the ground station's and one per agent.
inline SigningKey test_key(std::int32_t id) {
  SigningKey k;
  k.id = id;
  for (int i = 0; i < 32; ++i) k.secret.push_back(static_cast<std::uint8_t>(id * 31 + i * 7));
  return k;
}

struct GroundStation {
  GroundStation(Bus& bus, LockstepExecutor& ex, std::vector<SigningKey> keys, coverage::Arena arena,
                FleetConfig fleet, MissionManagerOptions options)
      : signer(test_key(kGroundStation)),
        verifier(std::move(keys)),
        manager(bus, ex, signer, verifier, std::move(arena), std::move(fleet), log, options),
        heartbeat(bus, ex, kGroundStation, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION),
        rtcm_pub(bus, ex, std::string(channels::kRtcm), kGroundStation) {}

  Signer signer;
  Verifier verifier;
  EventLog log;
  MissionManager manager;
  HeartbeatNode heartbeat;
  Publisher<aerie_msgs::rtcm_t> rtcm_pub;
  std::int64_t relay_seq = 0;
};

// Per MAV, from the truth samples.
struct TruthTrack {
  double distance_m = 0;
  double error_sq_sum = 0;  // |estimate - truth|^2 summed
  long samples = 0;
  std::optional<Eigen::Vector3d> last;
  double rmse() const { return samples ? std::sqrt(error_sq_sum / samples) : 0.0; }
};

class SilFleet {
 public:
  // One agent per MAV of the scenario, configured as `base` with its own id.
  SilFleet(sim::Scenario scenario, AgentConfig base = {})
      : bus_(ex_), rig_(std::move(scenario), ex_, bus_, /*direct_rtcm=*/false) {
    keys_.push_back(test_key(kGroundStation));
    for (const sim::MavStart& m : rig_.world().scenario().mavs) keys_.push_back(test_key(m.id));
    for (const sim::MavStart& m : rig_.world().scenario().mavs) {
      AgentConfig c = base;
      c.id = m.id;
      auto& slot = agents_[m.id];
      slot.signer = std::make_unique<Signer>(test_key(m.id));
      slot.verifier = std::make_unique<Verifier>(keys_);
      slot.node = std::make_unique<AgentNode>(rig_.hal(m.id), bus_, ex_, rig_.world().frame(),
                                              *slot.signer, *slot.verifier, c);
    }
    rig_.on_rtcm = [this](std::span<const std::uint8_t> frame) { relay(frame); };
    truth_timer_ = ex_.every(std::chrono::milliseconds(100), [this] { sample_truth(); });
  }

  // Starts a ground station planning `arena` for `fleet`; it sends START to the fleet once every
  // agent acknowledged its mission and reports a healthy estimator (MissionManager auto_start).
  void start_ground_station(coverage::Arena arena, FleetConfig fleet,
                            MissionManagerOptions options = {}) {
    options.auto_start = true;
    gs_ = std::make_unique<GroundStation>(bus_, ex_, keys_, std::move(arena), std::move(fleet),
                                          options);
    gs_->manager.start();
  }
  // The ground station's process dies: nothing of it runs any more.
  void kill_ground_station() {
    if (gs_ && gs_->manager.auto_started_at()) started_at_ = gs_->manager.auto_started_at();
    gs_.reset();
  }

  LockstepExecutor& ex() { return ex_; }
  InProcessBus& bus() { return bus_; }
  sim::LockstepRig& rig() { return rig_; }
  sim::World& world() { return rig_.world(); }
  AgentNode& agent(int id) { return *agents_.at(id).node; }
  GroundStation* gs() { return gs_.get(); }
  const std::map<int, TruthTrack>& tracks() const { return tracks_; }
  double min_separation() const { return min_separation_; }
  std::optional<Time> started_at() const {
    if (gs_ && gs_->manager.auto_started_at()) return gs_->manager.auto_started_at();
    return started_at_;
  }

  // Runs until every agent is LANDED (after having flown) or `limit` passes; true if all landed.
  bool run_until_landed(Duration limit) {
    const Time end = ex_.now() + limit;
    while (ex_.now() < end) {
      ex_.run_for(std::chrono::seconds(1));
      bool all = true;
      for (auto& [id, a] : agents_)
        all = all && a.node->state() == aerie_msgs::mission_state_t::LANDED;
      if (all) return true;
    }
    return false;
  }

  int collisions() { return count_events("collision"); }
  int crashes() { return count_events("crash"); }
  int count_events(const std::string& kind) {
    const std::vector<sim::Event>& ev = rig_.world().events();
    return static_cast<int>(
        std::count_if(ev.begin(), ev.end(), [&](const sim::Event& e) { return e.kind == kind; }));
  }

 private:
  void relay(std::span<const std::uint8_t> frame) {
    if (!gs_) return;  // corrections flow through the ground station only
    aerie_msgs::rtcm_t m{};
    m.relay_seq = ++gs_->relay_seq;
    m.link = aerie_msgs::rtcm_t::LINK_LCM;
    m.length = static_cast<std::int32_t>(frame.size());
    m.frame.assign(frame.begin(), frame.end());
    gs_->rtcm_pub.publish(m);
    m.link = aerie_msgs::rtcm_t::LINK_UDP_BROADCAST;
    for (auto& [id, a] : agents_) a.node->link().rtcm(m);
  }

  void sample_truth() {
    const auto& mavs = rig_.world().mavs();
    for (std::size_t i = 0; i < mavs.size(); ++i) {
      for (std::size_t j = i + 1; j < mavs.size(); ++j)
        if (!mavs[i].on_ground || !mavs[j].on_ground)
          min_separation_ = std::min(min_separation_, (mavs[i].position - mavs[j].position).norm());
      TruthTrack& t = tracks_[mavs[i].id];
      if (t.last) t.distance_m += (mavs[i].position - *t.last).norm();
      t.last = mavs[i].position;
      const auto& est = agents_.at(mavs[i].id).node->estimator().latest();
      if (est && !mavs[i].on_ground) {
        t.error_sq_sum += (est->position - mavs[i].position).squaredNorm();
        ++t.samples;
      }
    }
  }

  struct AgentSlot {
    std::unique_ptr<Signer> signer;
    std::unique_ptr<Verifier> verifier;
    std::unique_ptr<AgentNode> node;
  };

  LockstepExecutor ex_;
  InProcessBus bus_;
  sim::LockstepRig rig_;
  std::vector<SigningKey> keys_;
  std::map<int, AgentSlot> agents_;
  std::unique_ptr<GroundStation> gs_;
  std::map<int, TruthTrack> tracks_;
  double min_separation_ = std::numeric_limits<double>::infinity();
  std::optional<Time> started_at_;
  TimerHandle truth_timer_;
};

}  // namespace aerie::testing
