// Multi-target tracking of the arena objects (paper: "Object Detection, Tracking, and
// Servoing"): one Kalman filter per object in `enu`, a constant-position model for static
// objects and a constant 2-D velocity model for moving ones (position x, y, z and velocity x, y),
// predicted to each detection's own time (detections arrive irregularly); detections assigned to
// tracks by the Hungarian method on the Euclidean distance between the predicted and the measured
// position, gated by class, colour and distance; unassigned detections start tracks, tracks not
// seen for a while end. Eigen only; times are seconds of the agent's clock.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace aerie::tracking {

struct TrackerConfig {
  double gate_m = 1.0;  // [m] largest distance of a detection from a track's prediction
  // Process noise: static objects' position random walk [m^2/s]; moving objects' white
  // acceleration [m^2/s^3] (horizontal).
  double static_position_walk = 1e-4;
  double moving_acceleration = 0.03;
  double moving_speed_std_mps = 1.0;  // [m/s] initial velocity uncertainty of a moving object
  double forget_after_s = 3.0;        // [s] a track not updated for this long ends
  int confirm_after = 3;              // detections before a track is confirmed
  std::int8_t moving_colour = 4;      // object_color_t of the moving objects (YELLOW)
};

// One located detection.
struct Measurement {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] [enu]
  double variance_m2 = 0.05 * 0.05;                    // [m^2] per axis
  std::int8_t colour = 0;                              // object_color_t
  bool large = false;                                  // large object (else small disc)
};

struct Track {
  int id = 0;
  std::int8_t colour = 0;
  bool large = false;
  bool moving = false;  // the constant-velocity model
  Eigen::Matrix<double, 5, 1> x = Eigen::Matrix<double, 5, 1>::Zero();  // p (enu), v (x, y)
  Eigen::Matrix<double, 5, 5> p = Eigen::Matrix<double, 5, 5>::Identity();
  double stamp_s = 0;  // [s] the time the state refers to
  double seen_s = 0;   // [s] the last detection
  int hits = 0;
  bool confirmed() const { return hits >= confirm_needed; }
  int confirm_needed = 3;
  Eigen::Vector3d position() const { return x.head<3>(); }
  Eigen::Vector2d velocity() const { return x.tail<2>(); }
};

class ObjectTracker {
 public:
  explicit ObjectTracker(TrackerConfig config = {});

  // The detections of one frame taken at `t_s` (not before the previous frame's): tracks are
  // predicted to t_s, assigned, updated; new tracks start, old ones end. Returns, for each
  // measurement, the id of the track it went to.
  std::vector<int> update(double t_s, const std::vector<Measurement>& detections);

  // The live tracks at the last update's time (positions predicted to it).
  const std::vector<Track>& tracks() const { return tracks_; }

 private:
  void predict(Track& t, double t_s) const;

  TrackerConfig config_;
  std::vector<Track> tracks_;
  double now_s_ = 0;
  bool started_ = false;
  int next_id_ = 1;
};

}  // namespace aerie::tracking
