#include "sim/sim_hal.hpp"

#include <cmath>
#include <map>
#include <stdexcept>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/sim_clock_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "agent/hal/sim/derive_seed.hpp"
#include "protocol/channels.hpp"
#include "protocol/constants.hpp"
#include "protocol/message_io.hpp"

namespace aerie::sim {
namespace {

// Sensor component numbers for derive_seed (world components use 1..3).
enum : std::uint64_t { kImu = 10, kVio, kGnss, kLidar, kBattery };

bool in_outage(const std::vector<Outage>& outages, double t) {
  for (const Outage& o : outages)
    if (o.contains(t)) return true;
  return false;
}

Eigen::Vector3d normal3(std::mt19937_64& rng) {
  std::normal_distribution<double> n(0, 1);
  const double x = n(rng), y = n(rng), z = n(rng);
  return {x, y, z};
}

}  // namespace

SimHal::SimHal(World& world, Executor& ex, int mav_id)
    : world_(world),
      ex_(ex),
      id_(mav_id),
      start_(ex.now()),
      world_epoch_(ex.now() - world.elapsed()) {
  const auto& mavs = world.mavs();
  index_ = mavs.size();
  for (std::size_t i = 0; i < mavs.size(); ++i)
    if (mavs[i].id == mav_id) index_ = i;
  if (index_ == mavs.size())
    throw std::invalid_argument("sim hal: no MAV " + std::to_string(mav_id) + " in the scenario");
  const Scenario& s = world.scenario();
  const auto id = static_cast<std::uint64_t>(mav_id);
  imu_rng_.seed(hal::derive_seed(s.seed, kImu, id));
  vio_rng_.seed(hal::derive_seed(s.seed, kVio, id));
  gnss_rng_.seed(hal::derive_seed(s.seed, kGnss, id));
  lidar_rng_.seed(hal::derive_seed(s.seed, kLidar, id));
  battery_rng_.seed(hal::derive_seed(s.seed, kBattery, id));
  accel_bias_ = normal3(imu_rng_) * s.imu.accel_bias_std;
  gyro_bias_ = normal3(imu_rng_) * s.imu.gyro_bias_std;
  gnss_bias_ = normal3(gnss_rng_);
  vio_position_ = vio_last_true_ = mav().position;

  auto every = [&](double rate_hz, auto fn) {
    const Duration period = from_seconds(1.0 / rate_hz);
    const double dt = to_seconds(period);
    return ex_.every(period, [this, fn, dt] { (this->*fn)(dt); });
  };
  imu_timer_ = every(s.imu.rate_hz, &SimHal::sample_imu);
  vio_timer_ = every(s.vio.rate_hz, &SimHal::sample_vio);
  gnss_timer_ = every(s.gnss.rate_hz, &SimHal::sample_gnss);
  range_timer_ = ex_.every(from_seconds(1.0 / s.lidar.rate_hz), [this] { sample_range(); });
  battery_timer_ =
      ex_.every(from_seconds(1.0 / s.battery_sensor.rate_hz), [this] { sample_battery(); });
  gripper_timer_ = ex_.every(from_seconds(1.0 / s.gripper.rate_hz), [this] { sample_gripper(); });
}

SimHal::~SimHal() = default;

const MavState& SimHal::mav() const { return world_.mavs()[index_]; }

void SimHal::send_rtcm(std::span<const std::uint8_t> bytes) {
  framer_.feed(bytes, [this](std::span<const std::uint8_t>) {
    const Time now = ex_.now();
    const double float_after = world_.scenario().gnss.float_after_s;
    if (!last_rtcm_ || to_seconds(now - *last_rtcm_) > float_after) corrections_since_ = now;
    last_rtcm_ = now;
  });
}

void SimHal::command(const hal::AttitudeThrustCommand& cmd) {
  hal::AttitudeThrustCommand c = cmd;
  // The agent's yaw is about the VIO frame; the autopilot's heading reference is the true one
  // (on hardware the autopilot is fed the VIO yaw, so this is what it would follow).
  if (c.yaw_rad) *c.yaw_rad -= vio_yaw_;
  world_.command(id_, c);
}

bool SimHal::arm(bool armed) { return world_.arm(id_, armed); }
bool SimHal::armed() const { return mav().armed; }
void SimHal::set_magnet(bool on) { world_.set_magnet(id_, on); }

void SimHal::sample_imu(double dt) {
  const ImuParams& p = world_.scenario().imu;
  accel_bias_ += normal3(imu_rng_) * (p.accel_bias_walk * std::sqrt(dt));
  gyro_bias_ += normal3(imu_rng_) * (p.gyro_bias_walk * std::sqrt(dt));
  const Eigen::Vector3d an = normal3(imu_rng_) * p.accel_noise_std;
  const Eigen::Vector3d gn = normal3(imu_rng_) * p.gyro_noise_std;
  const MavState& m = mav();
  // The accelerometer measures the mean specific force over its sampling interval (what a real
  // IMU's filtered, integrated output is), so a touchdown's impulse shows up in the sample.
  const Eigen::Vector3d kinematic = imu_last_velocity_ && dt > 0
                                        ? Eigen::Vector3d((m.velocity - *imu_last_velocity_) / dt)
                                        : m.accel;
  imu_last_velocity_ = m.velocity;
  if (!imu_handler_ || in_outage(p.outages, world_.time_s())) return;
  hal::ImuSample s;
  s.stamp = stamp();
  s.accel =
      m.orientation().conjugate() * (kinematic + Eigen::Vector3d(0, 0, kG)) + accel_bias_ + an;
  s.gyro = m.omega_body + gyro_bias_ + gn;
  imu_handler_(s);
}

void SimHal::sample_vio(double dt) {
  const VioParams& p = world_.scenario().vio;
  std::normal_distribution<double> n(0, 1);
  const MavState& m = mav();
  // Odometry integrates the true motion rotated by the drifting yaw, plus a position random
  // walk: locally accurate, globally drifting. It drifts only while the MAV flies (a VIO at rest
  // on the ground holds still).
  if (!m.on_ground) {
    vio_yaw_ += n(vio_rng_) * p.yaw_drift * std::sqrt(dt);
    vio_position_ += normal3(vio_rng_) * (p.position_drift * std::sqrt(dt));
  }
  const Eigen::AngleAxisd drift(vio_yaw_, Eigen::Vector3d::UnitZ());
  vio_position_ += drift * (m.position - vio_last_true_);
  vio_last_true_ = m.position;
  vio_offset_ = vio_position_ - m.position;
  const Eigen::Vector3d pn = normal3(vio_rng_) * p.position_noise_std;
  const Eigen::Vector3d vn = normal3(vio_rng_) * p.velocity_noise_std;
  const double yn = n(vio_rng_) * p.yaw_noise_std;
  if (!vio_handler_ || in_outage(p.outages, world_.time_s())) return;
  hal::VioOdometry o;
  o.stamp = stamp();
  o.position = vio_position_ + pn;
  o.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(vio_yaw_ + yn, Eigen::Vector3d::UnitZ())) *
                  m.orientation();
  o.velocity = drift * m.velocity + vn;
  o.pose_covariance.setZero();
  o.pose_covariance.diagonal() << Eigen::Vector3d::Constant(p.position_noise_std *
                                                            p.position_noise_std),
      1e-6, 1e-6, p.yaw_noise_std * p.yaw_noise_std;
  o.velocity_covariance = Eigen::Matrix3d::Identity() * p.velocity_noise_std * p.velocity_noise_std;
  vio_handler_(o);
}

