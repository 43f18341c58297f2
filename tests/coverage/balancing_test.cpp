#include "coverage/balancing.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace aerie::coverage {
namespace {

// Agents that fly `rates[g]` m^2/s over their fraction of 1000 m^2, in whole steps of `step` s
// (as whole sweep counts make times move in steps).
TrialPlan fleet(std::vector<double> rates, double step, int* calls = nullptr) {
  return [rates, step, calls](const std::vector<double>& fractions) {
    if (calls != nullptr) ++*calls;
    Plan p;
    for (std::size_t g = 0; g < fractions.size(); ++g) {
      AgentPlan a;
      a.time_s = std::ceil(1000 * fractions[g] / rates[g] / step) * step;
      p.agents.push_back(a);
    }
    summarize(p);
    return p;
  };
}

TEST(Balancing, FractionsFollowTheAgentsRates) {
  // Rates 1, 2 and 5 m^2/s: the balanced makespan is 1000 / 8 = 125 s.
  const Balanced b = balance({1.0 / 3, 1.0 / 3, 1.0 / 3}, fleet({1, 2, 5}, 1e-6), {});
  ASSERT_TRUE(b.improved);
  EXPECT_NEAR(b.plan.makespan_s, 125, 0.5);
  EXPECT_LT(b.plan.imbalance, 1.01);
}

TEST(Balancing, StepsThatStallTheCorrectionAreRefined) {
  // Times in 10 s steps: the damped correction alone stalls between two steps.
  const Balanced b = balance({0.5, 0.5}, fleet({1, 3}, 10), {});
  ASSERT_TRUE(b.improved);
  EXPECT_LE(b.plan.makespan_s, 260);  // 1000 / 4 = 250 s, rounded up to whole steps
}

TEST(Balancing, OnlyPlansBetterThanTheIncumbentAreReturned) {
  BalanceOptions options;
  options.incumbent_s = 100;  // better than any plan of this fleet
  const Balanced b = balance({0.5, 0.5}, fleet({1, 1}, 1e-6), options);
  EXPECT_FALSE(b.improved);
}

TEST(Balancing, OneAgentIsOneTrial) {
  int calls = 0;
  const Balanced b = balance({1.0}, fleet({2}, 1e-6, &calls), {});
  EXPECT_EQ(calls, 1);
  EXPECT_NEAR(b.plan.makespan_s, 500, 1e-6);
}

TEST(Balancing, ASpeculativeStrategyGivesUpWhenClearlyWorse) {
  int calls = 0;
  BalanceOptions options;
  options.incumbent_s = 400;  // the mean time of this fleet is 500 s whatever the share
  options.give_up_when_worse = true;
  balance({0.9, 0.1}, fleet({1, 1}, 1e-6, &calls), options);
  EXPECT_EQ(calls, 1);
}

TEST(Balancing, UnusableTrialsAreNeverChosen) {
  const TrialPlan unusable = [](const std::vector<double>& f) {
    Plan p = fleet({1, 1}, 1e-6)(f);
    p.makespan_s = std::numeric_limits<double>::infinity();
    return p;
  };
  EXPECT_FALSE(balance({0.5, 0.5}, unusable, {}).improved);
}

}  // namespace
}  // namespace aerie::coverage
