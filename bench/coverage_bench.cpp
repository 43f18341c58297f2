// Planning time of the coverage planner (google benchmark, medians via `make bench`): the task
// arena with 3 MAVs (and 1), and a 40-vertex arena with 8 holes and 8 MAVs (and 64, the most).
// Coverage measurement is a separate benchmark: it is verification, not planning.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "coverage/arena.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/planner.hpp"

namespace {

using namespace aerie::coverage;

Arena task_arena() {
  return load_arena_geojson(std::string(AERIE_SOURCE_DIR) +
                            "/tests/data/polygons/mbzirc_ch3.geojson");
}

// A star-shaped 40-vertex arena (radius 80..120 m, seeded) with 8 square 8 m holes on a ring.
Arena holes_arena() {
  Arena a;
  a.origin = aerie::Geodetic{24.4672, 54.6031, 0};
  std::mt19937_64 rng(40);
  std::uniform_real_distribution<double> radius(80, 120);
  for (int i = 0; i < 40; ++i) {
    const double t = 2 * M_PI * i / 40;
    const double r = radius(rng);
    a.boundary.outer.emplace_back(r * std::cos(t), r * std::sin(t));
  }
  for (int k = 0; k < 8; ++k) {
    const double t = 2 * M_PI * k / 8 + 0.2;
    const Point c(45 * std::cos(t), 45 * std::sin(t));
    a.boundary.holes.push_back(
        {c + Point(-4, -4), c + Point(-4, 4), c + Point(4, 4), c + Point(4, -4)});
  }
  return a;
}

void BM_PlanTaskArena3(benchmark::State& state) {
  const Arena arena = task_arena();
  const PlanParams params;
  const auto agents = default_agents(arena, 3, params);
  for (auto _ : state) benchmark::DoNotOptimize(plan_coverage(arena, agents, params));
}
BENCHMARK(BM_PlanTaskArena3)->Unit(benchmark::kMillisecond);

void BM_PlanTaskArena1(benchmark::State& state) {
  const Arena arena = task_arena();
  const PlanParams params;
  const auto agents = default_agents(arena, 1, params);
  for (auto _ : state) benchmark::DoNotOptimize(plan_coverage(arena, agents, params));
}
BENCHMARK(BM_PlanTaskArena1)->Unit(benchmark::kMillisecond);

void BM_Plan40Vertices8Holes8(benchmark::State& state) {
  const Arena arena = holes_arena();
  const PlanParams params;
  const auto agents = default_agents(arena, 8, params);
  for (auto _ : state) benchmark::DoNotOptimize(plan_coverage(arena, agents, params));
}
BENCHMARK(BM_Plan40Vertices8Holes8)->Unit(benchmark::kMillisecond);

void BM_Plan40Vertices8Holes64(benchmark::State& state) {
  const Arena arena = holes_arena();
  const PlanParams params;
  const auto agents = default_agents(arena, 64, params);
  for (auto _ : state) benchmark::DoNotOptimize(plan_coverage(arena, agents, params));
}
BENCHMARK(BM_Plan40Vertices8Holes64)->Unit(benchmark::kMillisecond);

void BM_CoverageCheckTaskArena3(benchmark::State& state) {
  const Arena arena = task_arena();
  const PlanParams params;
  const Plan plan = plan_coverage(arena, default_agents(arena, 3, params), params);
  const auto swaths = plan_swaths(plan);
  for (auto _ : state) benchmark::DoNotOptimize(coverage_ratio(plan.area, swaths));
}
BENCHMARK(BM_CoverageCheckTaskArena3)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
