#include "agent/tracking/object_tracker.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "agent/tracking/hungarian.hpp"

namespace aerie::tracking {

using Vec5 = Eigen::Matrix<double, 5, 1>;
using Mat5 = Eigen::Matrix<double, 5, 5>;

ObjectTracker::ObjectTracker(TrackerConfig config) : config_(config) {}

void ObjectTracker::predict(Track& t, double t_s) const {
  const double dt = t_s - t.stamp_s;
  if (!(dt > 0)) return;
  if (t.moving) {
    // Constant 2-D velocity with white acceleration noise q: per horizontal axis
    // Q = q [dt^3/3, dt^2/2; dt^2/2, dt].
    Mat5 f = Mat5::Identity();
    f(0, 3) = dt;
    f(1, 4) = dt;
    const double q = config_.moving_acceleration;
    Mat5 qm = Mat5::Zero();
    for (int a = 0; a < 2; ++a) {
      qm(a, a) = q * dt * dt * dt / 3;
      qm(a, 3 + a) = qm(3 + a, a) = q * dt * dt / 2;
      qm(3 + a, 3 + a) = q * dt;
    }
    qm(2, 2) = config_.static_position_walk * dt;
    t.x = f * t.x;
    t.p = f * t.p * f.transpose() + qm;
  } else {
    for (int a = 0; a < 3; ++a) t.p(a, a) += config_.static_position_walk * dt;
  }
  t.stamp_s = t_s;
}

std::vector<int> ObjectTracker::update(double t_s, const std::vector<Measurement>& detections) {
  if (started_ && t_s < now_s_) throw std::invalid_argument("tracker: frames out of order");
  started_ = true;
  now_s_ = t_s;
  for (Track& t : tracks_) predict(t, t_s);
  const double inf = std::numeric_limits<double>::infinity();
  Eigen::MatrixXd cost(static_cast<Eigen::Index>(detections.size()),
                       static_cast<Eigen::Index>(tracks_.size()));
  for (std::size_t i = 0; i < detections.size(); ++i)
    for (std::size_t j = 0; j < tracks_.size(); ++j) {
      const Measurement& m = detections[i];
      const Track& t = tracks_[j];
      const double d = (m.position - t.position()).norm();
      const bool gated = m.colour == t.colour && m.large == t.large && d <= config_.gate_m;
      cost(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = gated ? d : inf;
    }
  const std::vector<int> assigned = hungarian(cost);

  std::vector<int> ids(detections.size(), 0);
  for (std::size_t i = 0; i < detections.size(); ++i) {
    const Measurement& m = detections[i];
    const int j = assigned[i];
    if (j >= 0) {
      Track& t = tracks_[static_cast<std::size_t>(j)];
      Eigen::Matrix<double, 3, 5> h = Eigen::Matrix<double, 3, 5>::Zero();
      h.leftCols<3>().setIdentity();
      const Eigen::Matrix3d s =
          h * t.p * h.transpose() + m.variance_m2 * Eigen::Matrix3d::Identity();
      const Eigen::Matrix<double, 5, 3> k = t.p * h.transpose() * s.inverse();
      t.x += k * (m.position - t.position());
      t.p = (Mat5::Identity() - k * h) * t.p;
      t.seen_s = t_s;
      ++t.hits;
      ids[i] = t.id;
      continue;
    }
    Track t;
    t.id = next_id_++;
    t.colour = m.colour;
    t.large = m.large;
    t.moving = !m.large && m.colour == config_.moving_colour;
    t.x.head<3>() = m.position;
    t.p = Mat5::Zero();
    t.p.topLeftCorner<3, 3>() = m.variance_m2 * Eigen::Matrix3d::Identity();
    const double sv = t.moving ? config_.moving_speed_std_mps : 0;
    t.p(3, 3) = t.p(4, 4) = std::max(sv * sv, 1e-12);
    t.stamp_s = t.seen_s = t_s;
    t.hits = 1;
    t.confirm_needed = config_.confirm_after;
    tracks_.push_back(t);
    ids[i] = t.id;
  }
  // Forget tracks not seen for a while.
  std::erase_if(tracks_, [&](const Track& t) { return t_s - t.seen_s > config_.forget_after_s; });
  return ids;
}

}  // namespace aerie::tracking
