#include "coverage/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "coverage/coverage_check.hpp"
#include "coverage/plan_io.hpp"

namespace aerie::coverage {
namespace {

const std::string kData = std::string(AERIE_SOURCE_DIR) + "/tests/data/polygons/";

struct Case {
  std::string arena;
  int agents;
};

class EveryArenaEveryFleet : public ::testing::TestWithParam<Case> {};

TEST_P(EveryArenaEveryFleet, PlanIsValidAndCoversTheFreeArea) {
  const auto& [name, n] = GetParam();
  const Arena arena = load_arena_geojson(kData + name + ".geojson");
  const PlanParams params;
  const Plan plan = plan_coverage(arena, default_agents(arena, n, params), params);
  ASSERT_EQ(plan.agents.size(), static_cast<std::size_t>(n));
  const auto problems = validate_plan(plan, flyable_space(arena));
  for (const auto& p : problems) ADD_FAILURE() << p;
  const double ratio = coverage_ratio(plan.area, plan_swaths(plan));
  EXPECT_GE(ratio, 0.995);
  EXPECT_LE(ratio, 1.0 + 1e-12);
  for (const AgentPlan& a : plan.agents) {
    EXPECT_GT(a.sweeps, 0) << "agent " << a.id;
    EXPECT_FALSE(a.regions.empty()) << "agent " << a.id;
    EXPECT_LT((a.path.back() - a.launch).norm(), 1e-6) << "agent " << a.id << " ends at its launch";
  }
  EXPECT_GE(plan.imbalance, 1.0);
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  for (const char* f :
       {"mbzirc_ch3", "l_field", "rect_two_holes", "cup_octagon", "collinear_2575"}) {
    for (int n = 1; n <= 8; ++n) cases.push_back({f, n});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Planner, EveryArenaEveryFleet, ::testing::ValuesIn(all_cases()),
                         [](const auto& info) {
                           return info.param.arena + "_" + std::to_string(info.param.agents);
                         });

TEST(Planner, SweepSpacingFollowsThePaper) {
  // d_max = (1 - 0.2) * 2 * 5 * tan(45 deg) = 8 m.
  const Arena arena = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  PlanParams params;
  params.altitude_step_m = 0;
  const Plan plan = plan_coverage(arena, default_agents(arena, 1, params), params);
  EXPECT_NEAR(plan.agents[0].spacing_m, 8.0, 1e-12);
  EXPECT_NEAR(plan.agents[0].swath_m, 10.0, 1e-12);
  EXPECT_NEAR(plan.area.area_m2, 90 * 60 - 100 - 80, 1e-6);
}

// The MBZIRC figures (N = 3, h = 5 m for all, fov 90 deg, overlap 0.2; d_max = 8 m).
TEST(Planner, MbzircFigures) {
  const Arena arena = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  PlanParams params;
  params.altitude_step_m = 0;
  const Plan one = plan_coverage(arena, default_agents(arena, 1, params), params);
  const Plan three = plan_coverage(arena, default_agents(arena, 3, params), params);
  const double ideal = three.area.area_m2 / 8;  // free area / d_max = 652.5 m
  EXPECT_LE(three.imbalance, 1.05);
  EXPECT_LE(three.total_sweep_length_m, 1.20 * ideal);
  EXPECT_LE(one.total_length_m, 1.20 * ideal);  // take-off and landing legs included
  // Target 1.10 x (single-MAV time / 3) is not met (1.13 x): this guards against going back.
  EXPECT_LE(three.makespan_s, 1.15 * one.makespan_s / 3);
  EXPECT_EQ(three.strategy, "lanes");
}

TEST(Planner, DistinctAltitudesByDefault) {
  const Arena arena = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  const auto agents = default_agents(arena, 3, PlanParams{});
  EXPECT_DOUBLE_EQ(agents[0].altitude_m, 5);
  EXPECT_DOUBLE_EQ(agents[1].altitude_m, 6);
  EXPECT_DOUBLE_EQ(agents[2].altitude_m, 7);
  EXPECT_LT((agents[0].launch - arena.launches.at(1)).norm(), 1e-12);
}

TEST(Planner, SameInputSamePlan) {
  const Arena arena = load_arena_geojson(kData + "rect_two_holes.geojson");
  const PlanParams params;
  const Plan a = plan_coverage(arena, default_agents(arena, 4, params), params);
  const Plan b = plan_coverage(arena, default_agents(arena, 4, params), params);
  ASSERT_EQ(a.agents.size(), b.agents.size());
  for (std::size_t i = 0; i < a.agents.size(); ++i) EXPECT_EQ(a.agents[i].path, b.agents[i].path);
}

TEST(Planner, ReplanCoversWhatALostAgentLeft) {
  const Arena arena = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  const PlanParams params;
  const Plan plan = plan_coverage(arena, default_agents(arena, 3, params), params);
  // Agent 2 is lost half way; agents 1 and 3 have flown a third of their paths.
  std::vector<Swath> flown;
  std::vector<AgentSpec> alive;
  for (const AgentPlan& a : plan.agents) {
    const std::size_t upto = a.id == 2 ? a.path.size() / 2 : a.path.size() / 3;
    const auto s = agent_swaths(a, upto);
    flown.insert(flown.end(), s.begin(), s.end());
    if (a.id != 2) {
      AgentSpec spec;
      spec.id = a.id;
      spec.altitude_m = a.altitude_m;
      spec.launch = a.launch;
      spec.start = a.path[upto - 1];
      alive.push_back(spec);
    }
  }
  const Plan again = replan_remaining(arena, flown, alive, params);
  ASSERT_EQ(again.agents.size(), 2u);
  EXPECT_LT(again.area.area_m2, plan.area.area_m2);
  EXPECT_GT(again.area.area_m2, 0);
  for (const auto& p : validate_plan(again, flyable_space(arena))) ADD_FAILURE() << p;
  std::vector<Swath> all = flown;
  const auto more = plan_swaths(again);
  all.insert(all.end(), more.begin(), more.end());
  EXPECT_GE(coverage_ratio(plan.area, all), 0.995);
}

std::string plan_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const PlanError& e) {
    return e.what();
  } catch (const ArenaError& e) {
    return e.what();
  }
  return "(no error)";
}

// Re-planning from starts that no MAV can be at: a clear PlanError, never a crash or a plan
// towards 1e12 m.
TEST(Planner, ReplanRefusesNonFiniteAndFarStarts) {
  const Arena arena = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  const PlanParams params;
  std::vector<AgentSpec> alive = default_agents(arena, 2, params);
  alive[0].start = Point(std::numeric_limits<double>::quiet_NaN(), 0);
  EXPECT_EQ(plan_error([&] { replan_remaining(arena, {}, alive, params); }).substr(0, 23),
            "agent 1: start (nan, 0.");
  alive[0].start = Point(1e12, 0);
  EXPECT_NE(
      plan_error([&] { replan_remaining(arena, {}, alive, params); }).find("m outside the arena"),
      std::string::npos);
  alive[0].start.reset();
  alive[1].launch = Point(0, -std::numeric_limits<double>::infinity());
  EXPECT_NE(plan_error([&] { plan_coverage(arena, alive, params); }).find("launch point"),
            std::string::npos);
  alive[1] = alive[0];
  EXPECT_EQ(plan_error([&] { plan_coverage(arena, alive, params); }), "agent 1 is listed twice");
  alive[1].id = 2;
  alive[1].altitude_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(plan_error([&] { plan_coverage(arena, alive, params); }).find("altitude"),
            std::string::npos);
  const std::vector<Swath> bad{Swath{Point(0, 0), Point(std::nan(""), 0), 8, 6}};
  EXPECT_EQ(
      plan_error([&] { replan_remaining(arena, bad, default_agents(arena, 2, params), params); }),
      "a flown swath has a non-finite end or width");
}

TEST(Planner, ArenasBeyondThePlannersBoundsAreRefused) {
  Arena big;
  big.boundary.outer = {Point(-10'000, -10'000), Point(10'000, -10'000), Point(10'000, 10'000),
                        Point(-10'000, 10'000)};
  const PlanParams params;
  AgentSpec a;
  EXPECT_EQ(plan_error([&] { plan_coverage(big, {a}, params); }),
            "the arena is 20000 m east by 20000 m north; the planner takes at most 2000 m across");
  Arena many;
  for (int i = 0; i < 20'000; ++i) {
    const double t = 2 * 3.141592653589793 * i / 20'000;
    many.boundary.outer.emplace_back(40 * std::cos(t), 40 * std::sin(t));
  }
  EXPECT_EQ(plan_error([&] { plan_coverage(many, {a}, params); }),
            "the arena has 20000 vertices (outer ring, holes and keep-outs); the planner takes at "
            "most 2000");
}

Arena square_arena(std::vector<Keepout> keepouts = {}) {
  Arena a;
  a.origin = Geodetic{24.4, 54.6, 0};
  a.boundary.outer = {{0, 0}, {50, 0}, {50, 40}, {0, 40}};
  a.keepouts = std::move(keepouts);
  return a;
}

TEST(Planner, BadInputIsAClearError) {
  const PlanParams ok;
  EXPECT_EQ(plan_error([&] { default_agents(square_arena(), 0, ok); }),
            "number of agents must be 1..64, got 0");
  EXPECT_EQ(plan_error([&] { default_agents(square_arena(), 65, ok); }),
            "number of agents must be 1..64, got 65");
  PlanParams fov = ok;
  fov.fov_deg = 180;
  EXPECT_NE(plan_error([&] { default_agents(square_arena(), 1, fov); }).find("field of view"),
            std::string::npos);
  PlanParams overlap = ok;
  overlap.overlap = 1;
  EXPECT_NE(plan_error([&] { default_agents(square_arena(), 1, overlap); }).find("overlap"),
            std::string::npos);
  Arena bowtie = square_arena();
  bowtie.boundary.outer = {{0, 0}, {50, 40}, {50, 0}, {0, 40}};
  EXPECT_EQ(plan_error([&] { plan_coverage(bowtie, default_agents(bowtie, 1, ok), ok); }),
            "arena outer ring: the ring intersects itself");
  Arena two = square_arena();
  two.boundary.outer = {{0, 0}, {50, 0}, {50, 0}, {0, 0}};
  EXPECT_EQ(plan_error([&] { plan_coverage(two, default_agents(square_arena(), 1, ok), ok); }),
            "arena outer ring: fewer than 3 distinct vertices (2)");
  const Arena covered = square_arena({Keepout{"all", {{-1, -1}, {51, -1}, {51, 41}, {-1, 41}}}});
  EXPECT_EQ(plan_error([&] { plan_coverage(covered, default_agents(covered, 1, ok), ok); }),
            "the keep-outs and holes cover the whole arena");
  const Arena crossed = square_arena({Keepout{"z", {{10, 10}, {20, 20}, {20, 10}, {10, 20}}}});
  EXPECT_EQ(plan_error([&] { plan_coverage(crossed, default_agents(crossed, 1, ok), ok); }),
            "keep-out 'z': the ring intersects itself");
}

TEST(Planner, ClockwiseRingsAreAcceptedAndOutsideKeepoutsWarn) {
  Arena a = square_arena({Keepout{"far", {{100, 100}, {110, 100}, {110, 110}, {100, 110}}}});
  std::reverse(a.boundary.outer.begin(), a.boundary.outer.end());
  const PlanParams params;
  const Plan plan = plan_coverage(a, default_agents(a, 2, params), params);
  EXPECT_NEAR(plan.area.area_m2, 2000, 1e-6);
  ASSERT_EQ(plan.warnings.size(), 1u);
  EXPECT_EQ(plan.warnings[0], "keep-out 'far' lies outside the arena");
}

TEST(Planner, KeepoutsBecomeNotchesHolesAndMerge) {
  // One keep-out on the edge (a notch), two overlapping inside (one hole).
  const Arena a = square_arena({Keepout{"edge", {{-5, 10}, {5, 10}, {5, 20}, {-5, 20}}},
                                Keepout{"a", {{20, 20}, {30, 20}, {30, 30}, {20, 30}}},
                                Keepout{"b", {{25, 25}, {35, 25}, {35, 35}, {25, 35}}}});
  const FreeArea free = compute_free_area(a);
  ASSERT_EQ(free.components.size(), 1u);
  EXPECT_EQ(free.components[0].holes.size(), 1u);
  EXPECT_NEAR(free.area_m2, 2000 - 50 - (100 + 100 - 25), 1e-9);
}

TEST(PlanIo, OutputsHaveTheDocumentedShape) {
  const Arena arena = load_arena_geojson(kData + "mbzirc_ch3.geojson");
  const PlanParams params;
  const Plan plan = plan_coverage(arena, default_agents(arena, 3, params), params);
  const auto doc = nlohmann::json::parse(plan_json(plan, PlanFigures{0.999, 1}, params));
  for (const char* key : {"free_area_m2", "coverage_ratio", "makespan_s", "imbalance",
                          "total_length_m", "planning_ms", "agents"}) {
    EXPECT_TRUE(doc.contains(key)) << key;
  }
  ASSERT_EQ(doc["agents"].size(), 3u);
  for (const char* key : {"id", "area_m2", "sweeps", "length_m", "time_s", "altitude_m"}) {
    EXPECT_TRUE(doc["agents"][0].contains(key)) << key;
  }
  const auto geo = nlohmann::json::parse(plan_geojson(plan, arena));
  int regions = 0, paths = 0;
  for (const auto& f : geo["features"]) {
    if (f["properties"]["role"] == "region") {
      ++regions;
      EXPECT_EQ(f["geometry"]["type"], "Polygon");
    } else {
      ++paths;
      EXPECT_EQ(f["properties"]["role"], "path");
      EXPECT_EQ(f["geometry"]["type"], "LineString");
      EXPECT_TRUE(f["properties"].contains("swath_m"));
      EXPECT_TRUE(f["properties"].contains("altitude_m"));
      const auto& c = f["geometry"]["coordinates"][0];
      EXPECT_NEAR(c[0].get<double>(), 54.603, 1e-2);  // longitude first
      EXPECT_NEAR(c[1].get<double>(), 24.467, 1e-2);
    }
  }
  EXPECT_EQ(paths, 3);
  EXPECT_GE(regions, 3);
  const auto qgc = nlohmann::json::parse(qgc_plan(plan.agents[0], arena, params));
  EXPECT_EQ(qgc["fileType"], "Plan");
  EXPECT_EQ(qgc["mission"]["items"][0]["command"], 22);
  EXPECT_EQ(qgc["mission"]["items"].back()["command"], 21);
  const std::string svg = plan_svg(plan, arena);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("DZ"), std::string::npos);
}

}  // namespace
}  // namespace aerie::coverage
