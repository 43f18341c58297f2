#include "agent/landing/platform_landing.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>
#include <utility>

namespace aerie::landing {

namespace {

constexpr double kPi = 3.14159265358979323846;

double yaw_of(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d r = q.toRotationMatrix();
  return std::atan2(r(1, 0), r(0, 0));
}

PlannerMode mode_of(LandingState s) {
  switch (s) {
    case LandingState::kSearch:
      return PlannerMode::kSearch;
    case LandingState::kLand:
      return PlannerMode::kFinalApproach;
    default:
      return PlannerMode::kFollow;
  }
}

// The tracker's position uncertainty as the detector's prior radius: three standard deviations
// of its larger axis, at least half a metre.
double prior_radius(const PlatformEstimate& deck) {
  const Eigen::Matrix2d& c = deck.covariance;
  const double mid = (c(0, 0) + c(1, 1)) / 2, half = (c(0, 0) - c(1, 1)) / 2;
  const double var = mid + std::sqrt(half * half + c(0, 1) * c(1, 0));
  return std::clamp(3 * std::sqrt(std::max(var, 0.0)), 0.5, 3.0);
}

}  // namespace

PlatformLanding::PlatformLanding(hal::Hal& hal, Executor& executor, PlatformConfig config,
                                 Pose pose)
    : hal_(hal),
      executor_(executor),
      config_(std::move(config)),
      pose_(std::move(pose)),
      planner_(config_.planner),
      safety_(config_.safety) {
  machine_.on_enter = [this](LandingState from, LandingState to, LandingEvent e) {
    spdlog::info("platform landing: {} -> {} on {}", name_of(from), name_of(to), name_of(e));
    aligned_since_.reset();
    unsafe_run_ = 0;
    if (to == LandingState::kAbort) ++aborts_;
    if (to == LandingState::kLanded) hal_.arm(false);
  };
}

PlatformLanding::~PlatformLanding() { stop(); }

void PlatformLanding::start(const Eigen::Vector2d& centre_m, double heading_deg) {
  stop();
  TrackShape shape = config_.track;
  shape.centre_m = centre_m;
  shape.heading_deg = heading_deg;
  filter_.reset();
  search_.reset();
  track_centre_ = centre_m;
  track_.emplace(Track::figure_eight(shape));
  filter_ = std::make_unique<PlatformFilter>(*track_, config_.tracker, config_.task.seed);
  search_.emplace(*track_, config_.search);
  searched_at_.reset();
  machine_.reset();
  last_frame_.reset();
  last_seen_.reset();
  aligned_since_.reset();
  contact_since_.reset();
  window_.clear();
  frames_ = detections_ = unsafe_run_ = 0;
  last_safety_.reset();
  plan_.reset();
  active_ = true;
  hal_.on_camera([this](const hal::CameraFrame& f) { on_frame(f); });
  hal_.on_range([this](const hal::RangeSample& r) { on_range(r); });
  spdlog::info("platform landing: searching the track at ({:.1f}, {:.1f}), heading {:.1f} deg",
               centre_m.x(), centre_m.y(), heading_deg);
}

void PlatformLanding::stop() {
  if (!active_) return;
  active_ = false;
  hal_.on_camera({});
  hal_.on_range({});
  plan_.reset();
}

void PlatformLanding::on_frame(const hal::CameraFrame& f) {
  if (!active_ || landed() || !f.bgr) return;
  const std::optional<estimation::Estimate> est = pose_();
  if (!est) return;
  const Time now = executor_.now();
  const hal::CameraIntrinsics& k = f.intrinsics;
  if (f.bgr->size() != static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height) * 3) {
    spdlog::warn("platform landing: a frame of {} bytes is not {} x {} BGR: skipped", f.bgr->size(),
                 k.width, k.height);
    return;
  }
  // The detector is made for the camera of the first frame (and again should it change).
  const auto same = [&](const hal::CameraIntrinsics& a) {
    return a.model == k.model && a.width == k.width && a.height == k.height && a.fx == k.fx &&
           a.fy == k.fy && a.cx == k.cx && a.cy == k.cy && a.k1 == k.k1 && a.k2 == k.k2;
  };
  if (!detector_ || !same(detector_->camera().intrinsics())) {
    detector_.emplace(CameraModel(k, config_.task.max_view_angle_deg * kPi / 180),
                      config_.detector);
    hover_footprint_.reset();
  }
  // The search's footprint: level at the search altitude, at the heading the plans keep.
  if (!hover_footprint_)
    hover_footprint_.emplace(detector_->camera(), f.body_from_camera.toRotationMatrix(),
                             config_.planner.search_altitude_m - config_.deck_height_m,
                             plan_ ? plan_yaw_ : yaw_of(est->orientation), config_.footprint);
  filter_->predict(last_frame_ ? std::max(to_seconds(f.stamp - *last_frame_), 0.0) : 0.0);
  last_frame_ = f.stamp;
  ++frames_;

