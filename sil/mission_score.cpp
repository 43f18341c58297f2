#include "sil/mission_score.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/rtk_fix_t.hpp"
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
    s.agents.push_back(a);
  }
  s.coverage_ratio = swaths.empty() ? 0.0 : coverage::coverage_ratio(area_, swaths);
  s.min_separation_m = min_separation_;
  if (explore_first_ && explore_last_)
    s.exploration_makespan_s = static_cast<double>(*explore_last_ - *explore_first_) * 1e-6;
  return s;
}

}  // namespace aerie::sil
