#include "groundstation/logged_fleet.hpp"

#include <algorithm>
#include <chrono>
#include <string_view>

#include "aerie_msgs/ack_t.hpp"
#include "aerie_msgs/dropbox_grant_t.hpp"
#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "groundstation/trial_score.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/signing.hpp"

namespace aerie {

namespace {

using H = aerie_msgs::header_t;

bool agent_id(std::int32_t id) { return id >= 1 && id <= H::MAX_AGENT; }

// The message in `data` when it decodes and passes its content check.
template <class T>
std::optional<T> read(std::span<const std::uint8_t> data) {
  Expected<T> m = decode<T>(data);
  if (!m || !check_message(*m).empty()) return std::nullopt;
  return std::move(m).value();
}

coverage::Ring ring_of(const aerie_msgs::polygon_t& p) {
  coverage::Ring r;
  const std::size_t n = std::min(p.east.size(), p.north.size());
  r.reserve(n);
  for (std::size_t i = 0; i < n; ++i) r.emplace_back(p.east[i], p.north[i]);
  return r;
}

bool same_ring(const aerie_msgs::polygon_t& a, const aerie_msgs::polygon_t& b) {
  return a.east == b.east && a.north == b.north;
}

coverage::Arena arena_of(const aerie_msgs::arena_t& a) {
  coverage::Arena arena;
  arena.origin.latitude_deg = a.origin_latitude;
  arena.origin.longitude_deg = a.origin_longitude;
  arena.origin.height_m = a.origin_height;
  arena.boundary.outer = ring_of(a.boundary.outer);
  for (const auto& h : a.boundary.holes) arena.boundary.holes.push_back(ring_of(h));
  int n = 0;
  for (const auto& k : a.keepouts) {
    ++n;
    const bool dz = a.dropping_zone.num_points > 0 && same_ring(k, a.dropping_zone);
    arena.keepouts.push_back({dz ? "DZ" : "keepout " + std::to_string(n), ring_of(k)});
  }
  // The message always carries a drop box; (0, 0, 0) is what an arena without one sends.
  if (a.dropbox.x != 0 || a.dropbox.y != 0 || a.dropbox.z != 0)
    arena.dropbox = Eigen::Vector2d(a.dropbox.x, a.dropbox.y);
  return arena;
}

// The last element of a time-ordered vector with `at` <= t, or nullptr.
template <class V>
auto newest(const V& v, Time t) -> decltype(&v.front()) {
  auto it = std::upper_bound(v.begin(), v.end(), t, [](Time x, const auto& e) { return x < e.at; });
  return it == v.begin() ? nullptr : &*std::prev(it);
}

std::optional<Time> newest_time(const std::vector<Time>& v, Time t) {
  auto it = std::upper_bound(v.begin(), v.end(), t);
  if (it == v.begin()) return std::nullopt;
  return *std::prev(it);
}

template <class V>
void sort_by_time(V& v) {
  std::stable_sort(v.begin(), v.end(), [](const auto& a, const auto& b) { return a.at < b.at; });
}

}  // namespace

LoggedFleet::LoggedFleet(const TelemetryDb& db, LoggedFleetOptions options)
    : options_(options), info_(flight(db, options.flight)) {
  const auto began = std::chrono::steady_clock::now();
  start_ = from_utime(info_.start_utime);
  end_ = from_utime(std::max(info_.last_utime, info_.start_utime));
  read_rows(db);
  read_events(db);
  for (auto& [id, m] : mavs_) {
    std::sort(m.heard.begin(), m.heard.end());
    sort_by_time(m.odometry);
    sort_by_time(m.status);
    sort_by_time(m.missions);
    sort_by_time(m.acks);
    m.from_start = !m.missions.empty();
    has_plan_ = has_plan_ || m.from_start;
  }
  sort_by_time(grants_);
  sort_by_time(releases_);
  sort_by_time(health_);
  sort_by_time(reports_);
  sort_by_time(box_events_);
  stats_.index_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - began).count();
}

