#include "coverage/balancing.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace aerie::coverage {
namespace {

// Stage 1 of balance(): damped correction of `fractions` by the measured times.
void correct(std::vector<double>& fractions, const TrialPlan& trial_plan,
             const BalanceOptions& options, Balanced& best, double& best_s,
             std::vector<double>& best_fractions) {
  const std::size_t n = fractions.size();
  double own_best = std::numeric_limits<double>::infinity();
  int stale = 0;
  for (int round = 0; round < (n == 1 ? 1 : 30) && stale < 5; ++round) {
    Plan trial = trial_plan(fractions);
    // Gains below 0.1 % (sweep counts being whole numbers, times move in steps) count as none.
    stale = trial.makespan_s < own_best * (1 - 1e-3) ? 0 : stale + 1;
    own_best = std::min(own_best, trial.makespan_s);
    const bool better = trial.makespan_s < best_s - 1e-9;
    if (better) best_fractions = fractions;
    const double imbalance = trial.imbalance;
    double mean = 0;
    for (const AgentPlan& ap : trial.agents) mean += ap.time_s;
    mean /= static_cast<double>(n);
    std::vector<double> next(n);
    double sum = 0;
    for (std::size_t g = 0; g < n; ++g) {
      next[g] = fractions[g] * std::pow(mean / std::max(1e-3, trial.agents[g].time_s), 0.7);
      sum += next[g];
    }
    if (better) {
      best_s = trial.makespan_s;
      best.plan = std::move(trial);
      best.improved = true;
    }
    if (imbalance < 1.002) break;
    if (options.give_up_when_worse && mean > 1.1 * best_s) break;
    // Move share from slow agents to fast ones, damped.
    for (std::size_t g = 0; g < n; ++g) fractions[g] = next[g] / sum;
  }
}

// Stage 2 of balance(): share moved from the slowest agent to the fastest in shrinking steps.
void refine(std::vector<double> f, const TrialPlan& trial_plan, Balanced& best, double& best_s) {
  const std::size_t n = f.size();
  double step = 0.1;
  Plan current = best.plan;
  for (int tries = 0; tries < 24 && step > 0.004; ++tries) {
    std::size_t slow = 0, fast = 0;
    for (std::size_t g = 0; g < n; ++g) {
      if (current.agents[g].time_s > current.agents[slow].time_s) slow = g;
      if (current.agents[g].time_s < current.agents[fast].time_s) fast = g;
    }
    std::vector<double> trial_f = f;
    const double moved = step * trial_f[slow];
    trial_f[slow] -= moved;
    trial_f[fast] += moved;
    Plan trial = trial_plan(trial_f);
    if (trial.makespan_s < current.makespan_s - 1e-6) {
      f = std::move(trial_f);
      if (trial.makespan_s < best_s - 1e-9) {
        best_s = trial.makespan_s;
        best.plan = trial;
      }
      current = std::move(trial);
    } else {
      step /= 2;
    }
  }
}

}  // namespace

Balanced balance(std::vector<double> fractions, const TrialPlan& trial_plan,
                 const BalanceOptions& options) {
  Balanced best;
  double best_s = options.incumbent_s;
  std::vector<double> best_fractions = fractions;
  correct(fractions, trial_plan, options, best, best_s, best_fractions);
  if (fractions.size() > 1 && best.improved && best.plan.imbalance > 1.01)
    refine(best_fractions, trial_plan, best, best_s);
  return best;
}

}  // namespace aerie::coverage
