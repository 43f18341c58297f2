// A whole mission in one process on the simulated clock: the simulator world with its base
// receiver, one real AgentNode per MAV on its SimHal, and the ground station's services (mission
// manager planning with coverage/, heartbeat, drop-box semaphore server, correction relay), all
// on one LockstepExecutor and one InProcessBus. Deterministic for a given scenario and seed.
// What `aerie demo --lockstep` runs and what the SIL mission tests use.
//
// Every agent talks to the ground station through the bus only, as in the field: each node signs
// with its own key (deterministic simulation keys, protocol/simulation_keys.hpp) and verifies
// against one roster of every node's public key (roster()). The scorer
// (BusScorer) listens on the bus like any other node; only it and the scoring read ground
// truth.
//
// Faults (fault_plan.hpp) are injected at their time after START while run_until_landed runs:
// the agents and the ground station reach the bus through a LossyBus (radio()), which loses
// nothing until a packet-loss fault.
#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agent/agent_node.hpp"
#include "coverage/arena.hpp"
#include "groundstation/event_log.hpp"
#include "groundstation/fleet_config.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/ground_station.hpp"
#include "groundstation/mission_manager.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/roster.hpp"
#include "protocol/signing.hpp"
#include "semaphore/lease_server.hpp"
#include "sil/bus_scorer.hpp"
#include "sil/fault_plan.hpp"
#include "sil/lossy_bus.hpp"
#include "sim/lockstep_rig.hpp"

namespace aerie::sil {

struct LockstepMissionOptions {
  AgentConfig agent;                   // for every agent (its id is set per MAV)
  MissionManagerOptions manager;       // auto_start is forced on
  std::filesystem::path semaphore_db;  // empty: no drop-box semaphore server
  // Every ground-station event as it is logged (e.g. into the telemetry recorder).
  std::function<void(const aerie::Event&)> on_gs_event;
  // Injected by run_until_landed once their time after START has come, in time order.
  std::vector<Fault> faults;
  // Called as each fault is injected, with the simulated time [s] since the mission's start.
  std::function<void(const Fault&, double t_s)> on_fault;
};

// A fault as it was injected: when [s] since the mission's start, and for mav-lost which MAV.
struct InjectedFault {
  Fault fault;
  double t_s = 0;
};

// The drop box's airspace of a scenario (its objects' box, margin and height); unset without
// objects.
std::optional<BoxAirspace> box_airspace(const sim::Scenario& scenario);

class LockstepMission {
 public:
  // One agent per MAV of `scenario`. The ground station is not running until
  // start_ground_station(). @throws as Scenario, World and AgentNode; std::invalid_argument for
  // a mav-lost fault naming a MAV the scenario does not have.
  explicit LockstepMission(sim::Scenario scenario, LockstepMissionOptions options = {});
  ~LockstepMission();
  LockstepMission(const LockstepMission&) = delete;
  LockstepMission& operator=(const LockstepMission&) = delete;

  // Starts the ground station on `arena` and `fleet`: plans, sends the missions, and STARTs the
  // fleet once every agent acknowledged and is healthy. @throws coverage::PlanError.
  void start_ground_station(coverage::Arena arena, FleetConfig fleet);
  // The ground station's process dies: nothing of it runs any more (its semaphore database
  // stays, as a file would).
  void kill_ground_station();
  bool ground_station_running() const { return gs_ != nullptr; }

  // Runs until every agent not lost is LANDED and the world has every MAV at rest with its
  // motors off (on the ground, on the deck or crashed), then 0.2 s more for the touchdown's
  // events to reach their subscribers; or for at most `limit`. True if all landed. Injects the
  // options' faults as their time comes.
  bool run_until_landed(Duration limit);

  // MAV `id` is lost: its agent node is destroyed (its HAL's handlers cleared) and the world
  // disarms its motors, so it falls. @throws std::out_of_range for an id that is not an agent's.
  void lose_agent(int id);
  // Injects one fault now (see fault_plan.hpp).
  void inject(const Fault& fault);
  // The faults injected so far, in order.
  const std::vector<InjectedFault>& injected_faults() const { return injected_; }

  LockstepExecutor& executor() { return ex_; }
  InProcessBus& bus() { return bus_; }
  sim::LockstepRig& rig() { return rig_; }
  sim::World& world() { return rig_.world(); }
  // @pre `id` is one of agent_ids().
  AgentNode& agent(int id) { return *agents_.at(id).node; }
  // The agents not lost, in id order.
  std::vector<int> agent_ids() const;
  // The bus as the agents and the ground station reach it (the radio, lossy under packet-loss).
  LossyBus& radio() { return radio_; }
  MissionManager* manager();
  LeaseServer* lease_server();
  EventLog* event_log();
  // The ground station's correction relay (between the simulated base and the agents).
  RtcmRelayCore* relay();
  FleetView* fleet_view();
  // The public keys and roles of every node of the run.
  const Roster& roster() const { return roster_; }
  // When the ground station sent START (kept after it was killed).
  std::optional<Time> started_at() const;
  // The initial plan, kept after the ground station was killed.
  const std::optional<coverage::Plan>& plan() const { return plan_; }

  // Scoring from the bus (truth, status, odometry) and the world's event log.
  MissionScore score() const;
  // Challenge 1's figures from the same bus (landed, touchdown, unsafe descents, crashes).
  LandingScore landing_score() const;
  // Events of `kind` (a sim_event_kind_t constant) the world has logged so far.
  int count_events(sim::EventKind kind);

 private:
  struct Agent {
    std::unique_ptr<Signer> signer;
    std::unique_ptr<Verifier> verifier;
    std::unique_ptr<AgentNode> node;
  };
  void relay(std::span<const std::uint8_t> frame);
  // The next fault not yet injected, if START was sent.
  std::optional<Time> next_fault_time() const;
  void inject_due_faults();

  LockstepMissionOptions options_;
  LockstepExecutor ex_;
  InProcessBus bus_;
  sim::LockstepRig rig_;
  LossyBus radio_;
  bool second_link_up_ = true;
  bool corrections_flowing_ = true;
  std::size_t next_fault_ = 0;  // into options_.faults, sorted by time
  std::vector<InjectedFault> injected_;
  Roster roster_;
  std::map<int, Agent> agents_;
  std::unique_ptr<aerie::GroundStation> gs_;
  std::optional<coverage::Plan> plan_;
  std::optional<Time> started_at_;
  std::unique_ptr<BusScorer> scorer_;
};

}  // namespace aerie::sil
