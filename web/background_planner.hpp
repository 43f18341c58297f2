// Runs the coverage planner off the ground station's thread: planning an arena takes from
// milliseconds to seconds, and the thread that runs the ground station's nodes and the dashboard
// must never wait for it. One plan at a time; its outcome is handed back on the io_context.
//
// Threads: plan() and busy() on the io_context's thread; the planner runs on a thread of its
// own; `done` runs on the io_context's thread, never after the BackgroundPlanner is destroyed.
// While a plan is being made the io_context has work (its run() does not return for lack of it).
#pragma once

#include <boost/asio/io_context.hpp>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <variant>
#include <vector>

#include "coverage/arena.hpp"
#include "coverage/planner.hpp"

namespace aerie::web {

class BackgroundPlanner {
 public:
  // The plan, or the planner's refusal (coverage::PlanError / ArenaError text).
  using Outcome = std::variant<coverage::Plan, std::string>;
  using Done = std::function<void(Outcome)>;

  // @pre io outlives the planner.
  explicit BackgroundPlanner(boost::asio::io_context& io);
  // Waits for a plan being made (its `done` is not called).
  ~BackgroundPlanner();
  BackgroundPlanner(const BackgroundPlanner&) = delete;
  BackgroundPlanner& operator=(const BackgroundPlanner&) = delete;

  // A plan is being made: its `done` has not run yet.
  bool busy() const { return busy_; }

  // coverage::plan_coverage(arena, agents, params) on the planner's thread, then `done`.
  // @throws std::logic_error when busy().
  void plan(coverage::Arena arena, std::vector<coverage::AgentSpec> agents,
            coverage::PlanParams params, Done done);

 private:
  boost::asio::io_context& io_;
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
  bool busy_ = false;
  std::thread worker_;
};

}  // namespace aerie::web
