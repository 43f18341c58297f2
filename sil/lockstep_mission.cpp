#include "sil/lockstep_mission.hpp"

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "groundstation/fleet_view.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"

namespace aerie::sil {

namespace {
constexpr std::int32_t kGroundStation = aerie_msgs::header_t::GROUND_STATION;
}  // namespace

SigningKey simulation_key(std::int32_t id) {
  SigningKey k;
  k.id = id;
  for (int i = 0; i < 32; ++i) k.secret.push_back(static_cast<std::uint8_t>(id * 31 + i * 7 + 1));
  return k;
}

struct LockstepMission::GroundStation {
  GroundStation(Bus& bus, LockstepExecutor& ex, const std::vector<SigningKey>& keys,
                coverage::Arena arena, FleetConfig fleet, const LockstepMissionOptions& o,
                RtcmDatagramSink second_link)
      : signer(simulation_key(kGroundStation)),
        verifier(keys),
        log(with_hook(o.on_gs_event)),
        manager(bus, ex, signer, verifier, std::move(arena), std::move(fleet), log,
                with_auto_start(o.manager)),
        heartbeat(bus, ex, kGroundStation, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION),
        relay(bus, ex, RtcmRelayCoreOptions{"sim-base", std::chrono::seconds(5), kGroundStation},
              std::move(second_link)),
        relay_health(bus, ex, [this] { return relay.health(); }) {
    if (!o.semaphore_db.empty()) {
      LeaseServerOptions lo;
      lo.database = o.semaphore_db;
      lease.emplace(bus, ex, signer, verifier, lo);
    }
    view.emplace(bus, ex, log, &manager, lease ? &*lease : nullptr,
                 [this] { return relay.health(); });
  }
  static EventLog with_hook(std::function<void(const aerie::Event&)> hook) {
    EventLog l;
    l.on_event = std::move(hook);
    return l;
  }
  static MissionManagerOptions with_auto_start(MissionManagerOptions m) {
    m.auto_start = true;
    return m;
  }

  Signer signer;
  Verifier verifier;
  EventLog log;
  MissionManager manager;
  HeartbeatNode heartbeat;
  RtcmRelayCore relay;
  RtcmHealthPublisher relay_health;
  std::optional<LeaseServer> lease;
  std::optional<FleetView> view;
};

LockstepMission::LockstepMission(sim::Scenario scenario, LockstepMissionOptions options)
    : options_(std::move(options)),
      bus_(ex_),
      rig_(std::move(scenario), ex_, bus_, /*direct_rtcm=*/false) {
  keys_.push_back(simulation_key(kGroundStation));
  for (const sim::MavStart& m : rig_.world().scenario().mavs) keys_.push_back(simulation_key(m.id));
  for (const sim::MavStart& m : rig_.world().scenario().mavs) {
    AgentConfig c = options_.agent;
    c.id = m.id;
    Agent& a = agents_[m.id];
    a.signer = std::make_unique<Signer>(simulation_key(m.id));
    a.verifier = std::make_unique<Verifier>(keys_);
    a.node = std::make_unique<AgentNode>(rig_.hal(m.id), bus_, ex_, rig_.world().frame(), *a.signer,
                                         *a.verifier, c);
  }
  rig_.on_rtcm = [this](std::span<const std::uint8_t> frame) { relay(frame); };
}

LockstepMission::~LockstepMission() = default;

void LockstepMission::start_ground_station(coverage::Arena arena, FleetConfig fleet) {
  if (!scorer_) scorer_ = std::make_unique<BusScorer>(bus_, arena, fleet.params);
  // The relay's second link (UDP broadcast in the field) hands each datagram to every agent's
  // second-link input, as RtcmUdpLink does on board.
  RtcmDatagramSink second_link = [this](std::span<const std::uint8_t> datagram) {
    auto msg = decode<aerie_msgs::rtcm_t>(datagram);
    if (!msg) return false;
    for (auto& [id, a] : agents_) a.node->link().rtcm(*msg);
    return true;
  };
  gs_ = std::make_unique<GroundStation>(bus_, ex_, keys_, std::move(arena), std::move(fleet),
                                        options_, std::move(second_link));
  gs_->manager.start();
  if (!plan_) plan_ = gs_->manager.initial_plan();
}

void LockstepMission::kill_ground_station() {
  started_at_ = started_at();
  gs_.reset();
}

std::optional<Time> LockstepMission::started_at() const {
  if (gs_ && gs_->manager.auto_started_at()) return gs_->manager.auto_started_at();
  return started_at_;
}

MissionManager* LockstepMission::manager() { return gs_ ? &gs_->manager : nullptr; }
LeaseServer* LockstepMission::lease_server() { return gs_ && gs_->lease ? &*gs_->lease : nullptr; }
EventLog* LockstepMission::event_log() { return gs_ ? &gs_->log : nullptr; }
RtcmRelayCore* LockstepMission::relay() { return gs_ ? &gs_->relay : nullptr; }
FleetView* LockstepMission::fleet_view() { return gs_ && gs_->view ? &*gs_->view : nullptr; }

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
  if (gs_) gs_->relay.feed(frame);
}

MissionScore LockstepMission::score() const { return scorer_ ? scorer_->score() : MissionScore{}; }

int LockstepMission::count_events(sim::EventKind kind) { return rig_.world().event_count(kind); }

}  // namespace aerie::sil