LoggedFleet::~LoggedFleet() = default;

void LoggedFleet::read_rows(const TelemetryDb& db) {
  // "+flight": a scan in row order, reading only the rows of the fleet model's channels (the
  // time index would visit every row of the flight, the simulator's ones included).
  sqlite::Statement q = db.prepare(
      "SELECT recv_utime, channel, data FROM messages WHERE +flight = ?1 AND (channel IN ("
      "'AERIE_HEARTBEAT', 'AERIE_STATUS', 'AERIE_ODOMETRY', 'AERIE_ACK', 'AERIE_DROPBOX_GRANT',"
      " 'AERIE_DROPBOX_RELEASE', 'AERIE_RTCM_HEALTH', 'AERIE_OBJECT', 'AERIE_SIM_EVENT')"
      " OR channel GLOB 'AERIE_MISSION_*')");
  q.bind(1, options_.flight);
  while (q.step()) {
    ++stats_.rows;
    add_row(q.column_text(1), from_utime(q.column_int64(0)), q.column_blob(2));
  }
}

void LoggedFleet::add_row(std::string_view channel, Time at, std::span<const std::uint8_t> data) {
  bool kept = false;
  if (channel == channels::kHeartbeat) {
    if (auto m = read<aerie_msgs::heartbeat_t>(data)) {
      if (m->role == aerie_msgs::heartbeat_t::ROLE_AGENT && agent_id(m->header.sender)) {
        mavs_[m->header.sender].heard.push_back(at);
        return;  // other nodes' heartbeats are not the fleet's: not counted as skipped
      }
      if (m->role != aerie_msgs::heartbeat_t::ROLE_AGENT) return;
    }
  } else if (channel == channels::kAgentStatus) {
    if (auto m = read<aerie_msgs::agent_status_t>(data);
        m && agent_id(m->agent_id) && m->header.sender == m->agent_id) {
      Mav& mav = mavs_[m->agent_id];
      mav.heard.push_back(at);
      mav.status.push_back({at, std::move(*m)});
      kept = true;
    }
  } else if (channel == channels::kOdometry) {
    if (auto m = read<aerie_msgs::odometry_t>(data);
        m && agent_id(m->agent_id) && m->header.sender == m->agent_id) {
      mavs_[m->agent_id].odometry.push_back(
          {at, Eigen::Vector3d(m->position.x, m->position.y, m->position.z),
           Eigen::Vector3d(m->velocity.x, m->velocity.y, m->velocity.z)});
      kept = true;
    }
  } else if (channel.starts_with(channels::kMissionPrefix)) {
    if (auto m = read<aerie_msgs::mission_t>(data); m && m->header.sender == H::GROUND_STATION &&
                                                    agent_id(m->agent_id) &&
                                                    channel == channels::mission(m->agent_id)) {
      std::vector<Mission>& missions = mavs_[m->agent_id].missions;
      const bool resend = std::any_of(missions.begin(), missions.end(), [&](const Mission& x) {
        return x.mission.mission_id == m->mission_id;
      });
      if (!resend) {
        LoggedMission lm;
        lm.id = m->agent_id;
        lm.mission_id = m->mission_id;
        lm.sent_at = at;
        lm.altitude_m = m->altitude;
        for (const auto& r : m->regions) lm.regions.push_back(ring_of(r.outer));
        for (const auto& w : m->waypoints) lm.path.emplace_back(w.position.x, w.position.y);
        lm.launch = Eigen::Vector2d(m->launch.x, m->launch.y);
        missions.push_back({at, std::move(lm), arena_of(m->arena)});
      }
      kept = true;
    }
  } else if (channel == channels::kAck) {
    if (auto m = read<aerie_msgs::ack_t>(data); m && m->header.sender == m->agent_id) {
      if (m->subject == aerie_msgs::ack_t::SUBJECT_MISSION && m->accepted)
        mavs_[m->agent_id].acks.push_back({at, m->ref_id});
      kept = true;
    }
  } else if (channel == channels::kDropboxGrant) {
    if (auto m = read<aerie_msgs::dropbox_grant_t>(data);
        m && m->header.sender == H::GROUND_STATION) {
      const auto lease = std::chrono::microseconds(
          std::max<std::int64_t>(0, m->lease_expiry_utime - m->header.utime));
      grants_.push_back({at, at + lease, m->agent_id, m->fencing_token});
      kept = true;
    }
  } else if (channel == channels::kDropboxRelease) {
    if (auto m = read<aerie_msgs::dropbox_release_t>(data); m && m->header.sender == m->agent_id) {
      releases_.push_back({at, m->agent_id, m->fencing_token});
      kept = true;
    }
  } else if (channel == channels::kRtcmHealth) {
    if (auto m = read<aerie_msgs::rtcm_relay_health_t>(data)) {
      health_.push_back({at, std::move(*m)});
      kept = true;
    }
  } else if (channel == channels::kObjectReport) {
    if (auto m = read<aerie_msgs::object_report_t>(data); m && m->header.sender == m->agent_id) {
      reports_.push_back({at, std::move(*m)});
      kept = true;
    }
  } else if (channel == channels::kSimEvent) {
    if (auto m = read<aerie_msgs::sim_event_t>(data); m && m->header.sender == H::SIMULATOR) {
      box_events_.push_back({at, std::move(*m)});
      kept = true;
    }
  }
  if (!kept) ++stats_.skipped;
}

