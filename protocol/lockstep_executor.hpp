// Discrete-event executor on a simulated clock. Events run in order of (time, scheduling order),
// so a run is the same every time for the same inputs; time jumps from one event to the next
// without sleeping, and there are no threads. A whole mission (simulator, N agents, ground
// station) can share one of these.
#pragma once

#include <cstdint>
#include <memory>
#include <queue>
#include <unordered_map>
#include <vector>

#include "protocol/executor.hpp"

namespace aerie {

class LockstepExecutor final : public Executor {
 public:
  // @param start the simulated time the clock starts at.
  explicit LockstepExecutor(Time start = Time{});

  Time now() const override { return now_; }
  [[nodiscard]] TimerHandle after(Duration delay, Task task) override;
  [[nodiscard]] TimerHandle every(Duration period, Task task, Duration first) override;
  using Executor::every;
  void post(Task task) override;
  void stop() override { stopped_ = true; }

  // Runs the next event, advancing the clock to its time. Returns false when there is none.
  bool step();
  // Runs events until none is left or stop() is called. Returns the number of events run.
  std::uint64_t run();
  // Runs every event due at or before `until`, then sets the clock to `until` (unless stopped
  // earlier). Returns the number of events run.
  std::uint64_t run_until(Time until);
  std::uint64_t run_for(Duration d) { return run_until(now_ + d); }

  // Events scheduled and not yet run or cancelled.
  std::size_t pending() const { return tasks_.size(); }
  // Time of the next event; now() when there is none.
  Time next_event_time() const;

 protected:
  void cancel(std::uint64_t id) override;

 private:
  struct Entry {
    Duration period;  // zero for one-shot events
    // Shared so that a periodic task that cancels its own timer stays alive while it runs.
    std::shared_ptr<Task> task;
  };
  struct Event {
    Time at;
    std::uint64_t order;  // ties at one time run in scheduling order
    std::uint64_t id;
    bool operator>(const Event& o) const { return at != o.at ? at > o.at : order > o.order; }
  };

  std::uint64_t schedule(Time at, Duration period, Task task);
  void drop_cancelled_head() const;

  Time now_;
  bool stopped_ = false;
  std::uint64_t next_order_ = 0;
  std::uint64_t next_id_ = 1;
  mutable std::priority_queue<Event, std::vector<Event>, std::greater<>> queue_;
  std::unordered_map<std::uint64_t, Entry> tasks_;
};

}  // namespace aerie
