#include "protocol/sim_clock_executor.hpp"

#include <memory>
#include <utility>

#include "aerie_msgs/sim_clock_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_io.hpp"

namespace aerie {

SimClockExecutor::SimClockExecutor(Executor& driver, Bus& bus, const Roster& roster)
    : driver_(driver), verifier_(roster) {
  clock_sub_ = subscribe<aerie_msgs::sim_clock_t>(
      bus, std::string(channels::kSimClock),
      [this](const aerie_msgs::sim_clock_t& m, std::string_view channel) {
        const Verification v =
            verifier_.verify(m, channel, synced_ ? std::optional<Time>(now()) : std::nullopt);
        if (!v.ok()) {
          ++refused_;
          spdlog::warn("rejected {}", v.reason);
          return;
        }
        ++clock_messages_;
        rate_ = m.rate;
        paused_ = m.paused;
        advance_to(from_utime(m.sim_utime));
      });
}

SimClockExecutor::~SimClockExecutor() = default;

Time SimClockExecutor::now() const { return offset_ + inner_.now().time_since_epoch(); }

TimerHandle SimClockExecutor::after(Duration delay, Task task) {
  return inner_.after(delay, [this, task = std::move(task)] {
    ++reactions_;
    task();
  });
}

TimerHandle SimClockExecutor::every(Duration period, Task task, Duration first) {
  return inner_.every(
      period,
      [this, task = std::move(task)] {
        ++reactions_;
        task();
      },
      first);
}

void SimClockExecutor::post(Task task) {
  if (advancing_.load() == std::this_thread::get_id()) {
    inner_.post([this, task = std::move(task)] {
      ++reactions_;
      task();
    });
  } else {
    driver_.post(std::move(task));
  }
}

void SimClockExecutor::stop() {
  // Nothing more runs: not the timers still due in this advance, nor the advances the driver's
  // reaction in progress would still make (LcmBus handles every waiting message in one reaction).
  // The next run of the driver resumes.
  stopping_ = true;
  inner_.stop();
  driver_.stop();
  driver_.post([this] { stopping_ = false; });
}

// Timers hold handles on inner_, which cancels them itself; nothing is ever scheduled under an
// id of this executor.
void SimClockExecutor::cancel(std::uint64_t) {}

void SimClockExecutor::advance_to(Time t) {
  if (advancing_.load() != std::thread::id{}) return;  // re-entered from one of our reactions
  if (stopping_) return;
  if (!synced_) {
    synced_ = true;
    offset_ = t;
  }
  if (t < now()) {
    ++stale_;
    return;
  }
  advancing_.store(std::this_thread::get_id());
  struct Reset {
    std::atomic<std::thread::id>& a;
    ~Reset() { a.store(std::thread::id{}); }
  } reset{advancing_};
  inner_.run_until(Time{} + (t - offset_));
}

}  // namespace aerie
