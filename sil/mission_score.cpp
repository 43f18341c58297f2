#include "sil/mission_score.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::sil {

namespace {
// Truth kept per MAV for odometry that arrives after the truth of its instant [us].
constexpr std::int64_t kHistoryUs = 2'000'000;

Eigen::Vector3d vec(const aerie_msgs::vec3_t& v) { return {v.x, v.y, v.z}; }

// The footprint swept from a to b at their mean true height; nullopt on the ground.
std::optional<coverage::Swath> swath(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     const ScoreOptions& o) {
  const double h = std::max(0.5 * (a.z() + b.z()), 0.0);
  const double width = 2 * h * std::tan(o.fov_deg * std::numbers::pi / 360);
  if (width <= 0) return std::nullopt;
  return coverage::Swath{a.head<2>(), b.head<2>(), width, o.aspect * width};
}
}  // namespace

MissionScorer::MissionScorer(coverage::FreeArea area, ScoreOptions options)
    : area_(std::move(area)), options_(options) {}

void MissionScorer::close_segment(Track& t, const Eigen::Vector3d& end) {
  if (auto s = swath(t.segment_start, end, options_)) swaths_.push_back(*s);
  t.segment_start = end;
}

void MissionScorer::truth(const aerie_msgs::sim_ground_truth_t& msg) {
  std::vector<std::pair<Eigen::Vector3d, bool>> mavs;
  for (const aerie_msgs::body_state_t& b : msg.bodies) {
    if (b.kind != aerie_msgs::body_state_t::KIND_MAV) continue;
    const Eigen::Vector3d p = vec(b.position);
    const bool airborne = p.z() > options_.airborne_height_m;
    mavs.emplace_back(p, airborne);
    Track& t = tracks_[b.id];
    if (t.last) t.distance += (p - *t.last).norm();
    t.history.emplace_back(msg.header.utime, p);
    while (t.history.size() > 2 && t.history.front().first < msg.header.utime - kHistoryUs)
      t.history.pop_front();
    while (!t.pending.empty() && compare(t, t.pending.front())) t.pending.pop_front();
    if (t.exploring) {
      if (!t.in_segment) {
        t.segment_start = p;
        t.in_segment = true;
      } else if ((p - t.segment_start).head<2>().norm() >= options_.segment_m) {
        close_segment(t, p);
      }
    } else if (t.in_segment) {
      close_segment(t, p);
      t.in_segment = false;
    }
    t.last = p;
    t.last_utime = msg.header.utime;
  }
  for (std::size_t i = 0; i < mavs.size(); ++i)
    for (std::size_t j = i + 1; j < mavs.size(); ++j)
      if (mavs[i].second || mavs[j].second)
        min_separation_ = std::min(min_separation_, (mavs[i].first - mavs[j].first).norm());
  if (options_.dropbox) {
    std::vector<int> inside;
    for (const aerie_msgs::body_state_t& b : msg.bodies)
      if (b.kind == aerie_msgs::body_state_t::KIND_MAV &&
          options_.dropbox->contains(vec(b.position)))
        inside.push_back(b.id);
    std::set<std::pair<int, int>> now;
    for (std::size_t i = 0; i < inside.size(); ++i)
      for (std::size_t j = i + 1; j < inside.size(); ++j)
        now.emplace(std::min(inside[i], inside[j]), std::max(inside[i], inside[j]));
    for (const auto& pair : now)
      if (!sharing_box_.contains(pair)) ++dropbox_violations_;
    sharing_box_ = std::move(now);
  }
}

void MissionScorer::status(const aerie_msgs::agent_status_t& msg) {
  Track& t = tracks_[msg.agent_id];
  const std::int8_t s = msg.mission_state.value;
  t.state = constant_name<aerie_msgs::mission_state_t>(s);
  const bool exploring = s == aerie_msgs::mission_state_t::EXPLORE;
  if (exploring && !explore_first_) explore_first_ = msg.header.utime;
  if (t.exploring && !exploring) explore_last_ = msg.header.utime;
  if (exploring) explore_last_ = std::max(explore_last_.value_or(0), msg.header.utime);
  t.exploring = exploring;
  if (s != aerie_msgs::mission_state_t::IDLE && s != aerie_msgs::mission_state_t::LANDED) {
    ++t.reports_airborne;
    if (msg.rtk_fix.value == aerie_msgs::rtk_fix_t::FIXED) ++t.reports_fixed;
  }
}

