// The ground station composed once: every service of aerie-gs, built from GroundStationOptions,
// on one executor. aerie-gs is option parsing plus this; a lockstep simulation builds the same
// object on its simulated executor with an in-process RTCM feed.
//
// What runs, in construction order (the order matters for a deterministic lockstep run):
//   1. Recorder          when options.record.database is set; every ground-station event is
//                        recorded into it as well;
//   2. MissionManager    when options.arena is set (with options.fleet): its
//                        FleetRegistry, missions, commands, operator gateway, re-planning;
//   3. HeartbeatNode     always (sender GROUND_STATION, ROLE_GROUND_STATION, 1 Hz);
//   4. RTCM relay        either RtcmRelay from options.rtcm_source (real time: its sockets on
//                        `io`), or an RtcmRelayCore fed through feed_rtcm() (options.rtcm_feed);
//      RtcmHealthPublisher with either (1 Hz on channels::kRtcmHealth);
//   5. LeaseServer       when options.semaphore is set;
//   6. TrialScore        always: delivered objects and points from the agents' object reports
//                        (and the simulated box's sensing with options.box_sensing), points
//                        per colour from the fleet file (defaults without one);
//   7. FleetView         always (the manager's registry, or its own);
//   8. the status log    one line of the fleet view every options.status_period (zero: none).
// The missions are planned and sent at the end of the constructor. Destroying the object stops
// every service at once (a killed ground station: what it wrote to files stays).
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "coverage/arena.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/fleet_registry.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/mission_manager.hpp"
#include "groundstation/recorder.hpp"
#include "groundstation/rtcm_relay.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "groundstation/trial_score.hpp"
#include "protocol/bus.hpp"
#include "protocol/executor.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/node_key.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"
#include "semaphore/lease_server.hpp"

namespace aerie {

// An RTCM stream handed to the ground station in-process (a simulated base receiver).
struct RtcmFeedOptions {
  RtcmRelayCoreOptions core;     // source name shown in the health, rate window, sender
  RtcmDatagramSink second_link;  // the second link's transport; empty: LCM only
};

struct GroundStationOptions {
  // The ground station's private key (it signs everything it sends as header_t::GROUND_STATION:
  // heartbeat, missions, commands, replies, lease answers, RTCM) and the fleet's roster, which
  // every message received is verified against. The roster must hold this key as the
  // ground_station and every agent of `fleet`.
  std::optional<PrivateKey> key;
  Roster roster;
  // Missions: the arena to plan among `fleet` (both or neither).
  std::optional<coverage::Arena> arena;
  std::optional<FleetConfig> fleet;
  MissionManagerOptions missions;  // re-planning, auto-start, time-outs
  // The drop-box semaphore server (its database file set); unset: none.
  std::optional<LeaseServerOptions> semaphore;
  // RTCM corrections: at most one of a real-time source and an in-process feed.
  std::optional<RtcmRelayOptions> rtcm_source;
  std::optional<RtcmFeedOptions> rtcm_feed;
  // Count the simulator's box landings (LANDED_OBJECT events) as the drop box's own sensing
  // (simulated runs only:
  // aerie-gs --sim-clock, the lockstep mission).
  bool box_sensing = false;
  // The telemetry recorder (database empty: none).
  RecorderOptions record;
  FleetViewOptions view;
  Duration status_period = std::chrono::seconds(5);  // one-line fleet status log; zero: none
  // Called with every ground-station event as it is logged; must not add events.
  std::function<void(const Event&)> on_event;
};

class GroundStation {
 public:
  // `io` runs the real-time relay's sockets (the same executor as `executor` unless the
  // processes follow a simulated clock); needed only with options.rtcm_source.
  // @throws std::invalid_argument for inconsistent options (no key, a key or a fleet agent the
  //         roster does not have, arena without fleet, both RTCM inputs, rtcm_source without
  //         io); what the parts
  //         throw (coverage::PlanError when the planner refuses, std::runtime_error from the
  //         semaphore database, the recorder or the relay's source).
  // @pre bus, executor and io outlive the ground station.
  GroundStation(Bus& bus, Executor& executor, RealtimeExecutor* io, GroundStationOptions options);
  ~GroundStation();
  GroundStation(const GroundStation&) = delete;
  GroundStation& operator=(const GroundStation&) = delete;

  // The next bytes of the in-process RTCM stream, in order, any chunking.
  // @pre options.rtcm_feed was set.
  void feed_rtcm(std::span<const std::uint8_t> bytes);

  // The parts; null when not running.
  MissionManager* missions() { return missions_.get(); }
  const MissionManager* missions() const { return missions_.get(); }
  LeaseServer* lease_server() { return lease_ ? &*lease_ : nullptr; }
  RtcmRelay* rtcm_relay() { return rtcm_relay_.get(); }
  RtcmRelayCore* rtcm_core() { return rtcm_core_.get(); }
  Recorder* recorder() { return recorder_.get(); }
  FleetView& view() { return *view_; }
  const TrialScore& score() const { return *score_; }
  const FleetRegistry& registry() const { return view_->registry(); }
  EventLog& events() { return events_; }
  // The relay's health, when a relay runs.
  std::optional<RtcmRelayHealth> rtcm_health() const;

 private:
  GroundStationOptions options_;
  std::unique_ptr<Recorder> recorder_;
  Signer signer_;
  Verifier verifier_;
  EventLog events_;
  std::unique_ptr<MissionManager> missions_;
  std::optional<HeartbeatNode> heartbeat_;
  std::unique_ptr<RtcmRelay> rtcm_relay_;
  std::unique_ptr<RtcmRelayCore> rtcm_core_;
  std::unique_ptr<RtcmHealthPublisher> rtcm_health_;
  std::optional<LeaseServer> lease_;
  std::unique_ptr<TrialScore> score_;
  std::unique_ptr<FleetView> view_;
  TimerHandle status_log_;
};

}  // namespace aerie
