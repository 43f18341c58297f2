// The planner off the io_context's thread: the plan or the refusal comes back on the thread that
// runs the io_context, one plan at a time, and a planner destroyed while planning calls nothing.
#include "web/background_planner.hpp"

#include <gtest/gtest.h>

#include <thread>

#include "groundstation/fleet_config.hpp"

namespace aerie::web {
namespace {

struct Inputs {
  coverage::Arena arena =
      coverage::load_arena(std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml");
  FleetConfig fleet = load_fleet(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
  std::vector<coverage::AgentSpec> agents = agent_specs(fleet, arena);
};

TEST(BackgroundPlanner, ThePlanComesBackOnTheIoThread) {
  Inputs in;
  boost::asio::io_context io;
  BackgroundPlanner planner(io);
  std::optional<BackgroundPlanner::Outcome> got;
  std::thread::id ran_on;
  planner.plan(in.arena, in.agents, in.fleet.params, [&](BackgroundPlanner::Outcome o) {
    got = std::move(o);
    ran_on = std::this_thread::get_id();
  });
  EXPECT_TRUE(planner.busy());
  EXPECT_THROW(planner.plan(in.arena, in.agents, in.fleet.params, [](auto) {}), std::logic_error);
  io.run();  // returns once the outcome was handed back
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(ran_on, std::this_thread::get_id());
  EXPECT_FALSE(planner.busy());
  const auto* plan = std::get_if<coverage::Plan>(&*got);
  ASSERT_NE(plan, nullptr);
  EXPECT_EQ(plan->agents.size(), 3u);
  EXPECT_GT(plan->makespan_s, 0);
}

TEST(BackgroundPlanner, ARefusalComesBackAsText) {
  Inputs in;
  boost::asio::io_context io;
  BackgroundPlanner planner(io);
  in.agents[0].altitude_m = -1;
  std::optional<BackgroundPlanner::Outcome> got;
  planner.plan(in.arena, in.agents, in.fleet.params,
               [&](BackgroundPlanner::Outcome o) { got = std::move(o); });
  io.run();
  ASSERT_TRUE(got.has_value());
  const auto* text = std::get_if<std::string>(&*got);
  ASSERT_NE(text, nullptr);
  EXPECT_NE(text->find("altitude"), std::string::npos) << *text;
}

TEST(BackgroundPlanner, DestroyedWhilePlanningItCallsNothing) {
  Inputs in;
  boost::asio::io_context io;
  bool called = false;
  {
    BackgroundPlanner planner(io);
    planner.plan(in.arena, in.agents, in.fleet.params, [&](auto) { called = true; });
  }
  io.run();
  EXPECT_FALSE(called);
}

}  // namespace
}  // namespace aerie::web
