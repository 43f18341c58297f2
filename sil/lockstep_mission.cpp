#include "sil/lockstep_mission.hpp"

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie::sil {

namespace {
constexpr std::int32_t kGroundStation = aerie_msgs::header_t::GROUND_STATION;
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
      rig_(std::move(scenario), ex_, bus_, /*direct_rtcm=*/false) {
  std::vector<std::int32_t> ids;
  for (const sim::MavStart& m : rig_.world().scenario().mavs) ids.push_back(m.id);
  roster_ = simulation_roster(ids);
  for (const sim::MavStart& m : rig_.world().scenario().mavs) {
    AgentConfig c = options_.agent;
    c.id = m.id;
    // Lockstep is deterministic: frames are located in the camera reaction, none dropped.
    c.objects.worker_thread = false;
    Agent& a = agents_[m.id];
    a.signer = std::make_unique<Signer>(m.id, simulation_key(m.id));
    a.verifier = std::make_unique<Verifier>(roster_);
    a.node = std::make_unique<AgentNode>(rig_.hal(m.id), bus_, ex_, rig_.world().frame(), *a.signer,
                                         *a.verifier, c);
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
    for (auto& [id, a] : agents_) a.node->link().rtcm(*msg);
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
  gs_ = std::make_unique<aerie::GroundStation>(bus_, ex_, nullptr, std::move(o));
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
  for (const auto& [id, a] : agents_) ids.push_back(id);
  return ids;
}

bool LockstepMission::run_until_landed(Duration limit) {
  const Time end = ex_.now() + limit;
  while (ex_.now() < end) {
    ex_.run_for(std::min<Duration>(std::chrono::seconds(1), end - ex_.now()));
    bool all = true;
    for (const auto& [id, a] : agents_)
      all = all && a.node->state() == aerie_msgs::mission_state_t::LANDED;
    if (all) return true;
  }
  return false;
}

void LockstepMission::relay(std::span<const std::uint8_t> frame) {
  // The base receiver's stream goes to the ground station's relay (over TCP in the field);
  // corrections reach the agents through it only.
  if (gs_) gs_->feed_rtcm(frame);
}

MissionScore LockstepMission::score() const { return scorer_ ? scorer_->score() : MissionScore{}; }

LandingScore LockstepMission::landing_score() const {
  return scorer_ ? scorer_->landing() : LandingScore{};
}

int LockstepMission::count_events(sim::EventKind kind) { return rig_.world().event_count(kind); }

}  // namespace aerie::sil
