#include "agent/landing/platform_filter.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace aerie::landing {

PlatformFilter::PlatformFilter(const Track& track, FilterConfig config, std::uint64_t seed)
    : track_(track), config_(config), rng_(seed) {
  if (config_.particles < 1) throw std::invalid_argument("platform filter: particles must be >= 1");
  if (!(config_.across_sigma_m > 0 && config_.measurement_sigma_m > 0 &&
        config_.across_limit_m > 0 && config_.speed_noise_mps >= 0 &&
        config_.speed_sigma_mps >= 0 && config_.steering_noise_rad >= 0))
    throw std::invalid_argument("platform filter: sigmas and limits must be positive");
  reset();
}

double PlatformFilter::truncated_offset() {
  boost::random::normal_distribution<double> n(0, config_.across_sigma_m);
  for (;;) {
    const double d = n(rng_);
    if (std::abs(d) <= config_.across_limit_m) return d;
  }
}

double PlatformFilter::prior_speed() {
  boost::random::normal_distribution<double> n(config_.speed_mps, config_.speed_sigma_mps);
  return std::max(0.0, n(rng_));
}

void PlatformFilter::reset() {
  const auto n = static_cast<std::size_t>(config_.particles);
  positions_valid_ = false;
  particles_.resize(n);
  std::uniform_real_distribution<double> along(0, track_.length());
  std::bernoulli_distribution forward(0.5);
  for (Particle& p : particles_) {
    p.s = along(rng_);
    p.d = truncated_offset();
    p.dir = forward(rng_) ? 1 : -1;
    p.v = prior_speed();
    p.weight = 1.0 / static_cast<double>(n);
  }
}

void PlatformFilter::predict(double dt) {
  if (dt <= 0) return;
  positions_valid_ = false;
  boost::random::normal_distribution<double> nv(0, config_.speed_noise_mps);
  boost::random::normal_distribution<double> nphi(0, config_.steering_noise_rad);
  const double lim = config_.across_limit_m;
  const double len = track_.length();
  for (Particle& p : particles_) {
    p.v = std::max(0.0, p.v + nv(rng_));
    p.s += p.dir * p.v * dt;
    if (p.s >= len) p.s -= len;
    if (p.s < 0) p.s += len;
    // Lateral displacement of a small steering angle (sin phi = phi within 1e-4 relative at the
    // noise's scale).
    p.d += p.v * dt * nphi(rng_);
    if (p.d > lim) p.d = 2 * lim - p.d;
    if (p.d < -lim) p.d = -2 * lim - p.d;
  }
}

void PlatformFilter::update(const Eigen::Vector2d& z) {
  const double k = 0.5 / (config_.measurement_sigma_m * config_.measurement_sigma_m);
  log_l_.resize(particles_.size());
  positions_.resize(particles_.size());
  tangents_.resize(particles_.size());
  double best = 1e300;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    positions_[i] = track_.position(particles_[i].s, particles_[i].d, tangents_[i]);
    const double e = (positions_[i] - z).squaredNorm() * k;
    log_l_[i] = e;
    best = std::min(best, e);
  }
  const double gate = 0.5 * config_.reseed_gate_sigma * config_.reseed_gate_sigma;
  if (best > gate) {
    // Nobody explains it: reseed a share of the particles at the detection, then weigh all.
    const auto near = track_.nearest(z);
    if (!near) return;  // far off the track: not the platform
    std::uniform_int_distribution<std::size_t> pick(0, particles_.size() - 1);
    boost::random::normal_distribution<double> jitter(0, config_.measurement_sigma_m);
    const auto m =
        static_cast<std::size_t>(config_.reseed_fraction * static_cast<double>(particles_.size()));
    for (std::size_t j = 0; j < m; ++j) {
      const std::size_t i = pick(rng_);
      Particle& p = particles_[i];
      p.s = track_.wrap(near->s + jitter(rng_));
      p.d =
          std::clamp(near->offset + jitter(rng_), -config_.across_limit_m, config_.across_limit_m);
      p.dir = j % 2 == 0 ? 1 : -1;
      p.v = prior_speed();
      p.weight = 1.0 / static_cast<double>(particles_.size());
      positions_[i] = track_.position(p.s, p.d, tangents_[i]);
      log_l_[i] = (positions_[i] - z).squaredNorm() * k;
    }
    best = *std::min_element(log_l_.begin(), log_l_.end());
  }
  double sum = 0;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    particles_[i].weight *= std::exp(best - log_l_[i]);
    sum += particles_[i].weight;
  }
  if (!(sum > 0)) {
    reset();
    return;
  }
  positions_valid_ = true;
  double sum2 = 0;
  for (Particle& p : particles_) {
    p.weight /= sum;
    sum2 += p.weight * p.weight;
  }
  if (1.0 / sum2 < config_.resample_below * static_cast<double>(particles_.size())) resample();
}

