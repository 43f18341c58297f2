#include "sil/lockstep_mission.hpp"

#include <algorithm>
#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie::sil {

namespace {
constexpr std::int32_t kGroundStation = aerie_msgs::header_t::GROUND_STATION;
// The radio's losses draw from their own stream of the scenario's seed.
constexpr std::uint64_t kRadioLossSeed = 0x1055;
constexpr Duration kDeliveryGrace = std::chrono::milliseconds(200);
// The simulator's channels stand in for wires (sensors, truth, clock): never lost.
constexpr std::string_view kSimChannelPrefix = "AERIE_SIM_";
}  // namespace

std::optional<BoxAirspace> box_airspace(const sim::Scenario& scenario) {
  const sim::Objects& o = scenario.objects;
  if (!o.enabled) return std::nullopt;
  return BoxAirspace{o.dropbox, o.dropbox_size_m / 2 + o.dropbox_airspace_margin_m,
                     o.dropbox_airspace_height_m};
}

LockstepMission::LockstepMission(sim::Scenario scenario, LockstepMissionOptions options)
    : options_(std::move(options)),
      bus_(ex_),
      rig_(std::move(scenario), ex_, bus_, /*direct_rtcm=*/false),
      radio_(bus_, hal::derive_seed(rig_.world().scenario().seed, kRadioLossSeed),
             std::string(kSimChannelPrefix)) {
  std::vector<std::int32_t> ids;
  for (const sim::MavStart& m : rig_.world().scenario().mavs) ids.push_back(m.id);
  roster_ = simulation_roster(ids);
  std::stable_sort(options_.faults.begin(), options_.faults.end(),
                   [](const Fault& a, const Fault& b) { return a.at_s < b.at_s; });
  for (Fault& f : options_.faults) {
    if (f.kind != FaultKind::kMavLost) continue;
    if (!f.mav_id) f.mav_id = *std::max_element(ids.begin(), ids.end());
    if (std::find(ids.begin(), ids.end(), *f.mav_id) == ids.end())
      throw std::invalid_argument("fault " + to_spec(f) + ": the scenario has no MAV " +
                                  std::to_string(*f.mav_id));
  }
  for (const sim::MavStart& m : rig_.world().scenario().mavs) {
    AgentConfig c = options_.agent;
    c.id = m.id;
    // Lockstep is deterministic: frames are located in the camera reaction, none dropped.
    c.objects.worker_thread = false;
    Agent& a = agents_[m.id];
    a.signer = std::make_unique<Signer>(m.id, simulation_key(m.id));
    a.verifier = std::make_unique<Verifier>(roster_);
    a.node = std::make_unique<AgentNode>(rig_.hal(m.id), radio_, ex_, rig_.world().frame(),
                                         *a.signer, *a.verifier, c);
  }
  rig_.on_rtcm = [this](std::span<const std::uint8_t> frame) { relay(frame); };
}

LockstepMission::~LockstepMission() = default;

void LockstepMission::start_ground_station(coverage::Arena arena, FleetConfig fleet) {
  if (!scorer_)
    scorer_ = std::make_unique<BusScorer>(bus_, arena, fleet.params, fleet.points,
                                          box_airspace(rig_.world().scenario()));
  // The relay's second link (UDP broadcast in the field) hands each datagram to every agent's
  // second-link input, as RtcmUdpLink does on board.
  RtcmDatagramSink second_link = [this](std::span<const std::uint8_t> datagram) {
    auto msg = decode<aerie_msgs::rtcm_t>(datagram);
    if (!msg || !check_message(*msg).empty()) return false;
    if (!second_link_up_) return true;  // sent into a link that is down
    for (auto& [id, a] : agents_)
      if (a.node && !radio_.lose()) a.node->link().rtcm(*msg);
    return true;
  };
  // The ground station as aerie-gs composes it, on the simulated clock, with the simulated
  // base's stream fed in-process and no status log.
  GroundStationOptions o;
  o.key = simulation_key(kGroundStation);
  o.roster = roster_;
  o.arena = std::move(arena);
  o.fleet = std::move(fleet);
  o.missions = options_.manager;
  o.missions.auto_start = true;
  if (!options_.semaphore_db.empty()) {
    LeaseServerOptions lease;
    lease.database = options_.semaphore_db;
    o.semaphore = lease;
  }
  o.rtcm_feed = RtcmFeedOptions{RtcmRelayCoreOptions{"sim-base", std::chrono::seconds(5)},
                                std::move(second_link)};
  o.status_period = Duration::zero();
  o.box_sensing = true;
  o.on_event = options_.on_gs_event;
  gs_ = std::make_unique<aerie::GroundStation>(radio_, ex_, nullptr, std::move(o));
  if (!plan_) plan_ = gs_->missions()->initial_plan();
}

