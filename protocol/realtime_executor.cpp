#include "protocol/realtime_executor.hpp"

#include <boost/asio/post.hpp>
#include <chrono>
#include <stdexcept>
#include <utility>

namespace aerie {

struct RealtimeExecutor::Timer {
  Timer(boost::asio::io_context& io, std::uint64_t id, Duration period, Task task)
      : timer(io), id(id), period(period), task(std::move(task)) {}
  boost::asio::steady_timer timer;
  std::uint64_t id;
  Duration period;  // zero for one-shot
  Task task;
  bool cancelled = false;
};

RealtimeExecutor::RealtimeExecutor() = default;

RealtimeExecutor::~RealtimeExecutor() {
  for (auto& [id, t] : timers_) {
    t->cancelled = true;
    t->timer.cancel();
  }
}

Time RealtimeExecutor::now() const {
  return std::chrono::time_point_cast<Duration>(std::chrono::system_clock::now());
}

void RealtimeExecutor::arm(const std::shared_ptr<Timer>& t) {
  t->timer.async_wait([this, t](const boost::system::error_code& ec) {
    if (ec || t->cancelled) return;
    if (t->period > Duration::zero()) {
      t->timer.expires_at(t->timer.expiry() + t->period);
      arm(t);
    } else {
      timers_.erase(t->id);
    }
    t->task();
  });
}

TimerHandle RealtimeExecutor::after(Duration delay, Task task) {
  if (delay < Duration::zero()) delay = Duration::zero();
  const std::uint64_t id = next_id_++;
  auto t = std::make_shared<Timer>(io_, id, Duration::zero(), std::move(task));
  t->timer.expires_after(delay);
  timers_.emplace(id, t);
  arm(t);
  return TimerHandle(this, id);
}

TimerHandle RealtimeExecutor::every(Duration period, Task task, Duration first) {
  if (period <= Duration::zero()) {
    throw std::invalid_argument("RealtimeExecutor::every: period must be positive");
  }
  if (first < Duration::zero()) first = Duration::zero();
  const std::uint64_t id = next_id_++;
  auto t = std::make_shared<Timer>(io_, id, period, std::move(task));
  t->timer.expires_after(first);
  timers_.emplace(id, t);
  arm(t);
  return TimerHandle(this, id);
}

void RealtimeExecutor::cancel(std::uint64_t id) {
  auto it = timers_.find(id);
  if (it == timers_.end()) return;
  it->second->cancelled = true;
  it->second->timer.cancel();
  timers_.erase(it);
}

void RealtimeExecutor::post(Task task) { boost::asio::post(io_, std::move(task)); }

void RealtimeExecutor::stop() { io_.stop(); }

void RealtimeExecutor::run() {
  auto guard = boost::asio::make_work_guard(io_);
  io_.restart();
  io_.run();
}

void RealtimeExecutor::run_for(Duration d) {
  auto guard = boost::asio::make_work_guard(io_);
  io_.restart();
  io_.run_for(std::chrono::duration_cast<std::chrono::steady_clock::duration>(d));
}

}  // namespace aerie