void SimHal::sample_gnss(double dt) {
  const GnssParams& p = world_.scenario().gnss;
  const Time now = ex_.now();
  hal::FixType fix = hal::FixType::kSingle;
  if (in_outage(p.outages, world_.time_s())) {
    fix = hal::FixType::kNone;
  } else if (last_rtcm_) {
    const double age = to_seconds(now - *last_rtcm_);
    if (age <= p.float_after_s)
      fix = to_seconds(now - *corrections_since_) >= p.fix_acquire_s ? hal::FixType::kFixed
                                                                     : hal::FixType::kFloat;
    else if (age <= p.single_after_s)
      fix = hal::FixType::kFloat;
  }
  if (fix != fix_) {
    world_.log({world_.time_s(), aerie_msgs::sim_event_kind_t::FIX, id_, 0, 0,
                hal::fix_name(fix_) + "->" + hal::fix_name(fix)});
    fix_ = fix;
  }
  // Float and single errors are a slowly varying bias (first-order Gauss-Markov, unit variance,
  // scaled by the state's deviation); fixed errors are white.
  const double e = std::exp(-dt / p.bias_tau_s);
  gnss_bias_ = gnss_bias_ * e + normal3(gnss_rng_) * std::sqrt(1 - e * e);
  const Eigen::Vector3d white = normal3(gnss_rng_);
  std::uniform_int_distribution<int> sats(-2, 2);
  const int sat_jitter = sats(gnss_rng_);
  if (!gnss_handler_) return;
  double h = p.single_h_std, v = p.single_v_std;
  Eigen::Vector3d unit = gnss_bias_;
  if (fix == hal::FixType::kFixed) {
    h = p.fixed_h_std;
    v = p.fixed_v_std;
    unit = white;
  } else if (fix == hal::FixType::kFloat) {
    h = p.float_h_std;
    v = p.float_v_std;
  }
  const MavState& m = mav();
  const Eigen::Vector3d err(unit.x() * h, unit.y() * h, unit.z() * v);
  hal::GnssFix g;
  g.stamp = stamp();
  g.fix = fix;
  if (fix != hal::FixType::kNone) {
    const Geodetic geo = world_.frame().to_geodetic(m.position + err);
    g.latitude_deg = geo.latitude_deg;
    g.longitude_deg = geo.longitude_deg;
    g.height_m = geo.height_m;
    g.satellites = std::max(4, p.satellites + sat_jitter);
    g.covariance = Eigen::Vector3d(h * h, h * h, v * v).asDiagonal();
  } else {
    g.satellites = std::max(0, 2 + sat_jitter);
    g.covariance = Eigen::Matrix3d::Identity() * 1e6;
  }
  gnss_handler_(g);
}

