#include "agent/hal/sim/remote_camera.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "aerie_msgs/body_state_t.hpp"
#include "protocol/message_io.hpp"

namespace aerie::hal {
namespace {

using B = aerie_msgs::body_state_t;
constexpr std::size_t kHistory = 16;  // truth messages kept (0.32 s at 50 Hz)

Eigen::Vector3d pos(const B& b) { return {b.position.x, b.position.y, b.position.z}; }
Eigen::Quaterniond att(const B& b) {
  return {b.orientation[0], b.orientation[1], b.orientation[2], b.orientation[3]};
}

// Body `b` of message `a` interpolated toward the same body in `next` by fraction f in [0, 1].
void interpolate(const B& b, const B* next, double f, Eigen::Vector3d& p, Eigen::Quaterniond& q) {
  p = pos(b);
  q = att(b);
  if (next == nullptr || f <= 0) return;
  if (f >= 1) {
    p = pos(*next);
    q = att(*next);
    return;
  }
  p = p + f * (pos(*next) - p);
  q = q.slerp(f, att(*next));
}

const B* find(const aerie_msgs::sim_ground_truth_t& m, std::size_t hint, std::int32_t id,
              std::int8_t kind) {
  if (hint < m.bodies.size() && m.bodies[hint].id == id && m.bodies[hint].kind == kind)
    return &m.bodies[hint];
  for (const B& b : m.bodies)
    if (b.id == id && b.kind == kind) return &b;
  return nullptr;
}

}  // namespace

RemoteCamera::RemoteCamera(RemoteHal& hal, Bus& bus, SimClockExecutor& ex,
                           const ScenarioCameras& cameras, RenderThreading threading,
                           std::string truth_channel)
    : hal_(hal),
      ex_(ex),
      sizes_(cameras.sizes),
      params_(cameras.camera_for(hal.mav_id())),
      threading_(threading) {
  if (!params_.enabled)
    throw std::invalid_argument("RemoteCamera: the scenario's camera of MAV " +
                                std::to_string(hal.mav_id()) + " is not enabled");
  sub_ = subscribe<aerie_msgs::sim_ground_truth_t>(
      bus, std::move(truth_channel),
      [this](const aerie_msgs::sim_ground_truth_t& m, std::string_view) { on_truth(m); });
  hal_.attach_camera(this);
}

RemoteCamera::~RemoteCamera() { hal_.attach_camera(nullptr); }

RemoteCamera::Stats RemoteCamera::stats() const {
  Stats s = stats_;
  if (renderer_) {
    const FrameRenderer::Stats& r = renderer_->stats();
    s.frames = r.frames;
    s.dropped = r.dropped;
    s.render_s = r.render_s;
    s.render_max_s = r.render_max_s;
    s.setup_s = r.setup_s;
  }
  return s;
}

void RemoteCamera::on_camera(Hal::Handler<CameraFrame> handler) { handler_ = std::move(handler); }

void RemoteCamera::on_truth(const aerie_msgs::sim_ground_truth_t& m) {
  ++stats_.truth_messages;
  const Time t = from_utime(m.header.utime);
  if (!truth_.empty() && t <= from_utime(truth_.back().header.utime)) {
    ++stats_.truth_stale;
    return;
  }
  truth_.push_back(m);
  if (truth_.size() > kHistory) truth_.pop_front();
  ex_.advance_to(t);  // fires frames due by t: the truth for them is in the mirror now
  if (!start_) {
    start_ = from_utime(m.start_utime);
    renderer_ = std::make_unique<FrameRenderer>(
        ex_, camera_config(params_, camera_seed(static_cast<std::uint64_t>(m.seed), hal_.mav_id())),
        params_.mount, threading_, [this](const CameraFrame& f) {
          if (handler_) handler_(f);
          hal_.camera_done(f.stamp);
        });
    // The simulator's frame grid: start + k * period (SimHal's timer from the world's start).
    const Duration period = from_seconds(1.0 / params_.rate_hz);
    const Duration since = ex_.now() - *start_;
    Duration first = since < Duration{} ? -since : period - (since % period);
    if (since >= Duration{} && since % period == Duration{}) first = Duration{};
    // (A frame due now fires at the next advance, with now() == its time.)
    timer_ = ex_.every(
        period, [this] { frame_due(); }, first);
  }
  // Frames that waited for this truth: delivered late.
  const Time newest = from_utime(truth_.back().header.utime);
  std::vector<Time> waiting;
  waiting.swap(pending_);
  for (const Time f : waiting) {
    if (f > newest) {
      pending_.push_back(f);
      continue;
    }
    if (!handler_) {
      hal_.camera_done(f);
      continue;
    }
    if (f < ex_.now()) ++stats_.late;
    render(f);
  }
}

void RemoteCamera::frame_due() {
  const Time t = ex_.now();
  if (!handler_) {  // nobody takes frames: nothing to draw, the camera keeps up
    if (pending_.empty()) hal_.camera_done(t);
    return;
  }
  if (!truth_.empty() && from_utime(truth_.back().header.utime) >= t)
    render(t);
  else
    pending_.push_back(t);
}

bool RemoteCamera::scene_at(Time t, CameraScene& scene,
                            Eigen::Isometry3d& world_from_camera) const {
  if (truth_.empty() || from_utime(truth_.back().header.utime) < t) return false;
  // a: the newest message at or before t (the oldest kept if none); b: the one after it.
  std::size_t ia = 0;
  for (std::size_t i = 0; i < truth_.size(); ++i)
    if (from_utime(truth_[i].header.utime) <= t) ia = i;
  const auto& a = truth_[ia];
  const aerie_msgs::sim_ground_truth_t* b = ia + 1 < truth_.size() ? &truth_[ia + 1] : nullptr;
  double f = 0;
  const Time ta = from_utime(a.header.utime);
  if (b != nullptr && t > ta) {
    const Time tb = from_utime(b->header.utime);
    f = std::clamp(to_seconds(t - ta) / to_seconds(tb - ta), 0.0, 1.0);
  }
  scene.bodies.clear();
  bool have_mav = false;
  for (std::size_t i = 0; i < a.bodies.size(); ++i) {
    const B& body = a.bodies[i];
    const B* next = b != nullptr ? find(*b, i, body.id, body.kind) : nullptr;
    Eigen::Vector3d p;
    Eigen::Quaterniond q;
    interpolate(body, next, f, p, q);
    if (body.kind == B::KIND_MAV) {
      if (body.id != hal_.mav_id()) continue;
      world_from_camera = camera_pose(p, q, params_.mount);
      have_mav = true;
      continue;
    }
    if (body.carried_by != 0) continue;
    const double heading = 2 * std::atan2(q.z(), q.w());  // objects and deck: yaw only
    scene.bodies.push_back(scene_body(body.kind, body.color.value, p, heading, sizes_));
  }
  return have_mav;
}

void RemoteCamera::render(Time t) {
  CameraScene scene;
  Eigen::Isometry3d pose;
  if (!scene_at(t, scene, pose)) {
    ++stats_.no_mav;
    hal_.camera_done(t);
    return;
  }
  renderer_->render(t, std::move(scene), pose, to_seconds(t - *start_));
}

}  // namespace aerie::hal
