// Particle filter of the platform on its track (paper "Platform Tracking"). Each particle is a
// track coordinate: arc length s along the centre line, lateral offset d (+ left), the direction
// it drives (+1 along increasing s, -1 against) and its speed v, with a weight.
//   prior:       s uniform over the lap, d a Gaussian truncated at +-across_limit_m, either
//                direction with probability 1/2, v Gaussian about the nominal speed;
//   process:     v += n_v, s += dir v dt and d += v dt n_phi (small steering angles), speed noise
//   n_v and steering
//                noise n_phi zero-mean Gaussian, d reflected at the truncation (the platform
//                never leaves the road), v kept >= 0;
//   measurement: a 2-D Gaussian about the detected deck centre (enu);
//   negative information: a frame without a detection multiplies the weight of every particle
//                whose deck would have been detected in it (DetectionFootprint) by
//                1 - detection_probability;
//   resampling:  systematic (sampling importance resampling) when the effective sample size
//                falls below resample_below * particles;
//   convergence: at least convergence_mass of the weight within convergence_radius_m of the
//                weighted mean position, and at least convergence_mass of it driving one way
//                (right after a reseed both directions sit at the detection: the first frames
//                cannot tell them apart, and following the wrong one loses the deck).
// A detection that no particle explains (every one farther than reseed_gate_sigma measurement
// sigmas) reseeds reseed_fraction of the particles at its nearest track point, both directions:
// the filter recovers from a wrong hypothesis instead of holding it.
// The speed in the state (the paper assumes it known) lets the filter follow the schedule's
// changes and a wrong nominal speed without lagging; the noise is the same two draws per
// particle and step. Positions come from the track's cached tables, so a step never searches
// for a nearest point.
// Seeded (PCG's pcg64, pcg-cpp; Gaussian draws by Boost.Random's ziggurat, several times faster
// than std::normal_distribution; with std::mt19937_64 the engine alone took a fifth of a step): a
// run is a function of (track, config, seed, inputs).
#pragma once

#include <Eigen/Core>
#include <boost/random/normal_distribution.hpp>
#include <cstdint>
#include <pcg_random.hpp>
#include <random>
#include <vector>

#include "agent/landing/detection_footprint.hpp"
#include "agent/landing/track.hpp"

namespace aerie::landing {

struct FilterConfig {
  int particles = 2500;
  double speed_mps = 15 / 3.6;       // [m/s] the platform's nominal speed (prior mean)
  double speed_sigma_mps = 1.5;      // [m/s] prior speed spread
  double speed_noise_mps = 0.05;     // [m/s] speed random walk per step
  double steering_noise_rad = 0.08;  // [rad] per step
  double across_sigma_m = 0.75;      // [m] prior lateral offset
  double across_limit_m = 2.0;       // [m] truncation (road half width and slack)
  double measurement_sigma_m = 0.3;  // [m] detection error
  double resample_below = 0.5;       // [-] of the particle count, effective sample size
  double convergence_radius_m = 1.0;
  double convergence_mass = 0.75;
  double reseed_gate_sigma = 6;  // [-]
  double reseed_fraction = 0.3;  // [-]
};

struct Particle {
  double s = 0;       // [m] arc length
  double d = 0;       // [m] lateral offset
  double dir = 1;     // +1 or -1
  double v = 0;       // [m/s] speed along the track, >= 0
  double weight = 0;  // normalised: the weights sum to 1
};

struct PlatformEstimate {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();    // [m] [enu] weighted mean
  Eigen::Vector2d velocity = Eigen::Vector2d::Zero();    // [m/s] [enu] weighted mean
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // [m^2] weighted, of the position
  double mass_within = 0;     // [-] weight within convergence_radius_m of the mean
  double direction_mass = 0;  // [-] weight of the direction most of it drives (>= 0.5)
  bool converged = false;
};

// One sample of the predicted trajectory.
struct PredictedPoint {
  double t = 0;                                        // [s] after the filter's present
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu], z the deck height
};

class PlatformFilter {
 public:
  // @pre `track` outlives the filter. @throws std::invalid_argument for particles < 1 or a
  // non-positive sigma.
  PlatformFilter(const Track& track, FilterConfig config, std::uint64_t seed);

  // Back to the prior.
  void reset();
  // The process model over dt [s] >= 0.
  void predict(double dt);
  // Weights by a detection at `xy` [m] [enu] (measurement_sigma_m); resamples when needed.
  void update(const Eigen::Vector2d& xy);
  // A frame in which nothing was detected: the particles inside `footprint` lose weight by the
  // factor 1 - detection_probability; resamples when needed. Returns the weight that was
  // inside. @pre 0 <= detection_probability < 1.
  double unseen(const DetectionFootprint& footprint, double detection_probability);
  // The nominal speed of later resets and reseeds (the speed schedule's current step).
  // @pre speed >= 0.
  void set_speed(double speed_mps) { config_.speed_mps = speed_mps; }

  PlatformEstimate estimate() const;
  // The platform's future: `samples` particles drawn by weight (systematic), moved by the
  // process model without noise (each at its speed); their mean every `step_s` from step_s to
  // horizon_s, at deck height `deck_z_m`. @pre step_s > 0.
  std::vector<PredictedPoint> predict_trajectory(double horizon_s, double step_s, int samples,
                                                 double deck_z_m) const;

  const std::vector<Particle>& particles() const { return particles_; }
  const FilterConfig& config() const { return config_; }
  const Track& track() const { return track_; }

 private:
  void resample();
  double truncated_offset();
  double prior_speed();

  const Track& track_;
  FilterConfig config_;
  pcg64 rng_;
  std::vector<Particle> particles_, scratch_;
  std::vector<double> log_l_;
  // Particle positions and track tangents (unnormalised) of the last update (valid until the
  // next predict or reset).
  std::vector<Eigen::Vector2d> positions_, moved_, tangents_, moved_tangents_;
  bool positions_valid_ = false;
};

}  // namespace aerie::landing
