// `aerie demo`: a whole simulated mission, from the deploy/ configs to DIR/summary.json.
//
//   --lockstep   the simulator, the ground station's services and every agent in this process on
//                the simulated clock (sil::LockstepMission): deterministic for a seed, as fast
//                as the CPU allows.
//   default      the same as separate processes over LCM (aerie-sim, aerie-gs, N x aerie-agent),
//                following the simulator's clock at --rate.
//
// Multi-process mode keeps LCM's multicast on this host: as is when the multicast route goes
// through loopback, else (as root) in a private network namespace it enters itself
// (loopback_multicast.hpp); --http ADDR:PORT serves the ground station's dashboard there. With
// --netns PREFIX the processes run on "hosts" instead, network namespaces made beforehand
// (deploy/netns-fleet.sh), and the bus goes where their routes send it.
//
// DIR receives summary.json (keys below), events.log (the simulator's world events, one line
// each: byte-identical for identical lockstep runs), flight.db (the telemetry recorder's SQLite
// database: `aerie log list DIR/flight.db`).
//
// summary.json: sim_time_s, wall_time_s, coverage_ratio, min_separation_m, collisions, crashes,
// exploration_makespan_s, planned_makespan_s, seed, agents_requested, mode,
// ground_station_killed_at_s (null if not), all_landed; the Challenge 3 trial:
//   discs_delivered     small objects landed in the drop box or the dropping zone (the
//                       simulator's box sensing), = discs_in_box + discs_in_zone
//   points              their points by colour (the fleet file's `points`, default red 1,
//                       green 2, blue 4, yellow 4)
//   detections          distinct tracks the agents reported DETECTED
//   pick_attempts       the agents' PICKUP_ATTEMPT reports
//   touches             magnet-on contacts with an object (the world's PICKUP + PICKUP_FAILED)
//   picks               the world's PICKUP events (the magnet latched and held the weight)
//   discs_lost          held objects lost in flight (the world's LOST)
//   dropbox_violations  times two MAVs came to be inside the drop box's airspace together
//                       (per pair; the box's footprint plus objects.dropbox_airspace_margin_m
//                       a side, up to objects.dropbox_airspace_height_m)
// Challenge 1 (a scenario with the platform; cli/demo_landing.hpp): landed, landing_time_s,
// platform_speed_kmh, touchdown_offset_m, touchdown_rel_speed_mps, aborts, unsafe_descents.
// and agents: [{id, distance_m, final_state, rtk_fix_fraction, position_rmse_m, delivered,
// points, picks, pick_attempts, touches, lost, detections}] (deliveries credited to the last MAV
// that held the object). Figures are defined in sil/mission_score.hpp. With --lockstep, also
// faults: [{spec, kind, at_s, injected_at_s}] (injected_at_s [s] since the start, null when the
// run ended before its time) and radio_messages_lost (packet-loss's drops). A lost MAV
// (mav-lost) falls: its impact is one of the crashes, and all_landed counts the others only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "protocol/constants.hpp"

namespace aerie::cli {

struct DemoOptions {
  std::filesystem::path source_dir;  // where deploy/ is (the defaults below are relative to it)
  std::filesystem::path
      scenario;                 // default deploy/scenarios/ch3.yaml; a bare name: NAME.yaml there
  std::filesystem::path arena;  // default deploy/arenas/mbzirc_ch3.yaml
  std::filesystem::path fleet;  // default deploy/fleets/mbzirc3.yaml
  int agents = 0;               // 1..the scenario's MAVs; 0: all of them (and the fleet's)
  std::optional<std::uint64_t> seed;  // default: the scenario's
  double rate = 5;                    // real-time mode: simulated / wall time
  double duration_s = 1200;           // [s] simulated; stops earlier when every agent landed
  bool pickup = true;   // false: the agents look, track and report but pick nothing (exploration)
  bool bus_log = true;  // OUT/bus.lcmlog: every message on the bus (about 0.1 GB per 20 min)
  int passes = 0;       // passes over its region each agent flies, then lands; 0: while time lasts
  bool lockstep = false;
  std::optional<double> kill_gs_at_s;  // [s] simulated, after the start
  // --lockstep: faults to inject, each `KIND@T[:ARG]` (sil/fault_plan.hpp); a bad one is refused
  // with exit 2 before anything runs.
  std::vector<std::string> faults;
  std::filesystem::path out = "build/demo";
  std::string bus_url = kDefaultBusUrl;  // multi-process mode
  // Multi-process mode: the ground station's web dashboard on ADDR:PORT, bound before the demo
  // moves into its private network namespace so this host's browser reaches it; the control
  // token goes to OUT/http-token. Unset: no dashboard.
  std::optional<std::string> http;
  // Multi-process mode: the ground station starts the mission once every MAV is ready; off, the
  // operator starts it (the dashboard's START, or `aerie command --fleet start`).
  bool auto_start = true;
  // Multi-process mode across hosts made of network namespaces: aerie-sim runs in PREFIX-sim,
  // aerie-gs in PREFIX-gs, aerie-agent N in PREFIX-mavN (through iproute2's `ip netns exec`, so
  // as root; the namespaces must exist), the demo itself where it was started (it must reach
  // the bus from there). No namespace of the demo's own then. Empty: every process here.
  std::string netns_prefix;
  // Multi-process mode: the numeric address aerie-sim serves its base's RTCM 3 stream on and
  // aerie-gs reads it from (with netns_prefix: the simulator's address on the field network).
  std::string rtcm_address = "127.0.0.1";
};

// Runs the demo, printing progress on stdout. Returns the exit code: 0 when every agent landed
// with no crash and no collision, 1 otherwise (the summary says why); 2 for bad options or
// files (one line on stderr naming what is wrong).
int run_demo(const DemoOptions& options);

}  // namespace aerie::cli
