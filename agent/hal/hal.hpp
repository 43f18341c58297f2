// The hardware interface the autonomy stack flies through. Everything the agent knows about its
// own MAV arrives here, and everything it does to the MAV leaves here; it has two backends, the
// real autopilot/sensor drivers and the simulator (sim/sim_hal.hpp), and the agent cannot tell
// which one it runs on except through what this interface delivers.
//
// Delivery: every handler is called from a reaction of the executor the backend was created on
// (the agent's executor), one at a time, never from inside a call into the Hal and never from
// another thread. A handler set again replaces the previous one; an empty handler drops the
// stream. Handlers must not throw.
//
// Frames and units (SI throughout):
//   body   x forward, y left, z up (FLU), origin at the IMU / GNSS antenna (the backends put the
//          antenna at the body origin).
//   odom   the VIO's own world frame: z up, locally accurate but drifting in position and yaw
//          relative to `enu`; it is not the shared frame and its offset changes slowly.
//   WGS84  latitude/longitude [deg], height [m] above the ellipsoid (GNSS fixes).
// Orientation quaternions rotate body vectors into the named world frame (v_world = q * v_body).
// Attitude angles are Z-Y-X (yaw about z, then pitch about y, then roll about x) of that
// rotation: a positive pitch tilts thrust towards +x (accelerates forward), a positive roll
// tilts it towards -y (accelerates to the right).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "aerie_msgs/rtk_fix_t.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/time.hpp"

namespace aerie::hal {

// One inertial sample. `stamp` is the executor's clock at the sampling instant.
struct ImuSample {
  Time stamp;
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();  // [m/s^2] [body] specific force (at rest: +g z)
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();   // [rad/s] [body] angular velocity
};

// Visual-inertial odometry in the drifting `odom` frame.
struct VioOdometry {
  Time stamp;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();               // [m] [odom] body origin
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // [odom <- body]
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();               // [m/s] [odom]
  // [m^2, rad^2] covariance of (position odom, rotation vector body), row = column order.
  Eigen::Matrix<double, 6, 6> pose_covariance = Eigen::Matrix<double, 6, 6>::Identity();
  Eigen::Matrix3d velocity_covariance = Eigen::Matrix3d::Identity();  // [m^2/s^2] [odom]
};

// GNSS receiver fix type, worst to best, with the values of aerie_msgs::rtk_fix_t.
enum class FixType : std::int8_t {
  kNone = aerie_msgs::rtk_fix_t::NONE,
  kSingle = aerie_msgs::rtk_fix_t::SINGLE,
  kFloat = aerie_msgs::rtk_fix_t::FLOAT,
  kFixed = aerie_msgs::rtk_fix_t::FIXED,
};

// The fix type's name, from the message definitions (rtk_fix_t), as the ground station shows it.
inline std::string fix_name(FixType f) {
  return constant_name<aerie_msgs::rtk_fix_t>(static_cast<std::int64_t>(f));
}

// One GNSS position solution. With kNone the position is meaningless (the receiver still
// reports, so the agent sees the loss).
struct GnssFix {
  Time stamp;
  double latitude_deg = 0;   // [deg] WGS84
  double longitude_deg = 0;  // [deg] WGS84
  double height_m = 0;       // [m] above the WGS84 ellipsoid
  FixType fix = FixType::kNone;
  int satellites = 0;                                        // [-] used in the solution
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();  // [m^2] east, north, up
};

// Single-beam range finder pointing along body -z.
struct RangeSample {
  Time stamp;
  double range_m = 0;  // [m] along the beam; meaningless when !valid
  bool valid = false;  // false: nothing within the sensor's range, or a dropout
};

struct BatterySample {
  Time stamp;
  double voltage_v = 0;  // [V] pack terminal voltage under load
  double current_a = 0;  // [A] drawn from the pack
};

// Electro-permanent magnet gripper with Hall contact sensors.
struct GripperState {
  Time stamp;
  bool magnet_on = false;  // [-] as last commanded (an EPM keeps its state without power)
  bool contact = false;    // [-] the Hall sensors report a ferromagnetic object at the pad
};

// Intrinsics of a camera (OpenCV conventions: pixel centres at integer coordinates, camera frame
// x right, y down, z along the optical axis).
struct CameraIntrinsics {
  enum class Model : std::int8_t {
    kPinholeRadial = 0,  // x_d = x (1 + k1 r^2 + k2 r^4), r^2 = x^2 + y^2 (cv::projectPoints)
    kEquidistant = 1,    // r_d = theta (fisheye, no higher terms), theta = angle to the axis
  };
  Model model = Model::kPinholeRadial;
  int width = 0, height = 0;  // [px]
  double fx = 0, fy = 0;      // [px]
  double cx = 0, cy = 0;      // [px]
  double k1 = 0, k2 = 0;      // [-] radial distortion (kPinholeRadial only)
};

// One colour image. `bgr` holds height rows of width * 3 bytes (B, G, R), shared and immutable so
// a frame can be handed on without copying.
struct CameraFrame {
  Time stamp;  // exposure instant
  CameraIntrinsics intrinsics;
  std::shared_ptr<const std::vector<std::uint8_t>> bgr;
  // Mounting: camera frame -> body frame (v_body = body_from_camera * v_camera + camera_in_body).
  Eigen::Quaterniond body_from_camera = Eigen::Quaterniond::Identity();
  Eigen::Vector3d camera_in_body = Eigen::Vector3d::Zero();  // [m] [body]
};

// Attitude and thrust reference for the autopilot's attitude loop.
struct AttitudeThrustCommand {
  double roll_rad = 0;   // [rad] reference (the autopilot clamps it to its tilt limit)
  double pitch_rad = 0;  // [rad] reference (clamped as roll)
  // Yaw: an absolute heading [rad] about `odom` z when set, otherwise a rate.
  std::optional<double> yaw_rad;
  double yaw_rate_rad_s = 0;  // [rad/s] used when yaw_rad is unset
  // [m/s^2] collective thrust divided by the MAV's nominal mass; the autopilot clamps it to
  // its limits. Hover of an unloaded MAV needs g; a payload needs more.
  double thrust_mps2 = 0;
};

class Hal {
 public:
  template <class T>
  using Handler = std::function<void(const T&)>;

  virtual ~Hal() = default;

  virtual void on_imu(Handler<ImuSample> handler) = 0;
  virtual void on_odometry(Handler<VioOdometry> handler) = 0;
  virtual void on_gnss(Handler<GnssFix> handler) = 0;
  virtual void on_range(Handler<RangeSample> handler) = 0;
  virtual void on_battery(Handler<BatterySample> handler) = 0;
  virtual void on_gripper(Handler<GripperState> handler) = 0;
  // Nadir camera frames. Not pure: a backend without a camera keeps this default and never
  // delivers a frame.
  virtual void on_camera(Handler<CameraFrame> handler) { (void)handler; }

  // Passes RTCM 3 correction bytes (whole frames or any chunking of the stream) to the GNSS
  // receiver; the receiver keeps an RTK fix only while corrections keep arriving.
  virtual void send_rtcm(std::span<const std::uint8_t> bytes) = 0;

  // The latest attitude/thrust reference; the autopilot holds it until the next one. Ignored
  // while disarmed.
  virtual void command(const AttitudeThrustCommand& cmd) = 0;
  // Arms (motors spin, commands are followed) or disarms (motors stop at once, in flight too).
  // Returns false when the autopilot refuses (e.g. arming a crashed MAV).
  virtual bool arm(bool armed) = 0;
  virtual bool armed() const = 0;

  virtual void set_magnet(bool on) = 0;
};

}  // namespace aerie::hal
