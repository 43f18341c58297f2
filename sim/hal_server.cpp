#include "sim/hal_server.hpp"

#include <spdlog/spdlog.h>

#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/sim_autopilot_t.hpp"
#include "aerie_msgs/sim_imu_t.hpp"
#include "agent/hal/sim/sim_link.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/message_io.hpp"

namespace aerie::sim {

struct HalServer::Impl {
  Impl(World& w, Executor& e, Bus& bus, int mav_id, HalServerOptions o)
      : world(w),
        ex(e),
        id(mav_id),
        options(o),
        hal(w, e, mav_id),
        imu(bus, e, channels::sim_imu(id), aerie_msgs::header_t::SIMULATOR),
        vio(bus, e, channels::sim_vio(id), aerie_msgs::header_t::SIMULATOR),
        gnss(bus, e, channels::sim_gnss(id), aerie_msgs::header_t::SIMULATOR),
        range(bus, e, channels::sim_range(id), aerie_msgs::header_t::SIMULATOR),
        battery(bus, e, channels::sim_battery(id), aerie_msgs::header_t::SIMULATOR),
        gripper(bus, e, channels::sim_gripper(id), aerie_msgs::header_t::SIMULATOR),
        autopilot(bus, e, channels::sim_autopilot(id), aerie_msgs::header_t::SIMULATOR) {
    if (o.imu_batch < 1) throw std::invalid_argument("HalServer: imu_batch must be >= 1");
    if (!(o.autopilot_rate_hz > 0))
      throw std::invalid_argument("HalServer: autopilot_rate_hz must be > 0");
    hal.on_imu([this](const hal::ImuSample& s) {
      imu_batch.samples.push_back(hal::sim_link::to_msg(s));
      ++stats.imu_samples;
      if (static_cast<int>(imu_batch.samples.size()) < options.imu_batch) return;
      imu_batch.mav_id = id;
      imu_batch.num_samples = static_cast<std::int32_t>(imu_batch.samples.size());
      imu.publish(imu_batch);
      imu_batch.samples.clear();
      ++stats.imu_messages;
    });
    hal.on_odometry([this](const hal::VioOdometry& o) {
      auto m = hal::sim_link::to_msg(o, id);
      vio.publish(m);
      ++stats.vio;
    });
    hal.on_gnss([this](const hal::GnssFix& g) {
      auto m = hal::sim_link::to_msg(g, id);
      gnss.publish(m);
      ++stats.gnss;
    });
    hal.on_range([this](const hal::RangeSample& r) {
      auto m = hal::sim_link::to_msg(r, id);
      range.publish(m);
      ++stats.range;
    });
    hal.on_battery([this](const hal::BatterySample& b) {
      auto m = hal::sim_link::to_msg(b, id);
      battery.publish(m);
      ++stats.battery;
    });
    hal.on_gripper([this](const hal::GripperState& g) {
      auto m = hal::sim_link::to_msg(g, id);
      gripper.publish(m);
      ++stats.gripper;
    });
    autopilot_timer = e.every(from_seconds(1.0 / o.autopilot_rate_hz), [this] { publish_state(); });
    actuator_sub = bus.subscribe(channels::sim_actuator(id), [this](const BusMessage& m) {
      auto msg = decode<aerie_msgs::sim_actuator_t>(m.data);
      if (!msg) {
        ++stats.actuator_undecodable;
        spdlog::warn("dropped a message on {}: {}", m.channel, msg.error().message);
        return;
      }
      if (std::string problem = check_message(*msg); !problem.empty()) {
        ++stats.actuator_invalid;
        warnings.warn(m.channel, "an invalid sim_actuator_t", problem);
        return;
      }
      apply(*msg);
    });
  }

  bool can_arm() const {
    const MavState& m = *world.mav(id);
    return !m.crashed && m.charge_ah > 0;
  }

  void publish_state() {
    aerie_msgs::sim_autopilot_t m{};
    m.mav_id = id;
    m.armed = hal.armed();
    m.can_arm = can_arm();
    m.applied_seq = last_seq;
    autopilot.publish(m);
    ++stats.autopilot;
  }

  void apply(const aerie_msgs::sim_actuator_t& m) {
    using A = aerie_msgs::sim_actuator_t;
    const std::int64_t seq = m.header.seq;
    if (seq == 1) {
      if (last_seq > 0) spdlog::info("sim hal {}: a new agent session (seq 1)", id);
    } else if (seq <= last_seq) {
      ++stats.actuator_stale;
      return;
    } else if (seq > last_seq + 1 && last_seq > 0) {
      stats.actuator_lost += static_cast<std::uint64_t>(seq - last_seq - 1);
    }
    last_seq = seq;
    ++stats.actuator_received;
    switch (m.kind) {
      case A::KIND_ATTITUDE:
        hal.command(hal::sim_link::attitude_from_msg(m));
        last_command = from_utime(m.header.utime);
        break;
      case A::KIND_ARM:
        hal.arm(m.on);
        publish_state();
        break;
      case A::KIND_MAGNET:
        hal.set_magnet(m.on);
        break;
      case A::KIND_RTCM:
        hal.send_rtcm(std::span(m.rtcm.data(), m.rtcm.size()));
        stats.rtcm_bytes += m.rtcm.size();
        break;
      case hal::sim_link::kKindCameraDone:
        camera_done = std::max(camera_done.value_or(Time{}), from_utime(m.header.utime));
        break;
      default:
        spdlog::warn("sim hal {}: unknown actuator kind {}", id, m.kind);
    }
  }

  World& world;
  Executor& ex;
  int id;
  HalServerOptions options;
  SimHal hal;
  Stats stats;
  std::int64_t last_seq = 0;
  std::optional<Time> last_command;
  std::optional<Time> camera_done;
  aerie_msgs::sim_imu_t imu_batch{};
  Publisher<aerie_msgs::sim_imu_t> imu;
  Publisher<aerie_msgs::sim_vio_t> vio;
  Publisher<aerie_msgs::sim_gnss_t> gnss;
  Publisher<aerie_msgs::sim_range_t> range;
  Publisher<aerie_msgs::sim_battery_t> battery;
  Publisher<aerie_msgs::sim_gripper_t> gripper;
  Publisher<aerie_msgs::sim_autopilot_t> autopilot;
  TimerHandle autopilot_timer;
  DropWarnings warnings;
  Subscription actuator_sub;
};

HalServer::HalServer(World& world, Executor& ex, Bus& bus, int mav_id, HalServerOptions options)
    : impl_(std::make_unique<Impl>(world, ex, bus, mav_id, options)) {}
HalServer::~HalServer() = default;
int HalServer::mav_id() const { return impl_->id; }
SimHal& HalServer::hal() { return impl_->hal; }
const HalServer::Stats& HalServer::stats() const { return impl_->stats; }
std::optional<Time> HalServer::camera_done_stamp() const { return impl_->camera_done; }
std::optional<Time> HalServer::flying_command_stamp() const {
  if (!impl_->hal.armed()) return std::nullopt;
  return impl_->last_command;
}

}  // namespace aerie::sim
