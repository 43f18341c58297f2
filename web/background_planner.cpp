#include "web/background_planner.hpp"

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/post.hpp>
#include <exception>
#include <stdexcept>

namespace aerie::web {

BackgroundPlanner::BackgroundPlanner(boost::asio::io_context& io) : io_(io) {}

BackgroundPlanner::~BackgroundPlanner() {
  alive_.reset();
  if (worker_.joinable()) worker_.join();
}

void BackgroundPlanner::plan(coverage::Arena arena, std::vector<coverage::AgentSpec> agents,
                             coverage::PlanParams params, Done done) {
  if (busy_) throw std::logic_error("the background planner is busy");
  if (worker_.joinable()) worker_.join();  // the previous plan's thread, already finished
  busy_ = true;
  std::weak_ptr<bool> alive = alive_;
  // Keeps io_.run() from returning while the plan is being made.
  auto work = boost::asio::make_work_guard(io_);
  worker_ = std::thread([this, alive, work = std::move(work), arena = std::move(arena),
                         agents = std::move(agents), params, done = std::move(done)]() mutable {
    Outcome outcome;
    try {
      outcome = coverage::plan_coverage(arena, agents, params);
    } catch (const std::exception& e) {
      outcome = std::string(e.what());
    }
    boost::asio::post(io_, [this, alive, work = std::move(work), done = std::move(done),
                            outcome = std::move(outcome)]() mutable {
      if (alive.expired()) return;
      busy_ = false;
      done(std::move(outcome));
    });
  });
}

}  // namespace aerie::web