bool MissionScorer::compare(Track& t, const aerie_msgs::odometry_t& o) {
  const std::int64_t u = o.header.utime;
  if (t.history.empty() || u > t.history.back().first) return false;
  if (u < t.history.front().first) return true;  // older than the truth kept: not scored
  auto after = std::lower_bound(t.history.begin(), t.history.end(), u,
                                [](const auto& h, std::int64_t v) { return h.first < v; });
  Eigen::Vector3d truth = after->second;
  if (after->first != u) {
    const auto before = std::prev(after);
    const double f =
        static_cast<double>(u - before->first) / static_cast<double>(after->first - before->first);
    truth = before->second + f * (after->second - before->second);
  }
  if (truth.z() > options_.airborne_height_m) {
    t.error_sq += (vec(o.position) - truth).squaredNorm();
    ++t.error_n;
  }
  return true;
}

void MissionScorer::odometry(const aerie_msgs::odometry_t& msg) {
  Track& t = tracks_[msg.agent_id];
  if (compare(t, msg)) return;
  t.pending.push_back(msg);
  while (t.pending.size() > 1000) t.pending.pop_front();
}

void MissionScorer::event(const aerie_msgs::sim_event_t& msg) {
  using K = aerie_msgs::sim_event_kind_t;
  const std::int8_t kind = msg.kind.value;
  ++events_received_[kind];
  int& counted = events_counted_[kind];
  counted = std::max({counted, msg.kind_count, events_received_[kind]});
  if (kind == K::LANDED_OBJECT) delivery(msg);
  if (msg.body <= 0) return;
  Track& t = tracks_[msg.body];
  switch (kind) {
    case K::PICKUP:
      ++t.picks;
      ++t.touches;
      break;
    case K::PICKUP_FAILED:
      ++t.touches;
      break;
    case K::LOST:
      ++t.lost;
      break;
    default:
      break;
  }
}

void MissionScorer::delivery(const aerie_msgs::sim_event_t& msg) {
  // "in_box red", "dropping_zone yellow", "outside blue"; large objects (orange) are not discs.
  const std::string& d = msg.detail;
  const std::size_t space = d.find(' ');
  const std::string where = d.substr(0, space);
  if (where != "in_box" && where != "dropping_zone") return;
  const auto colour =
      space == std::string::npos ? std::nullopt : PointsTable::colour(d.substr(space + 1));
  if (!colour || *colour == aerie_msgs::object_color_t::ORANGE) return;
  const int p = options_.points.points(*colour);
  (where == "in_box" ? in_box_ : in_zone_) += 1;
  points_ += p;
  if (msg.body > 0) {
    Track& t = tracks_[msg.body];
    ++t.delivered;
    t.points += p;
  }
}

void MissionScorer::object_report(const aerie_msgs::object_report_t& msg) {
  using R = aerie_msgs::object_report_t;
  Track& t = tracks_[msg.agent_id];
  if (msg.event == R::DETECTED) t.tracks_detected.insert(msg.track_id);
  if (msg.event == R::PICKUP_ATTEMPT) ++t.pick_attempts;
}

MissionScore MissionScorer::score() const {
  MissionScore s;
  std::vector<coverage::Swath> swaths = swaths_;
  for (const auto& [id, t] : tracks_) {
    if (t.in_segment && t.last)  // the piece being flown counts too
      if (auto open = swath(t.segment_start, *t.last, options_)) swaths.push_back(*open);
    AgentScore a;
    a.id = id;
    a.distance_m = t.distance;
    a.final_state = t.state;
    a.rtk_fix_fraction =
        t.reports_airborne ? static_cast<double>(t.reports_fixed) / t.reports_airborne : 0.0;
    a.position_rmse_m = t.error_n ? std::sqrt(t.error_sq / t.error_n) : 0.0;
    a.odometry_samples = t.error_n;
    a.delivered = t.delivered;
    a.points = t.points;
    a.picks = t.picks;
    a.pick_attempts = t.pick_attempts;
    a.touches = t.touches;
    a.lost = t.lost;
    a.detections = static_cast<int>(t.tracks_detected.size());
    s.agents.push_back(a);
    s.detections += a.detections;
    s.pick_attempts += a.pick_attempts;
  }
  using K = aerie_msgs::sim_event_kind_t;
  const auto counted = [this](std::int8_t kind) {
    const auto it = events_counted_.find(kind);
    return it != events_counted_.end() ? it->second : 0;
  };
  s.discs_delivered = in_box_ + in_zone_;
  s.discs_in_box = in_box_;
  s.discs_in_zone = in_zone_;
  s.points = points_;
  s.touches = counted(K::PICKUP) + counted(K::PICKUP_FAILED);
  s.picks = counted(K::PICKUP);
  s.discs_lost = counted(K::LOST);
  s.dropbox_violations = dropbox_violations_;
  s.coverage_ratio = swaths.empty() ? 0.0 : coverage::coverage_ratio(area_, swaths);
  s.min_separation_m = min_separation_;
  if (explore_first_ && explore_last_)
    s.exploration_makespan_s = static_cast<double>(*explore_last_ - *explore_first_) * 1e-6;
  return s;
}

}  // namespace aerie::sil