void LoggedFleet::read_events(const TelemetryDb& db) {
  sqlite::Statement q = db.prepare(
      "SELECT utime, agent, kind, text FROM events WHERE flight = ?1 ORDER BY utime, id");
  q.bind(1, options_.flight);
  while (q.step()) {
    Event e;
    e.seq = events_.size() + 1;
    e.at = from_utime(q.column_int64(0));
    e.agent = q.column_int(1);
    // The recorder stores an event's level as its kind; other kinds (gs_started) are news.
    e.level = enum_from_name<EventLevel>(q.column_text(2)).value_or(EventLevel::kInfo);
    e.text = std::string(q.column_text(3));
    events_.push_back(std::move(e));
  }
  std::stable_sort(events_.begin(), events_.end(),
                   [](const Event& a, const Event& b) { return a.at < b.at; });
}

std::optional<int> LoggedFleet::holder_at(Time t) const {
  const Grant* g = newest(grants_, t);
  if (g == nullptr || t >= g->until) return std::nullopt;
  for (auto it = std::upper_bound(releases_.begin(), releases_.end(), g->at,
                                  [](Time x, const Release&r) { return x < r.at; });
       it != releases_.end() && it->at <= t; ++it)
    if (it->agent == g->agent && it->fencing_token == g->fencing_token) return std::nullopt;
  return g->agent;
}

void LoggedFleet::add_score(FleetSnapshot& snap, Time t) const {
  // The live score, fed the same messages up to t (it subscribes to a bus nothing publishes on).
  LockstepExecutor executor(t);
  InProcessBus bus(executor);
  Verifier verifier{Roster{}};
  EventLog log;
  TrialScoreOptions so;
  so.box_sensing = !box_events_.empty();
  TrialScore score(bus, executor, verifier, log, so);
  for (const Report& r : reports_) {
    if (r.at > t) break;
    score.report(r.msg);
  }
  for (const BoxEvent& e : box_events_) {
    if (e.at > t) break;
    score.box_event(e.msg);
  }
  for (MavView& v : snap.mavs) set_score(v, score);
  snap.score = score_view(score);
}

