// The landing state machine's table: the landing path, the ways back, refusals, LANDED final.
#include "agent/landing/landing_machine.hpp"

#include <gtest/gtest.h>

#include <vector>

namespace aerie::landing {
namespace {

using S = LandingState;
using E = LandingEvent;

TEST(LandingMachine, SearchFollowLandContact) {
  LandingMachine m;
  std::vector<std::string> entered;
  m.on_enter = [&](S from, S to, E e) {
    entered.push_back(std::string(name_of(from)) + ">" + std::string(name_of(to)) + ":" +
                      std::string(name_of(e)));
  };
  EXPECT_EQ(m.state(), S::kSearch);
  EXPECT_EQ(m.handle(E::kConverged), S::kFollow);
  EXPECT_EQ(m.handle(E::kAligned), S::kLand);
  EXPECT_EQ(m.handle(E::kContact), S::kLanded);
  EXPECT_EQ(entered, (std::vector<std::string>{"SEARCH>FOLLOW:CONVERGED", "FOLLOW>LAND:ALIGNED",
                                               "LAND>LANDED:CONTACT"}));
}

TEST(LandingMachine, AbortReturnsToSearch) {
  LandingMachine m;
  m.handle(E::kConverged);
  m.handle(E::kAligned);
  EXPECT_EQ(m.handle(E::kUnsafe), S::kAbort);
  EXPECT_EQ(m.handle(E::kClimbed), S::kSearch);
  m.handle(E::kConverged);
  m.handle(E::kAligned);
  EXPECT_EQ(m.handle(E::kLost), S::kAbort);
  m.handle(E::kClimbed);
  m.handle(E::kConverged);
  EXPECT_EQ(m.handle(E::kLost), S::kSearch);
}

TEST(LandingMachine, RefusesWithAReasonAndLandedIsFinal) {
  LandingMachine m;
  EXPECT_FALSE(m.handle(E::kContact));
  EXPECT_EQ(m.refusal(), "refused CONTACT in SEARCH");
  EXPECT_FALSE(m.handle(E::kUnsafe));  // only a descent can be unsafe
  EXPECT_EQ(m.state(), S::kSearch);
  m.handle(E::kConverged);
  EXPECT_TRUE(m.refusal().empty());
  m.handle(E::kAligned);
  m.handle(E::kContact);
  for (E e : {E::kConverged, E::kLost, E::kAligned, E::kUnsafe, E::kContact, E::kClimbed}) {
    EXPECT_FALSE(m.handle(e));
    EXPECT_EQ(m.state(), S::kLanded);
  }
  m.reset();
  EXPECT_EQ(m.state(), S::kSearch);
}

TEST(LandingMachine, OneRowPerStateAndEvent) {
  const auto t = LandingMachine::table();
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j)
      EXPECT_FALSE(t[i].from == t[j].from && t[i].event == t[j].event);
  EXPECT_EQ(t.size(), 7u);
}

}  // namespace
}  // namespace aerie::landing