double PlatformFilter::unseen(const DetectionFootprint& footprint, double detection_probability) {
  const double keep = 1 - std::clamp(detection_probability, 0.0, 1.0);
  if (!(keep > 0))
    throw std::invalid_argument("platform filter: detection_probability must be < 1");
  const std::size_t n = particles_.size();
  positions_.resize(n);
  tangents_.resize(n);
  const Eigen::Vector2d camera = footprint.camera_position().head<2>();
  // Beyond the reach (and the road's half width) no particle can be inside.
  const double reach = footprint.reach_m() + config_.across_limit_m;
  double inside = 0, sum = 0;
  for (std::size_t i = 0; i < n; ++i) {
    Particle& p = particles_[i];
    positions_[i] = track_.position(p.s, p.d, tangents_[i]);
    if ((positions_[i] - camera).squaredNorm() <= reach * reach &&
        footprint.contains(positions_[i])) {
      inside += p.weight;
      p.weight *= keep;
    }
    sum += p.weight;
  }
  positions_valid_ = true;
  if (inside == 0) return 0;
  double sum2 = 0;
  for (Particle& p : particles_) {
    p.weight /= sum;
    sum2 += p.weight * p.weight;
  }
  if (1.0 / sum2 < config_.resample_below * static_cast<double>(n)) resample();
  return inside;
}

void PlatformFilter::resample() {
  const std::size_t n = particles_.size();
  scratch_.resize(n);
  moved_.resize(n);
  moved_tangents_.resize(n);
  std::uniform_real_distribution<double> u0(0, 1.0 / static_cast<double>(n));
  double u = u0(rng_), c = particles_[0].weight;
  std::size_t i = 0;
  for (std::size_t j = 0; j < n; ++j) {
    while (u > c && i + 1 < n) c += particles_[++i].weight;
    scratch_[j] = particles_[i];
    scratch_[j].weight = 1.0 / static_cast<double>(n);
    moved_[j] = positions_[i];
    moved_tangents_[j] = tangents_[i];
    u += 1.0 / static_cast<double>(n);
  }
  particles_.swap(scratch_);
  positions_.swap(moved_);
  tangents_.swap(moved_tangents_);
}

PlatformEstimate PlatformFilter::estimate() const {
  PlatformEstimate e;
  thread_local std::vector<Eigen::Vector2d> computed, computed_tangents;
  const std::vector<Eigen::Vector2d>* positions = &positions_;
  const std::vector<Eigen::Vector2d>* tangents = &tangents_;
  if (!positions_valid_) {
    computed.resize(particles_.size());
    computed_tangents.resize(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i)
      computed[i] = track_.position(particles_[i].s, particles_[i].d, computed_tangents[i]);
    positions = &computed;
    tangents = &computed_tangents;
  }
  const auto& pos = *positions;
  const auto& tan = *tangents;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Particle& p = particles_[i];
    e.position += p.weight * pos[i];
    e.velocity += p.weight * p.dir * p.v * tan[i];
  }
  const double r2 = config_.convergence_radius_m * config_.convergence_radius_m;
  for (std::size_t i = 0; i < particles_.size(); ++i) {
    const Eigen::Vector2d r = pos[i] - e.position;
    e.covariance += particles_[i].weight * r * r.transpose();
    if (r.squaredNorm() <= r2) e.mass_within += particles_[i].weight;
  }
  double forward = 0;
  for (const Particle& p : particles_) forward += p.dir > 0 ? p.weight : 0.0;
  e.direction_mass = std::max(forward, 1 - forward);
  e.converged =
      e.mass_within >= config_.convergence_mass && e.direction_mass >= config_.convergence_mass;
  return e;
}

std::vector<PredictedPoint> PlatformFilter::predict_trajectory(double horizon_s, double step_s,
                                                               int samples, double deck_z_m) const {
  std::vector<PredictedPoint> out;
  if (!(step_s > 0) || samples < 1) return out;
  // Systematic draw with a fixed offset: deterministic, a function of the weights.
  std::vector<const Particle*> pick;
  const double stride = 1.0 / samples;
  double u = stride / 2, c = particles_[0].weight;
  std::size_t i = 0;
  for (int j = 0; j < samples; ++j, u += stride) {
    while (u > c && i + 1 < particles_.size()) c += particles_[++i].weight;
    pick.push_back(&particles_[i]);
  }
  const int steps = static_cast<int>(std::floor(horizon_s / step_s + 1e-9));
  for (int k = 1; k <= steps; ++k) {
    const double t = k * step_s;
    Eigen::Vector2d m = Eigen::Vector2d::Zero();
    for (const Particle* p : pick) m += track_.position(p->s + p->dir * p->v * t, p->d);
    m /= static_cast<double>(pick.size());
    out.push_back({t, Eigen::Vector3d(m.x(), m.y(), deck_z_m)});
  }
  return out;
}

}  // namespace aerie::landing
