#include "agent/pickup/object_search.hpp"

#include <spdlog/spdlog.h>

#include <chrono>
#include <exception>

#include "protocol/channels.hpp"

namespace aerie::pickup {
namespace {

using R = aerie_msgs::object_report_t;

}  // namespace

ObjectSearch::ObjectSearch(hal::Hal& hal, Bus& bus, Executor& ex, std::int32_t agent_id,
                           const Signer& signer, Verifier& verifier,
                           perception::PerceptionConfig perception, SearchConfig config, Pose pose)
    : hal_(hal),
      ex_(ex),
      id_(agent_id),
      config_(config),
      pose_(std::move(pose)),
      observer_(std::move(perception)),
      tracker_(config.tracker),
      report_pub_(bus, ex, std::string(channels::kObjectReport), agent_id, &signer),
      life_(std::make_shared<ObjectSearch*>(this)) {
  report_sub_ = subscribe_signed<R>(bus, std::string(channels::kObjectReport), verifier, ex,
                                    [this](const R& r, std::string_view) { on_report(r); });
  if (config_.worker_thread) worker_ = std::thread([this] { work(); });
}

ObjectSearch::~ObjectSearch() {
  hal_.on_camera({});
  if (worker_.joinable()) {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    worker_.join();
  }
  life_.reset();
}

void ObjectSearch::set_active(bool active, perception::Resolution resolution) {
  resolution_ = resolution;
  if (active == active_) return;
  active_ = active;
  if (active)
    hal_.on_camera([this](const hal::CameraFrame& f) { on_frame(f); });
  else
    hal_.on_camera({});
}

const tracking::Track* ObjectSearch::track(int id) const {
  for (const tracking::Track& t : tracker_.tracks())
    if (t.id == id) return &t;
  return nullptr;
}

void ObjectSearch::on_frame(const hal::CameraFrame& f) {
  ++stats_.frames;
  const std::optional<estimation::Estimate> est = pose_();
  if (!est) return;
  Job job{f, est->orientation, est->position + est->velocity * to_seconds(f.stamp - est->stamp),
          resolution_};
  if (!config_.worker_thread) {
    take(locate(job));
    return;
  }
  std::lock_guard lock(mutex_);
  if (busy_) {
    ++stats_.dropped;
    return;
  }
  busy_ = true;
  job_ = std::move(job);
  wake_.notify_one();
}

ObjectSearch::Result ObjectSearch::locate(const Job& job) {
  const auto t0 = std::chrono::steady_clock::now();
  Result r;
  r.stamp_s = to_seconds(job.frame.stamp.time_since_epoch());
  try {
    r.observations = observer_.observe(job.frame, job.attitude, job.position,
                                       config_.ground_height_m, job.resolution);
  } catch (const std::exception& e) {
    r.error = e.what();
  }
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

void ObjectSearch::work() {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
      if (stop_) return;
      job = std::move(*job_);
      job_.reset();
    }
    Result r = locate(job);
    ex_.post([weak = std::weak_ptr<ObjectSearch*>(life_), r = std::move(r)] {
      const auto life = weak.lock();
      if (!life) return;
      ObjectSearch& self = **life;
      {
        std::lock_guard lock(self.mutex_);
        self.busy_ = false;
      }
      self.take(r);
    });
  }
}

void ObjectSearch::take(const Result& r) {
  stats_.busy_max_s = std::max(stats_.busy_max_s, r.wall_s);
  if (!r.error.empty()) {
    if (stats_.failed++ == 0)
      spdlog::warn("agent {}: a camera frame not located: {}", id_, r.error);
    return;
  }
  std::vector<tracking::Measurement> m;
  m.reserve(r.observations.size());
  for (const perception::Observation& o : r.observations) {
    tracking::Measurement x;
    x.position = o.enu_m;
    x.variance_m2 = config_.measurement_std_m * config_.measurement_std_m;
    x.colour = static_cast<std::int8_t>(o.detection.colour);
    x.large = o.detection.object_class == perception::ObjectClass::kLarge;
    m.push_back(x);
  }
  ++stats_.processed;
  stats_.observations += m.size();
  tracker_.update(r.stamp_s, m);
  const Time now = ex_.now();
  for (const tracking::Track& t : tracker_.tracks()) {
    if (!t.confirmed()) continue;
    const auto it = reported_.find(t.id);
    if (it != reported_.end() && now - it->second < config_.report_period) continue;
    report(R::DETECTED, t);
    reported_[t.id] = now;
  }
  std::erase_if(reported_, [&](const auto& kv) { return track(kv.first) == nullptr; });
  if (on_tracks) on_tracks();
}

void ObjectSearch::report(std::int8_t event, const tracking::Track& t) {
  R r{};
  r.agent_id = id_;
  r.event = event;
  r.track_id = t.id;
  r.color.value = t.colour;
  r.position.x = t.position().x();
  r.position.y = t.position().y();
  r.position.z = t.position().z();
  r.position_variance = 0.5 * (t.p(0, 0) + t.p(1, 1));
  r.confidence = std::min(1.0, static_cast<double>(t.hits) / (2.0 * t.confirm_needed));
  report_pub_.publish(r);
  ++stats_.reports_sent;
}

void ObjectSearch::on_report(const R& r) {
  if (r.agent_id == id_) return;
  ++stats_.reports_received;
  const auto key = std::make_pair(r.agent_id, r.track_id);
  const Time now = ex_.now();
  std::erase_if(taken_, [&](const auto& kv) { return now - kv.second.at > config_.taken_memory; });
  if (r.event == R::PICKED || r.event == R::DELIVERED || r.event == R::DROPPED_IN_ZONE)
    taken_[key] = Taken{{r.position.x, r.position.y}, now};
  else if (r.event == R::LOST)
    taken_.erase(key);
}

std::vector<Eigen::Vector2d> ObjectSearch::taken() const {
  std::vector<Eigen::Vector2d> out;
  const Time now = ex_.now();
  for (const auto& [key, t] : taken_)
    if (now - t.at <= config_.taken_memory) out.push_back(t.position);
  return out;
}

}  // namespace aerie::pickup