  // The camera's pose at the exposure: the estimate moved on to the frame's stamp.
  Eigen::Isometry3d world_from_body = Eigen::Isometry3d::Identity();
  world_from_body.linear() = est->orientation.toRotationMatrix();
  world_from_body.translation() = est->position + est->velocity * to_seconds(f.stamp - est->stamp);
  Eigen::Isometry3d body_from_camera = Eigen::Isometry3d::Identity();
  body_from_camera.linear() = f.body_from_camera.toRotationMatrix();
  body_from_camera.translation() = f.camera_in_body;

  const PlatformEstimate before = filter_->estimate();
  TrackPrior prior;
  prior.track = &*track_;
  prior.across_sigma_m = config_.tracker.across_sigma_m;
  prior.across_limit_m = config_.tracker.across_limit_m;
  // The region of interest only while the prediction is fresh from a sighting: a prediction
  // that has lost the deck must not keep the detector from finding it elsewhere in the frame.
  if (before.converged && last_seen_ &&
      to_seconds(f.stamp - *last_seen_) <= config_.task.converged_seen_s) {
    prior.predicted = before.position;
    prior.predicted_radius_m = prior_radius(before);
  }
  // The frame's bytes are the HAL's, shared and immutable; the detector only reads them.
  const cv::Mat image(k.height, k.width, CV_8UC3, const_cast<std::uint8_t*>(f.bgr->data()));
  const std::vector<PlatformDetection> found =
      detector_->detect(image, world_from_body * body_from_camera, config_.deck_height_m, prior);
  const bool seen = !found.empty();
  if (seen) {
    filter_->update(found.front().position);
    last_seen_ = f.stamp;
    ++detections_;
  } else if (machine_.state() == LandingState::kSearch && !prior.predicted) {
    // The whole frame was searched: where the deck would have been found, it is not.
    filter_->unseen(DetectionFootprint(detector_->camera(), world_from_body * body_from_camera,
                                       config_.deck_height_m, config_.footprint),
                    config_.task.detection_probability);
  }
  window_.emplace_back(now, seen);
  const Duration window = from_seconds(config_.task.aligned_for_s);
  while (!window_.empty() && now - window_.front().first > window) window_.erase(window_.begin());

  const PlatformEstimate deck = filter_->estimate();
  events(now, *est, deck);
  if (active_ && !landed()) replan(now, *est, deck);
}

void PlatformLanding::events(Time now, const estimation::Estimate& e,
                             const PlatformEstimate& deck) {
  const LandingTaskConfig& c = config_.task;
  const auto seen_within = [&](double s) {
    return last_seen_ && to_seconds(now - *last_seen_) <= s;
  };
  const double height = e.position.z() - config_.deck_height_m;  // over the deck plane
  switch (machine_.state()) {
    case LandingState::kSearch:
      if (deck.converged && seen_within(c.converged_seen_s)) fire(LandingEvent::kConverged);
      break;
    case LandingState::kFollow: {
      if (!deck.converged || !seen_within(c.lost_after_s)) {
        fire(LandingEvent::kLost);
        break;
      }
      const double offset = (e.position.head<2>() - deck.position).norm();
      const double rel_speed = (e.velocity.head<2>() - deck.velocity).norm();
      int hits = 0;
      for (const auto& [t, hit] : window_) hits += hit ? 1 : 0;
      const double rate = window_.empty() ? 0.0 : hits / static_cast<double>(window_.size());
      const bool aligned = offset <= c.align_radius_m && rel_speed <= c.align_speed_mps &&
                           std::abs(height - config_.planner.follow_height_m) <= c.align_height_m &&
                           rate >= c.align_detection_rate;
      if (!aligned) {
        aligned_since_.reset();
      } else {
        if (!aligned_since_) aligned_since_ = now;
        if (to_seconds(now - *aligned_since_) >= c.aligned_for_s) fire(LandingEvent::kAligned);
      }
      break;
    }
    case LandingState::kLand:
      if (height > c.blind_height_m && (!deck.converged || !seen_within(c.lost_after_s)))
        fire(LandingEvent::kLost);
      break;
    case LandingState::kAbort:
      if (height >= config_.planner.follow_height_m - c.climbed_margin_m)
        fire(LandingEvent::kClimbed);
      break;
    default:
      break;
  }
}