FleetSnapshot LoggedFleet::snapshot_at(Time t) const {
  t = std::clamp(t, start_, end_);
  FleetSnapshot snap;
  snap.at = t;
  snap.semaphore_holder = holder_at(t);
  FleetTotals& tot = snap.totals;
  for (const auto& [id, m] : mavs_) {
    const std::optional<Time> heard = newest_time(m.heard, t);
    const Odometry* odo = newest(m.odometry, t);
    if (!m.from_start && !heard && odo == nullptr) continue;  // not known yet at t
    MavView v;
    v.id = id;
    if (const Mission* mission = newest(m.missions, t)) {
      v.mission_sent = mission->mission.mission_id;
      for (const Ack& a : m.acks) {
        if (a.at > t) break;
        if (a.mission_id == v.mission_sent) v.mission_acked = true;
      }
    }
    v.link = !heard                             ? LinkState::kNeverHeard
             : t - *heard < options_.lost_after ? LinkState::kUp
                                                : LinkState::kLost;
    std::optional<Time> last_message = heard;
    if (odo != nullptr) {
      if (!last_message || odo->at > *last_message) last_message = odo->at;
      v.has_odometry = true;
      v.odometry_age_s = to_seconds(t - odo->at);
      v.position = odo->position;
      v.velocity = odo->velocity;
    }
    if (last_message) v.link_age_s = to_seconds(t - *last_message);
    if (const Status* st = newest(m.status, t)) set_status(v, st->msg);
    v.semaphore_holder = snap.semaphore_holder == id;
    add_to_totals(tot, v);
    snap.mavs.push_back(std::move(v));
  }
  if (const std::optional<LoggedPlan> plan = plan_at(t)) tot.replans = plan->replans;
  if (const Health* h = newest(health_, t)) snap.rtk = from_message(h->msg);
  add_score(snap, t);
  const auto end = std::upper_bound(events_.begin(), events_.end(), t,
                                    [](Time x, const Event& e) { return x < e.at; });
  const auto n = std::min<std::ptrdiff_t>(end - events_.begin(),
                                          static_cast<std::ptrdiff_t>(options_.event_capacity));
  snap.events.assign(end - n, end);
  snap.events_total = static_cast<std::uint64_t>(end - events_.begin());
  return snap;
}

std::optional<LoggedPlan> LoggedFleet::plan_at(Time t) const {
  if (!has_plan_) return std::nullopt;
  t = std::clamp(t, start_, end_);
  LoggedPlan plan;
  const Mission* arena_from = nullptr;  // the newest mission up to t, else the first one
  const Mission* first = nullptr;
  std::uint64_t hash = 1;
  for (const auto& [id, m] : mavs_) {
    if (m.missions.empty()) continue;
    if (first == nullptr || m.missions.front().at < first->at) first = &m.missions.front();
    const Mission* current = newest(m.missions, t);
    if (current == nullptr) continue;
    if (arena_from == nullptr || current->at > arena_from->at) arena_from = current;
    LoggedMission lm = current->mission;
    for (const Ack& a : m.acks) {
      if (a.at > t) break;
      if (a.mission_id == lm.mission_id) lm.acked = true;
    }
    plan.replans = std::max(plan.replans, static_cast<int>(current - m.missions.data()));
    hash = hash * 1000003u + static_cast<std::uint64_t>(lm.mission_id) + (lm.acked ? 1u : 0u);
    plan.arena.launches[id] = lm.launch;
    plan.missions.emplace(id, std::move(lm));
  }
  const coverage::Arena& a = (arena_from != nullptr ? arena_from : first)->arena;
  std::map<int, Eigen::Vector2d> launches = std::move(plan.arena.launches);
  plan.arena = a;
  plan.arena.launches = std::move(launches);
  plan.signature = hash;
  return plan;
}

std::optional<Eigen::Vector3d> LoggedFleet::position_at(int id, Time t) const {
  const auto it = mavs_.find(id);
  if (it == mavs_.end()) return std::nullopt;
  const Odometry* odo = newest(it->second.odometry, t);
  if (odo == nullptr) return std::nullopt;
  return odo->position;
}

}  // namespace aerie
