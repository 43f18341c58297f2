#include "agent/hal/sim/remote_hal.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "aerie_msgs/sim_autopilot_t.hpp"
#include "aerie_msgs/sim_imu_t.hpp"
#include "agent/hal/sim/sim_link.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_io.hpp"

namespace aerie::hal {

struct RemoteHal::Impl {
  Impl(Bus& b, SimClockExecutor& ex, int id)
      : bus(b), actuator(b, ex, channels::sim_actuator(id), id) {}
  Bus& bus;
  Publisher<aerie_msgs::sim_actuator_t> actuator;
  std::array<std::int64_t, kStreams> last_seq{};
  std::vector<Subscription> subs;
  DropCounter drops;
};

namespace {

// The handler of one stream: checks the sequence and the stamp, advances the clock, delivers.
template <class Msg, class Deliver>
auto stream(RemoteHal::StreamStats& st, std::int64_t& last_seq, SimClockExecutor& ex,
            Deliver deliver) {
  return [&st, &last_seq, &ex, deliver](const Msg& m, std::string_view) {
    ++st.messages;
    const std::int64_t seq = m.header.seq;
    if (seq <= last_seq) {
      ++st.dropped;
      return;
    }
    if (last_seq > 0 && seq > last_seq + 1)
      st.lost += static_cast<std::uint64_t>(seq - last_seq - 1);
    last_seq = seq;
    deliver(m);
  };
}

}  // namespace

RemoteHal::RemoteHal(Bus& bus, SimClockExecutor& ex, int mav_id)
    : id_(mav_id), ex_(ex), impl_(std::make_unique<Impl>(bus, ex, mav_id)) {
  auto& last = impl_->last_seq;
  auto at = [this](Stream s) -> StreamStats& { return stats_[static_cast<std::size_t>(s)]; };
  auto idx = [](Stream s) { return static_cast<std::size_t>(s); };
  // Advances the clock to `t`; a sample older than the clock (the earlier samples of an IMU
  // batch, or one overtaken by another stream) is delivered late, at the current time.
  auto advance = [this](StreamStats& st, Time t) {
    if (ex_.synced() && t < ex_.now())
      ++st.late;
    else
      ex_.advance_to(t);
  };
  struct Vio {
    using type = aerie_msgs::sim_vio_t;
  };
  struct Gnss {
    using type = aerie_msgs::sim_gnss_t;
  };
  struct Range {
    using type = aerie_msgs::sim_range_t;
  };
  struct Battery {
    using type = aerie_msgs::sim_battery_t;
  };
  struct Gripper {
    using type = aerie_msgs::sim_gripper_t;
  };
  // A simple (one sample per message) stream.
  auto simple = [&](Stream s, std::string channel, auto tag, auto handler_member) {
    using Msg = typename decltype(tag)::type;
    StreamStats& st = at(s);
    impl_->subs.push_back(
        subscribe<Msg>(bus, std::move(channel),
                       stream<Msg>(st, last[idx(s)], ex_,
                                   [this, &st, advance, handler_member](const Msg& m) {
                                     const auto sample = sim_link::from_msg(m);
                                     advance(st, sample.stamp);
                                     ++st.samples;
                                     st.last_stamp = sample.stamp;
                                     if (const auto& h = this->*handler_member) h(sample);
                                   }),
                       &impl_->drops));
  };
  simple(Stream::kVio, channels::sim_vio(id_), Vio{}, &RemoteHal::vio_handler_);
  simple(Stream::kGnss, channels::sim_gnss(id_), Gnss{}, &RemoteHal::gnss_handler_);
  simple(Stream::kRange, channels::sim_range(id_), Range{}, &RemoteHal::range_handler_);
  simple(Stream::kBattery, channels::sim_battery(id_), Battery{}, &RemoteHal::battery_handler_);
  simple(Stream::kGripper, channels::sim_gripper(id_), Gripper{}, &RemoteHal::gripper_handler_);

  StreamStats& imu = at(Stream::kImu);
  impl_->subs.push_back(subscribe<aerie_msgs::sim_imu_t>(
      bus, channels::sim_imu(id_),
      stream<aerie_msgs::sim_imu_t>(imu, last[idx(Stream::kImu)], ex_,
                                    [this, &imu, advance](const aerie_msgs::sim_imu_t& m) {
                                      for (const auto& s : m.samples) {
                                        const hal::ImuSample sample = sim_link::from_msg(s);
                                        advance(imu, sample.stamp);
                                        ++imu.samples;
                                        imu.last_stamp = sample.stamp;
                                        if (imu_handler_) imu_handler_(sample);
                                      }
                                    }),
      &impl_->drops));

  StreamStats& ap = at(Stream::kAutopilot);
  impl_->subs.push_back(subscribe<aerie_msgs::sim_autopilot_t>(
      bus, channels::sim_autopilot(id_),
      stream<aerie_msgs::sim_autopilot_t>(ap, last[idx(Stream::kAutopilot)], ex_,
                                          [this, &ap](const aerie_msgs::sim_autopilot_t& m) {
                                            // State, not a sample: it moves no clock and is never
                                            // stale by its stamp.
                                            ++ap.samples;
                                            ap.last_stamp = from_utime(m.header.utime);
                                            sim_armed_ = m.armed;
                                            can_arm_ = m.can_arm;
                                            if (pending_seq_ > 0 && m.applied_seq >= pending_seq_)
                                              pending_seq_ = 0;
                                            // A request the simulator has not applied long after it
                                            // was made was lost (or sent before the simulator was
                                            // up): ask again.
                                            if (pending_seq_ > 0 &&
                                                ex_.now() - pending_since_ > kArmRetry) {
                                              ++arm_retries_;
                                              send_arm(requested_armed_);
                                            }
                                          }),
      &impl_->drops));
}

RemoteHal::~RemoteHal() = default;

void RemoteHal::on_camera(Handler<hal::CameraFrame> h) {
  camera_handler_ = std::move(h);
  if (camera_ != nullptr) camera_->on_camera(camera_handler_);
}

void RemoteHal::attach_camera(CameraSource* source) {
  camera_ = source;
  if (camera_ != nullptr) camera_->on_camera(camera_handler_);
}

void RemoteHal::camera_done(Time stamp) {
  if (stamp <= camera_done_) return;
  camera_done_ = stamp;
  auto m = sim_link::camera_done_msg(id_);
  ++sent_;
  if (!impl_->actuator.publish_at(m, stamp)) ++send_failures_;
}

bool RemoteHal::send(aerie_msgs::sim_actuator_t& m) {
  ++sent_;
  const bool ok = impl_->actuator.publish(m);
  if (!ok) ++send_failures_;
  return ok;
}

void RemoteHal::send_rtcm(std::span<const std::uint8_t> bytes) {
  while (!bytes.empty()) {
    const std::size_t n = std::min(bytes.size(), kRtcmChunk);
    auto m = sim_link::rtcm_msg(bytes.first(n), id_);
    send(m);
    bytes = bytes.subspan(n);
  }
}

void RemoteHal::command(const hal::AttitudeThrustCommand& cmd) {
  auto m = sim_link::attitude_msg(cmd, id_);
  send(m);
}

bool RemoteHal::arm(bool armed) {
  // The simulated autopilot refuses to arm a crashed MAV or one with an empty battery, and then
  // changes nothing (as World::arm); anything else it accepts.
  if (armed && !can_arm_) return false;
  send_arm(armed);
  return true;
}

void RemoteHal::send_arm(bool armed) {
  auto m = sim_link::switch_msg(aerie_msgs::sim_actuator_t::KIND_ARM, armed, id_);
  send(m);
  requested_armed_ = armed;
  pending_seq_ = impl_->actuator.last_seq();
  pending_since_ = ex_.now();
}

bool RemoteHal::armed() const { return pending_seq_ > 0 ? requested_armed_ : sim_armed_; }

void RemoteHal::set_magnet(bool on) {
  auto m = sim_link::switch_msg(aerie_msgs::sim_actuator_t::KIND_MAGNET, on, id_);
  send(m);
}

std::string RemoteHal::stats_line() const {
  std::string out;
  for (std::size_t i = 0; i < kStreams; ++i) {
    const StreamStats& s = stats_[i];
    out += fmt::format("{}{} {} msgs {} samples {} lost {} dropped {} late", i ? "; " : "",
                       name_of(static_cast<Stream>(i)), s.messages, s.samples, s.lost, s.dropped,
                       s.late);
  }
  return out;
}

}  // namespace aerie::hal
