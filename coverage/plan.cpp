#include "coverage/plan.hpp"

#include <algorithm>
#include <cmath>

#include "coverage/lawnmower.hpp"

namespace aerie::coverage {
namespace {
constexpr double kDegToRad = M_PI / 180;
}  // namespace

double footprint_width(double altitude_m, const PlanParams& p) {
  return 2 * altitude_m * std::tan(p.fov_deg * kDegToRad / 2);
}

double sweep_spacing(double altitude_m, const PlanParams& p) {
  return max_sweep_spacing(altitude_m, p.fov_deg * kDegToRad, p.overlap);
}

void summarize(Plan& plan) {
  plan.makespan_s = 0;
  plan.total_length_m = 0;
  plan.sweep_makespan_s = 0;
  plan.total_sweep_length_m = 0;
  double sum = 0;
  for (const AgentPlan& a : plan.agents) {
    plan.makespan_s = std::max(plan.makespan_s, a.time_s);
    plan.total_length_m += a.length_m;
    plan.sweep_makespan_s = std::max(plan.sweep_makespan_s, a.sweep_time_s);
    plan.total_sweep_length_m += a.sweep_length_m;
    sum += a.time_s;
  }
  const double mean = plan.agents.empty() ? 0 : sum / static_cast<double>(plan.agents.size());
  plan.imbalance = mean > 0 ? plan.makespan_s / mean : 1;
}

}  // namespace aerie::coverage