void SimHal::sample_range() {
  const LidarParams& p = world_.scenario().lidar;
  std::normal_distribution<double> n(0, p.noise_std);
  std::bernoulli_distribution drop(p.dropout_prob);
  const double noise = n(lidar_rng_);
  const bool dropped = drop(lidar_rng_);
  if (!range_handler_ || in_outage(p.outages, world_.time_s())) return;
  const MavState& m = mav();
  const Eigen::Vector3d beam = m.orientation() * Eigen::Vector3d(0, 0, -1);
  hal::RangeSample r;
  r.stamp = stamp();
  const double height = m.position.z() - world_.ground_height(m.position.head<2>());
  if (beam.z() < -1e-3 && !dropped) {
    r.range_m = height / -beam.z() + noise;
    r.valid = r.range_m <= p.max_range_m && r.range_m >= 0;
  }
  range_handler_(r);
}

void SimHal::sample_battery() {
  std::normal_distribution<double> n(0, world_.scenario().battery_sensor.noise_std);
  const double noise = n(battery_rng_);
  if (!battery_handler_) return;
  const MavState& m = mav();
  battery_handler_({stamp(), m.voltage_v + noise, m.current_a});
}

void SimHal::sample_gripper() {
  if (!gripper_handler_) return;
  const MavState& m = mav();
  gripper_handler_({stamp(), m.magnet_on, world_.pad_contact(id_)});
}

// --- ground truth and clock on the bus -----------------------------------------------------

struct WorldPublisher::Impl {
  Impl(const World& w, Bus& bus, Executor& ex, const Signer& signer, double r)
      : world(w),
        executor(ex),
        rate(r),
        epoch(ex.now() - w.elapsed()),
        clock(bus, ex, std::string(channels::kSimClock), aerie_msgs::header_t::SIMULATOR, &signer),
        truth(bus, ex, std::string(channels::kSimGroundTruth), aerie_msgs::header_t::SIMULATOR),
        events(bus, ex, std::string(channels::kSimEvent), aerie_msgs::header_t::SIMULATOR) {
    const Scenario& s = w.scenario();
    clock_timer = ex.every(
        from_seconds(1.0 / s.clock_rate_hz), [this] { publish_clock(); }, Duration{});
    truth_timer = ex.every(from_seconds(1.0 / s.truth_rate_hz), [this] { publish_truth(); });
  }

  // The world's events since the last call, each as a sim_event_t, before the clock that
  // follows them.
  void publish_events() {
    const std::vector<Event>& all = world.events();
    for (; published_events < all.size(); ++published_events) {
      const Event& e = all[published_events];
      aerie_msgs::sim_event_t m{};
      m.t_s = e.t_s;
      m.kind.value = e.kind;
      m.body = e.body;
      m.other = e.other;
      m.value = e.value;
      m.detail = e.detail;
      m.kind_count = ++kind_counts[e.kind];
      events.publish(m);
    }
  }

  void publish_clock() {
    publish_events();
    aerie_msgs::sim_clock_t m{};
    m.sim_utime = to_utime(epoch + world.elapsed());
    m.rate = rate;
    m.paused = false;
    clock.publish(m);
  }