void PlatformLanding::on_range(const hal::RangeSample& r) {
  if (!active_ || machine_.state() != LandingState::kLand) return;
  const std::optional<estimation::Estimate> est = pose_();
  if (!est) return;
  const LandingTaskConfig& c = config_.task;
  const Time now = executor_.now();
  // Touchdown: the legs on the deck (the lidar at their height) and the descent stopped.
  if (r.valid && r.range_m <= c.contact_range_m && est->velocity.z() > -c.contact_speed_mps) {
    spdlog::info("platform landing: contact at range {:.3f} m, motors off", r.range_m);
    fire(LandingEvent::kContact);
    return;
  }
  if (est->position.z() - config_.deck_height_m > c.safety_below_m) return;
  const PlatformEstimate deck = filter_->estimate();
  SafetyInput in;
  in.mav_position = est->position;
  in.mav_covariance = est->position_cov;
  in.attitude = est->orientation;
  in.range_m = r.range_m;
  in.range_valid = r.valid;
  in.deck_position =
      deck.position + deck.velocity * (last_frame_ ? to_seconds(now - *last_frame_) : 0.0);
  in.deck_covariance = deck.covariance;
  in.deck_z_m = config_.deck_height_m;
  last_safety_ = safety_.check(in);
  unsafe_run_ = last_safety_->safe() ? 0 : unsafe_run_ + 1;
  if (unsafe_run_ >= c.unsafe_samples) {
    spdlog::info("platform landing: unsafe descent (over the deck {:.2f}, beam {:.2f}): aborting",
                 last_safety_->over_deck_distance, last_safety_->beam_distance);
    fire(LandingEvent::kUnsafe);
  }
}

void PlatformLanding::fire(LandingEvent ev) {
  if (!machine_.handle(ev)) spdlog::warn("platform landing: {}", machine_.refusal());
}

void PlatformLanding::replan(Time now, const estimation::Estimate& e,
                             const PlatformEstimate& deck) {
  PlanRequest req;
  req.mode = mode_of(machine_.state());
  // From the plan being flown when the MAV is on it (a smooth reference), else from the
  // estimate.
  req.mav.position = e.position;
  req.mav.velocity = e.velocity;
  if (plan_) {
    const KinematicState on = plan_->at(std::max(to_seconds(now - plan_at_), 0.0));
    req.mav.acceleration = on.acceleration;
    if ((on.position - e.position).norm() < 0.5 && (on.velocity - e.velocity).norm() < 0.5) {
      req.mav.position = on.position;
      req.mav.velocity = on.velocity;
    }
  }
  req.search_xy = track_centre_;
  if (req.mode == PlannerMode::kSearch) {
    if (!searched_at_ || to_seconds(now - *searched_at_) >= config_.task.search_period_s ||
        !search_->current()) {
      search_->choose(*filter_, e.position.head<2>(), e.velocity.head<2>(), *hover_footprint_);
      searched_at_ = now;
    }
    req.search_xy = search_->current()->xy;
  } else {
    search_->reset();
  }
  req.deck_z_m = config_.deck_height_m;
  req.platform_position = deck.position;
  req.platform_velocity = deck.velocity;
  std::vector<PredictedPoint> future;
  if (req.mode != PlannerMode::kSearch) {
    future = filter_->predict_trajectory(planner_.config().horizon_s + 0.2, 0.1, 100,
                                         config_.deck_height_m);
    req.platform = future;
  }
  try {
    Plan p = planner_.plan(req);
    if (p.segments.empty()) return;
    if (!plan_) plan_yaw_ = yaw_of(e.orientation);
    plan_ = std::move(p);
    plan_at_ = now;
  } catch (const std::invalid_argument& x) {
    spdlog::warn("platform landing: no plan: {}", x.what());
  }
}

const std::optional<SearchPoint>& PlatformLanding::search_point() const {
  static const std::optional<SearchPoint> none;
  return search_ ? search_->current() : none;
}

std::vector<navigation::Setpoint> PlatformLanding::horizon(Time now, Duration step,
                                                           int count) const {
  std::vector<navigation::Setpoint> out;
  if (!plan_ || !active_) return out;
  out.reserve(static_cast<std::size_t>(std::max(count, 0)));
  for (int i = 0; i < count; ++i) {
    const Time t = now + step * i;
    const KinematicState s = plan_->at(std::max(to_seconds(t - plan_at_), 0.0));
    navigation::Setpoint sp;
    sp.stamp = t;
    sp.position = s.position;
    sp.velocity = s.velocity;
    sp.acceleration = s.acceleration;
    sp.yaw = plan_yaw_;
    out.push_back(sp);
  }
  return out;
}

}  // namespace aerie::landing
