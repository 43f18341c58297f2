// The executor runs a node's reactions: timers and posted tasks, one at a time, on one thread.
// Nodes are written against this interface only, so the same node runs unchanged on the
// real-time executor and on the lockstep (simulated-time) executor. Nothing in a node sleeps.
#pragma once

#include <cstdint>
#include <functional>

#include "protocol/time.hpp"

namespace aerie {

class Executor;

// Owns one scheduled timer; destroying or resetting it cancels the timer. Move-only.
// @pre the executor outlives the handle.
class TimerHandle {
 public:
  TimerHandle() = default;
  TimerHandle(Executor* executor, std::uint64_t id) : executor_(executor), id_(id) {}
  TimerHandle(TimerHandle&& other) noexcept;
  TimerHandle& operator=(TimerHandle&& other) noexcept;
  TimerHandle(const TimerHandle&) = delete;
  TimerHandle& operator=(const TimerHandle&) = delete;
  ~TimerHandle() { reset(); }

  // Cancels the timer; a callback that has not started yet will not run.
  void reset();
  bool active() const { return executor_ != nullptr; }

 private:
  Executor* executor_ = nullptr;
  std::uint64_t id_ = 0;
};

class Executor {
 public:
  using Task = std::function<void()>;

  virtual ~Executor() = default;

  // The executor's clock: wall time in real time, simulated time in lockstep.
  virtual Time now() const = 0;

  // Runs `task` once, `delay` from now (a negative delay counts as zero).
  [[nodiscard]] virtual TimerHandle after(Duration delay, Task task) = 0;

  // Runs `task` every `period`, the first time `first` from now. Ticks are at exact multiples
  // of the period from the first one (no drift); in real time a late tick runs late, the next
  // one keeps the schedule. @pre period > 0, else std::invalid_argument.
  [[nodiscard]] virtual TimerHandle every(Duration period, Task task, Duration first) = 0;
  [[nodiscard]] TimerHandle every(Duration period, Task task) {
    return every(period, std::move(task), period);
  }

  // Runs `task` as soon as possible, after the reaction in progress, in posting order.
  // In real time this is the one call that may be made from another thread.
  virtual void post(Task task) = 0;

  // Makes run() return after the reaction in progress.
  virtual void stop() = 0;

 protected:
  friend class TimerHandle;
  virtual void cancel(std::uint64_t id) = 0;
};

inline TimerHandle::TimerHandle(TimerHandle&& other) noexcept
    : executor_(other.executor_), id_(other.id_) {
  other.executor_ = nullptr;
}

inline TimerHandle& TimerHandle::operator=(TimerHandle&& other) noexcept {
  if (this != &other) {
    reset();
    executor_ = other.executor_;
    id_ = other.id_;
    other.executor_ = nullptr;
  }
  return *this;
}

inline void TimerHandle::reset() {
  if (executor_ != nullptr) {
    executor_->cancel(id_);
    executor_ = nullptr;
  }
}

}  // namespace aerie