  static void fill(aerie_msgs::body_state_t& b, const Eigen::Vector3d& p, const Eigen::Vector3d& v,
                   const Eigen::Quaterniond& q) {
    b.position = {p.x(), p.y(), p.z()};
    b.velocity = {v.x(), v.y(), v.z()};
    b.orientation[0] = q.w();
    b.orientation[1] = q.x();
    b.orientation[2] = q.y();
    b.orientation[3] = q.z();
  }

  void publish_truth() {
    using B = aerie_msgs::body_state_t;
    aerie_msgs::sim_ground_truth_t m{};
    for (const MavState& mav : world.mavs()) {
      B b{};
      b.id = mav.id;
      b.kind = B::KIND_MAV;
      fill(b, mav.position, mav.velocity, mav.orientation());
      m.bodies.push_back(b);
    }
    for (const ObjectState& o : world.objects()) {
      B b{};
      b.id = o.id;
      b.kind = o.kind;
      b.color.value = o.color;
      b.carried_by = o.carried_by;
      fill(b, o.position, o.velocity,
           Eigen::Quaterniond(Eigen::AngleAxisd(o.heading, Eigen::Vector3d::UnitZ())));
      m.bodies.push_back(b);
    }
    if (const auto& p = world.platform()) {
      B b{};
      b.id = 300;
      b.kind = B::KIND_PLATFORM;
      fill(b, p->position, p->velocity,
           Eigen::Quaterniond(Eigen::AngleAxisd(p->heading, Eigen::Vector3d::UnitZ())));
      m.bodies.push_back(b);
    }
    m.num_bodies = static_cast<std::int32_t>(m.bodies.size());
    m.start_utime = to_utime(epoch);
    m.seed = static_cast<std::int64_t>(world.scenario().seed);
    truth.publish(m);
  }

  const World& world;
  Executor& executor;
  double rate;
  Time epoch;  // the executor's time at simulated time zero
  Publisher<aerie_msgs::sim_clock_t> clock;
  Publisher<aerie_msgs::sim_ground_truth_t> truth;
  Publisher<aerie_msgs::sim_event_t> events;
  std::size_t published_events = 0;
  std::map<EventKind, std::int32_t> kind_counts;
  TimerHandle clock_timer, truth_timer;
};

WorldPublisher::WorldPublisher(const World& world, Bus& bus, Executor& ex, const Signer& signer,
                               double rate)
    : impl_(std::make_unique<Impl>(world, bus, ex, signer, rate)) {}
WorldPublisher::~WorldPublisher() = default;

}  // namespace aerie::sim

namespace aerie::sim {

hal::CameraScene scene_from_world(const World& world) {
  hal::CameraScene s;
  for (const ObjectState& ob : world.objects()) {
    if (ob.carried_by != 0) continue;
    s.bodies.push_back(hal::scene_body(ob.kind, ob.color, ob.position, ob.heading,
                                       world.scenario().scene_sizes()));
  }
  if (const auto& p = world.platform()) {
    s.bodies.push_back(hal::scene_body(aerie_msgs::body_state_t::KIND_PLATFORM, 0, p->position,
                                       p->heading, world.scenario().scene_sizes()));
  }
  return s;
}

void SimHal::enable_camera(const hal::CameraParams& params) {
  enable_camera(hal::camera_config(params, 0), params.rate_hz, params.mount);
}

void SimHal::enable_camera(hal::CameraConfig config, double rate_hz, hal::CameraMount mount) {
  if (!(rate_hz > 0)) throw std::invalid_argument("enable_camera: rate_hz must be > 0");
  config.seed = hal::camera_seed(world_.scenario().seed, id_);
  camera_mount_ = mount;
  camera_ = std::make_unique<hal::FrameRenderer>(ex_, std::move(config), mount,
                                                 hal::RenderThreading::kCaller,
                                                 [this](const hal::CameraFrame& f) {
                                                   if (camera_handler_) camera_handler_(f);
                                                 });
  camera_timer_ = ex_.every(from_seconds(1.0 / rate_hz), [this] {
    if (!camera_handler_) return;
    const MavState& m = mav();
    // Lighting at the frame's time since the world's start (as RemoteCamera: header.utime -
    // start_utime of the truth), not the world's step count, which may lag by a step here.
    camera_->render(stamp(), scene_from_world(world_),
                    hal::camera_pose(m.position, m.orientation(), camera_mount_),
                    to_seconds(stamp() - world_epoch_));
  });
}

}  // namespace aerie::sim