void LockstepMission::kill_ground_station() {
  started_at_ = started_at();
  gs_.reset();
}

std::optional<Time> LockstepMission::started_at() const {
  if (gs_ && gs_->missions()->auto_started_at()) return gs_->missions()->auto_started_at();
  return started_at_;
}

MissionManager* LockstepMission::manager() { return gs_ ? gs_->missions() : nullptr; }
LeaseServer* LockstepMission::lease_server() { return gs_ ? gs_->lease_server() : nullptr; }
EventLog* LockstepMission::event_log() { return gs_ ? &gs_->events() : nullptr; }
RtcmRelayCore* LockstepMission::relay() { return gs_ ? gs_->rtcm_core() : nullptr; }
FleetView* LockstepMission::fleet_view() { return gs_ ? &gs_->view() : nullptr; }

std::vector<int> LockstepMission::agent_ids() const {
  std::vector<int> ids;
  for (const auto& [id, a] : agents_)
    if (a.node) ids.push_back(id);
  return ids;
}

std::optional<Time> LockstepMission::next_fault_time() const {
  const std::optional<Time> start = started_at();
  if (!start || next_fault_ >= options_.faults.size()) return std::nullopt;
  return *start + from_seconds(options_.faults[next_fault_].at_s);
}

void LockstepMission::inject_due_faults() {
  while (const std::optional<Time> at = next_fault_time()) {
    if (*at > ex_.now()) return;
    inject(options_.faults[next_fault_++]);
  }
}

bool LockstepMission::run_until_landed(Duration limit) {
  const Time end = ex_.now() + limit;
  while (ex_.now() < end) {
    inject_due_faults();
    Duration slice = std::min<Duration>(std::chrono::seconds(1), end - ex_.now());
    if (const std::optional<Time> at = next_fault_time(); at && *at - ex_.now() < slice)
      slice = *at - ex_.now();
    ex_.run_for(slice);
    inject_due_faults();
    bool all = true;
    for (const auto& [id, a] : agents_)
      all = all && (!a.node || a.node->state() == aerie_msgs::mission_state_t::LANDED);
    for (const sim::MavState& m : world().mavs())
      all = all && !m.armed && (m.on_ground || m.on_deck || m.crashed);
    if (all) {
      // What the last steps published (the touchdown's events) reaches its subscribers.
      ex_.run_for(kDeliveryGrace);
      return true;
    }
  }
  return false;
}

void LockstepMission::lose_agent(int id) {
  Agent& a = agents_.at(id);
  if (!a.node) return;
  a.node.reset();
  // Nothing may call into the node that is gone.
  sim::SimHal& hal = rig_.hal(id);
  hal.on_imu({});
  hal.on_odometry({});
  hal.on_gnss({});
  hal.on_range({});
  hal.on_battery({});
  hal.on_gripper({});
  hal.on_camera({});
  world().arm(id, false);
}

void LockstepMission::inject(const Fault& f) {
  switch (f.kind) {
    case FaultKind::kGsKilled:
      kill_ground_station();
      break;
    case FaultKind::kMavLost:
      lose_agent(f.mav_id.value_or(agent_ids().empty() ? 0 : agent_ids().back()));
      break;
    case FaultKind::kRtkLinkDown:
      second_link_up_ = false;
      break;
    case FaultKind::kCorrectionsStopped:
      corrections_flowing_ = false;
      break;
    case FaultKind::kPacketLoss:
      radio_.set_loss(f.loss_probability);
      break;
  }
  const double t_s = to_seconds(world().elapsed());
  injected_.push_back({f, t_s});
  if (options_.on_fault) options_.on_fault(f, t_s);
}

void LockstepMission::relay(std::span<const std::uint8_t> frame) {
  // The base receiver's stream goes to the ground station's relay (over TCP in the field);
  // corrections reach the agents through it only.
  if (gs_ && corrections_flowing_) gs_->feed_rtcm(frame);
}

MissionScore LockstepMission::score() const { return scorer_ ? scorer_->score() : MissionScore{}; }

LandingScore LockstepMission::landing_score() const {
  return scorer_ ? scorer_->landing() : LandingScore{};
}

int LockstepMission::count_events(sim::EventKind kind) { return rig_.world().event_count(kind); }

}  // namespace aerie::sil
