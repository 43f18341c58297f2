#include "agent/hal/sim/frame_renderer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <utility>

namespace aerie::hal {
namespace {
double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

FrameRenderer::FrameRenderer(Executor& ex, CameraConfig config, CameraMount mount,
                             RenderThreading threading, Deliver deliver)
    : ex_(ex),
      config_(std::move(config)),
      mount_(mount),
      threading_(threading),
      deliver_(std::move(deliver)),
      life_(std::make_shared<FrameRenderer*>(this)) {
  if (threading_ == RenderThreading::kOwnThread)
    worker_ = std::thread([this, life = std::weak_ptr<FrameRenderer*>(life_)] { work(life); });
}

FrameRenderer::~FrameRenderer() {
  life_.reset();  // frames posted from now on find no renderer
  if (worker_.joinable()) {
    {
      const std::lock_guard lock(mutex_);
      stop_ = true;
    }
    wake_.notify_all();
    worker_.join();
  }
}

void FrameRenderer::render(Time stamp, CameraScene scene,
                           const Eigen::Isometry3d& world_from_camera, double t_s) {
  Job job{stamp, std::move(scene), world_from_camera, t_s};
  if (threading_ == RenderThreading::kCaller) {
    take(produce(job));
    return;
  }
  {
    const std::lock_guard lock(mutex_);
    if (waiting_) ++dropped_;
    waiting_ = std::move(job);
  }
  wake_.notify_one();
}

FrameRenderer::Rendered FrameRenderer::produce(const Job& job) {
  Rendered r;
  if (!renderer_) {  // once: the texture and the ray table (not counted as rendering)
    const auto t0 = std::chrono::steady_clock::now();
    renderer_ = std::make_unique<CameraRenderer>(config_);
    r.setup_s = seconds_since(t0);
  }
  const auto t0 = std::chrono::steady_clock::now();
  const CameraIntrinsics& k = renderer_->config().intrinsics;
  const std::shared_ptr<std::vector<std::uint8_t>> bgr =
      free_buffer(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height) * 3);
  cv::Mat img(k.height, k.width, CV_8UC3, bgr->data());
  renderer_->render(job.scene, job.world_from_camera, job.t_s, img);
  r.render_s = seconds_since(t0);
  r.frame.stamp = job.stamp;
  r.frame.intrinsics = k;
  r.frame.bgr = bgr;
  const Eigen::Isometry3d mount = body_from_camera(mount_);
  r.frame.body_from_camera = Eigen::Quaterniond(mount.linear());
  r.frame.camera_in_body = mount.translation();
  return r;
}

std::shared_ptr<std::vector<std::uint8_t>> FrameRenderer::free_buffer(std::size_t bytes) {
  for (auto& b : buffers_)
    if (b.use_count() == 1 && b->size() == bytes) {
      // The last receiver's reads of these pixels happen before they are drawn over.
      std::atomic_thread_fence(std::memory_order_acquire);
      return b;
    }
  auto b = std::make_shared<std::vector<std::uint8_t>>(bytes);
  if (buffers_.size() < kBuffers) buffers_.push_back(b);
  return b;
}

void FrameRenderer::take(const Rendered& r) {
  if (r.setup_s) stats_.setup_s = *r.setup_s;
  ++stats_.frames;
  stats_.render_s += r.render_s;
  stats_.render_max_s = std::max(stats_.render_max_s, r.render_s);
  if (threading_ == RenderThreading::kOwnThread) {
    const std::lock_guard lock(mutex_);
    stats_.dropped = dropped_;
  }
  if (deliver_) deliver_(r.frame);
}

void FrameRenderer::work(const std::weak_ptr<FrameRenderer*>& life) {
  for (;;) {
    Job job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || waiting_.has_value(); });
      if (stop_) return;
      job = std::move(*waiting_);
      waiting_.reset();
    }
    auto rendered = std::make_shared<Rendered>(produce(job));
    ex_.post([life, rendered] {
      if (const auto self = life.lock()) (**self).take(*rendered);
    });
  }
}

}  // namespace aerie::hal
