#include "cli/run_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <stdexcept>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/dropbox_deny_t.hpp"
#include "aerie_msgs/dropbox_request_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/message_checks.hpp"

namespace aerie::cli {

namespace {

using H = aerie_msgs::header_t;
using K = aerie_msgs::sim_event_kind_t;

template <class T>
std::optional<T> read(std::span<const std::uint8_t> data) {
  auto m = decode<T>(data);
  if (!m || !check_message(*m).empty()) return std::nullopt;
  return std::move(*m);
}

bool is_agent(std::int32_t id) { return id >= 1 && id <= H::MAX_AGENT; }

// Appends `name` from t on, merging with the span before when it is the same name.
void extend(std::vector<StateSpan>& spans, double t, const std::string& name) {
  if (!spans.empty()) {
    spans.back().t1_s = t;
    if (spans.back().name == name) return;
  }
  spans.push_back({t, t, name});
}

struct Odometry {
  double t_s;
  Eigen::Vector3d p;
};

// The newest odometry at or before t, if it is at most `max_age` old.
const Odometry* newest(const std::vector<Odometry>& odom, double t, double max_age) {
  auto it = std::upper_bound(odom.begin(), odom.end(), t,
                             [](double v, const Odometry& o) { return v < o.t_s; });
  if (it == odom.begin()) return nullptr;
  --it;
  return t - it->t_s <= max_age ? &*it : nullptr;
}

// "42 s" under a minute, else "M:SS".
std::string seconds(double t) {
  const long s = std::lround(t);
  if (s < 60) return fmt::format("{} s", s);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

RunReport read_run_report(const std::filesystem::path& flight_db) {
  const TelemetryDb db = open_log(flight_db);
  const std::vector<FlightInfo> flights = list_flights(db);
  if (flights.empty())
    throw std::runtime_error("flight log '" + flight_db.string() + "': no flight in it");
  RunReport r;
  r.flight = flights.back();
  // A simulated run's rows carry their simulated time (the recorder may stamp them on the wall
  // clock: aerie-gs --sim-clock): the report is on simulated time then, rows without it skipped.
  std::int64_t t0 = r.flight.start_utime, t1 = r.flight.last_utime;
  std::string time_column = "recv_utime";
  if (db.user_version() >= 2) {
    sqlite::Statement span =
        db.prepare("SELECT min(sim_utime), max(sim_utime) FROM messages WHERE flight = ?1");
    span.bind(1, r.flight.id);
    if (span.step() && !span.is_null(0)) {
      t0 = span.column_int64(0);
      t1 = span.column_int64(1);
      time_column = "sim_utime";
    }
  }
  r.duration_s = static_cast<double>(t1 - t0) * 1e-6;
  const auto secs = [t0](std::int64_t utime) { return static_cast<double>(utime - t0) * 1e-6; };

  std::map<int, MavRun> mavs;
  std::map<int, std::vector<Odometry>> odometry;
  std::vector<aerie_msgs::sim_event_t> sim_events;
  std::vector<double> sim_event_t;
  sqlite::Statement q = db.prepare(
      fmt::format("SELECT {0}, channel, data FROM messages WHERE +flight = ?1 AND {0} NOT NULL "
                  "AND channel IN ('AERIE_STATUS', 'AERIE_ODOMETRY', 'AERIE_SIM_EVENT', "
                  "'AERIE_DROPBOX_REQUEST', 'AERIE_DROPBOX_DENY') ORDER BY {0}, id",
                  time_column));
  q.bind(1, r.flight.id);
  while (q.step()) {
    const double t = secs(q.column_int64(0));
    const std::string_view channel = q.column_text(1);
    const std::span<const std::uint8_t> data = q.column_blob(2);
    if (channel == channels::kOdometry) {
      if (auto m = read<aerie_msgs::odometry_t>(data);
          m && is_agent(m->agent_id) && m->header.sender == m->agent_id) {
        const Eigen::Vector3d p(m->position.x, m->position.y, m->position.z);
        odometry[m->agent_id].push_back({t, p});
        MavRun& mav = mavs[m->agent_id];
        if (mav.track.empty() || t - mav.track.back().t_s >= kTrackStepS)
          mav.track.push_back({t, p});
      }
    } else if (channel == channels::kAgentStatus) {
      if (auto m = read<aerie_msgs::agent_status_t>(data);
          m && is_agent(m->agent_id) && m->header.sender == m->agent_id) {
        MavRun& mav = mavs[m->agent_id];
        extend(mav.states, t, name_of(m->mission_state));
        extend(mav.rtk_fix, t, name_of(m->rtk_fix));
        mav.rtk_age.push_back({t, m->rtk_correction_age});
      }
    } else if (channel == channels::kSimEvent) {
      if (auto m = read<aerie_msgs::sim_event_t>(data); m && m->header.sender == H::SIMULATOR) {
        sim_events.push_back(std::move(*m));
        sim_event_t.push_back(t);
      }
    } else if (channel == channels::kDropboxRequest) {
      if (auto m = read<aerie_msgs::dropbox_request_t>(data);
          m && is_agent(m->agent_id) && m->header.sender == m->agent_id)
        ++mavs[m->agent_id].lease_requests;
    } else if (channel == channels::kDropboxDeny) {
      if (auto m = read<aerie_msgs::dropbox_deny_t>(data); m && is_agent(m->agent_id))
        ++mavs[m->agent_id].lease_denials;
    }
  }
  for (auto& [id, mav] : mavs) {
    mav.id = id;
    // The last status holds until the next would have come (1 Hz).
    for (auto* spans : {&mav.states, &mav.rtk_fix})
      if (!spans->empty()) spans->back().t1_s = std::min(spans->back().t1_s + 1.0, r.duration_s);
    for (const StateSpan& s : mav.states) mav.time_in_state_s[s.name] += s.t1_s - s.t0_s;
    // An odometry row without a later status: the track ends where the odometry does.
    if (const auto it = odometry.find(id);
        it != odometry.end() && !mav.track.empty() && mav.track.back().t_s < it->second.back().t_s)
      mav.track.push_back({it->second.back().t_s, it->second.back().p});
    r.mavs.push_back(std::move(mav));
  }

  for (std::size_t i = 0; i < sim_events.size(); ++i) {
    const aerie_msgs::sim_event_t& e = sim_events[i];
    const std::int8_t k = e.kind.value;
    if (k != K::PICKUP && k != K::LANDED_OBJECT && k != K::COLLISION && k != K::CRASH) continue;
    // LANDED_OBJECT's detail is "PLACE COLOUR" (sim/world.cpp): the place is kept.
    std::string detail = e.detail.substr(0, e.detail.find(' '));
    PlacedEvent p{sim_event_t[i], name_of(e.kind), e.body, std::move(detail), std::nullopt};
    const double max_age = std::numeric_limits<double>::infinity();
    if (const auto it = odometry.find(e.body); it != odometry.end())
      if (const Odometry* o = newest(it->second, p.t_s, max_age)) p.at = o->p.head<2>();
    r.events.push_back(std::move(p));
  }

  if (odometry.size() >= 2) {
    for (double t = 0; t <= r.duration_s; t += kSeparationStepS) {
      std::vector<Eigen::Vector3d> at;
      for (const auto& [id, odom] : odometry)
        if (const Odometry* o = newest(odom, t, 2 * kSeparationStepS)) at.push_back(o->p);
      if (at.size() < 2) continue;
      double d = std::numeric_limits<double>::infinity();
      for (std::size_t a = 0; a < at.size(); ++a)
        for (std::size_t b = a + 1; b < at.size(); ++b) d = std::min(d, (at[a] - at[b]).norm());
      r.separation.push_back({t, d});
    }
  }

  LoggedFleetOptions lo;
  lo.flight = r.flight.id;
  const LoggedFleet fleet(db, lo);
  r.plan = fleet.plan_at(fleet.end());
  return r;
}

std::string summary_table(const RunReport& report, const sil::MissionScore& score) {
  // The states a Challenge 3 mission goes through, in flying order; others follow as seen.
  std::vector<std::string> states;
  for (const char* s :
       {"IDLE", "TAKEOFF", "EXPLORE", "PICKUP", "DROPOFF", "RETURN", "LAND", "LANDED"}) {
    for (const MavRun& m : report.mavs)
      if (m.time_in_state_s.count(s)) {
        states.emplace_back(s);
        break;
      }
  }
  for (const MavRun& m : report.mavs)
    for (const auto& [name, t] : m.time_in_state_s)
      if (std::find(states.begin(), states.end(), name) == states.end()) states.push_back(name);

  std::set<int> ids;
  for (const MavRun& m : report.mavs) ids.insert(m.id);
  for (const sil::AgentScore& a : score.agents) ids.insert(a.id);

  std::string out = fmt::format("{:>4} {:>9} {:>6} {:>5} {:>9} {:>6}", "MAV", "distance", "detect",
                                "picks", "delivered", "denied");
  for (const std::string& s : states) out += fmt::format(" {:>8}", s.substr(0, 8));
  out += "\n";
  for (int id : ids) {
    const auto a = std::find_if(score.agents.begin(), score.agents.end(),
                                [id](const sil::AgentScore& s) { return s.id == id; });
    const auto m = std::find_if(report.mavs.begin(), report.mavs.end(),
                                [id](const MavRun& r) { return r.id == id; });
    const bool scored = a != score.agents.end(), logged = m != report.mavs.end();
    out += fmt::format("{:>4} {:>9} {:>6} {:>5} {:>9} {:>6}", id,
                       scored ? fmt::format("{:.0f} m", a->distance_m) : "-",
                       scored ? std::to_string(a->detections) : "-",
                       scored ? std::to_string(a->picks) : "-",
                       scored ? std::to_string(a->delivered) : "-",
                       logged ? std::to_string(m->lease_denials) : "-");
    for (const std::string& s : states) {
      std::string cell = "-";
      if (logged)
        if (const auto t = m->time_in_state_s.find(s); t != m->time_in_state_s.end())
          cell = seconds(t->second);
      out += fmt::format(" {:>8}", cell);
    }
    out += "\n";
  }
  int denials = 0;
  for (const MavRun& m : report.mavs) denials += m.lease_denials;
  out += fmt::format(
      "fleet: {} discs delivered ({} in the box, {} in the zone), {} points; min separation "
      "{:.2f} m; drop-box lease denials (waits) {}\n",
      score.discs_delivered, score.discs_in_box, score.discs_in_zone, score.points,
      score.min_separation_m, denials);
  return out;
}

}  // namespace aerie::cli
