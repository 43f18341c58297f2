#include "protocol/lockstep_executor.hpp"

#include <stdexcept>
#include <utility>

namespace aerie {

LockstepExecutor::LockstepExecutor(Time start) : now_(start) {}

std::uint64_t LockstepExecutor::schedule(Time at, Duration period, Task task) {
  const std::uint64_t id = next_id_++;
  tasks_.emplace(id, Entry{period, std::make_shared<Task>(std::move(task))});
  queue_.push(Event{at, next_order_++, id});
  return id;
}

TimerHandle LockstepExecutor::after(Duration delay, Task task) {
  if (delay < Duration::zero()) delay = Duration::zero();
  return TimerHandle(this, schedule(now_ + delay, Duration::zero(), std::move(task)));
}

TimerHandle LockstepExecutor::every(Duration period, Task task, Duration first) {
  if (period <= Duration::zero()) {
    throw std::invalid_argument("LockstepExecutor::every: period must be positive");
  }
  if (first < Duration::zero()) first = Duration::zero();
  return TimerHandle(this, schedule(now_ + first, period, std::move(task)));
}

void LockstepExecutor::post(Task task) {
  // Posted tasks are never cancelled: their id is not handed out.
  schedule(now_, Duration::zero(), std::move(task));
}

void LockstepExecutor::cancel(std::uint64_t id) { tasks_.erase(id); }

void LockstepExecutor::drop_cancelled_head() const {
  while (!queue_.empty() && !tasks_.contains(queue_.top().id)) queue_.pop();
}

Time LockstepExecutor::next_event_time() const {
  drop_cancelled_head();
  if (queue_.empty()) return now_;
  return queue_.top().at;
}

bool LockstepExecutor::step() {
  drop_cancelled_head();
  if (queue_.empty()) return false;
  const Event ev = queue_.top();
  queue_.pop();
  now_ = ev.at;
  auto it = tasks_.find(ev.id);
  if (it->second.period > Duration::zero()) {
    // Re-arm before running, so the task may cancel its own timer.
    queue_.push(Event{ev.at + it->second.period, next_order_++, ev.id});
    const std::shared_ptr<Task> task = it->second.task;
    (*task)();
  } else {
    const std::shared_ptr<Task> task = std::move(it->second.task);
    tasks_.erase(it);
    (*task)();
  }
  return true;
}

std::uint64_t LockstepExecutor::run() {
  stopped_ = false;
  std::uint64_t n = 0;
  while (!stopped_ && step()) ++n;
  return n;
}

std::uint64_t LockstepExecutor::run_until(Time until) {
  stopped_ = false;
  std::uint64_t n = 0;
  while (!stopped_) {
    drop_cancelled_head();
    if (queue_.empty() || queue_.top().at > until) break;
    step();
    ++n;
  }
  if (!stopped_ && now_ < until) now_ = until;
  return n;
}

}  // namespace aerie
