// Balancing the agents' flight times: the fractions of the area each agent gets are corrected
// by the flight times measured on trial plans until the makespan stops improving.
//   1. Damped correction: f_g <- f_g (mean time / time_g)^0.7, renormalised, for up to 30 rounds;
//      stops when balanced (imbalance < 1.002) or when five rounds in a row gained under 0.1 %.
//   2. Sweep counts are whole numbers, so 1. can stall between two of them: then share moves from
//      the slowest agent to the fastest in steps of 10 % of the slow one's fraction, halved on
//      every step that does not help, while the imbalance is above 1.01.
#pragma once

#include <functional>
#include <limits>
#include <vector>

#include "coverage/plan.hpp"

namespace aerie::coverage {

// The trial plan for `fractions` (one per agent, summing to 1): its agents in fraction order,
// summarized; makespan_s infinite when the plan cannot be used.
using TrialPlan = std::function<Plan(const std::vector<double>& fractions)>;

struct BalanceOptions {
  // [s] the makespan to beat (the best plan of strategies tried before); only better trials
  // are kept.
  double incumbent_s = std::numeric_limits<double>::infinity();
  // Give up as soon as the mean agent time exceeds 1.1 x the best makespan so far: balancing
  // rarely brings the makespan far below the mean.
  bool give_up_when_worse = false;
};

struct Balanced {
  bool improved = false;  // a trial beat options.incumbent_s (by more than 1e-9 s)
  Plan plan;              // the best such trial when improved
};

// @pre fractions non-empty, positive, summing to 1.
Balanced balance(std::vector<double> fractions, const TrialPlan& trial_plan,
                 const BalanceOptions& options);

}  // namespace aerie::coverage
