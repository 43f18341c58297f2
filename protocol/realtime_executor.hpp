// Executor on the wall clock: a Boost.Asio io_context run on the calling thread, steady timers
// for scheduling, the system clock for now() (so header.utime is Unix time in microseconds).
#pragma once

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>
#include <cstdint>
#include <memory>
#include <unordered_map>

#include "protocol/executor.hpp"

namespace aerie {

class RealtimeExecutor final : public Executor {
 public:
  RealtimeExecutor();
  ~RealtimeExecutor() override;

  Time now() const override;
  [[nodiscard]] TimerHandle after(Duration delay, Task task) override;
  [[nodiscard]] TimerHandle every(Duration period, Task task, Duration first) override;
  using Executor::every;
  void post(Task task) override;
  void stop() override;

  // Runs reactions until stop() is called (from a reaction, another thread or a signal handler
  // registered on io_context()).
  void run();
  // Runs reactions for at most `d` of wall time, or until stop().
  void run_for(Duration d);

  // For I/O sources that live on this executor (LCM's file descriptor, sockets, signals).
  boost::asio::io_context& io_context() { return io_; }

 protected:
  void cancel(std::uint64_t id) override;

 private:
  struct Timer;
  void arm(const std::shared_ptr<Timer>& timer);

  boost::asio::io_context io_;
  std::uint64_t next_id_ = 1;
  std::unordered_map<std::uint64_t, std::shared_ptr<Timer>> timers_;
};

}  // namespace aerie
