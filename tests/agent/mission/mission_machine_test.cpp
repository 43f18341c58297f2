// The mission state machine: the table's shape, every row taken from a reachable state, the
// refusals and the PAUSE history.
#include "agent/mission/mission_machine.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace aerie::mission {
namespace {

using M = aerie_msgs::mission_state_t;

const std::vector<Event> kAllEvents = {Event::kStart,      Event::kTakeoffDone, Event::kPathDone,
                                       Event::kObjectSeen, Event::kPicked,      Event::kPickFailed,
                                       Event::kDropped,    Event::kPause,       Event::kResume,
                                       Event::kAbort,      Event::kLand,        Event::kReturn,
                                       Event::kLowBattery, Event::kLanded,      Event::kArrivedHome,
                                       Event::kPassDone,   Event::kTimeUp};

const std::set<State> kAirborne = {M::TAKEOFF, M::EXPLORE, M::PICKUP, M::DROPOFF,
                                   M::LAND,    M::PAUSE,   M::ABORT,  M::RETURN};

MissionMachine replay(const std::vector<Event>& events) {
  MissionMachine m;
  for (Event e : events) EXPECT_TRUE(m.handle(e).has_value()) << name_of(e);
  return m;
}

// The shortest event sequence from IDLE to every reachable state (run on the machine itself,
// so the history entry resolves as it does in flight).
std::map<State, std::vector<Event>> reachable() {
  std::map<State, std::vector<Event>> seen{{M::IDLE, {}}};
  std::deque<std::vector<Event>> todo{{}};
  while (!todo.empty()) {
    const std::vector<Event> path = todo.front();
    todo.pop_front();
    for (Event e : kAllEvents) {
      MissionMachine m = replay(path);
      if (!m.handle(e)) continue;
      if (seen.count(m.state())) continue;
      std::vector<Event> next = path;
      next.push_back(e);
      seen[m.state()] = next;
      todo.push_back(next);
    }
  }
  return seen;
}

TEST(MissionMachine, TableHasNoDuplicateStateEventPairs) {
  std::set<std::pair<State, Event>> keys;
  for (const Transition& t : MissionMachine::table())
    EXPECT_TRUE(keys.insert({t.from, t.event}).second)
        << state_name(t.from) << " " << name_of(t.event);
  EXPECT_EQ(keys.size(), MissionMachine::table().size());
}

TEST(MissionMachine, EveryRowIsReachableAndBehaves) {
  const auto paths = reachable();
  for (const Transition& t : MissionMachine::table()) {
    SCOPED_TRACE(state_name(t.from) + " -" + std::string(name_of(t.event)) + "-> " +
                 state_name(t.to));
    ASSERT_TRUE(paths.count(t.from)) << "row's state is unreachable";
    MissionMachine m = replay(paths.at(t.from));
    ASSERT_EQ(m.state(), t.from);
    std::vector<std::tuple<State, State, Event>> entered;
    m.on_enter = [&](State from, State to, Event e) { entered.emplace_back(from, to, e); };
    const auto next = m.handle(t.event);
    ASSERT_TRUE(next.has_value()) << m.refusal();
    if (t.to == kHistory) {
      // The shortest way into PAUSE came from the state before the last PAUSE event.
      const auto& p = paths.at(t.from);
      const MissionMachine before = replay(std::vector<Event>(p.begin(), p.end() - 1));
      EXPECT_EQ(*next, before.state());
    } else {
      EXPECT_EQ(*next, t.to);
    }
    EXPECT_EQ(m.state(), *next);
    EXPECT_TRUE(m.refusal().empty());
    ASSERT_EQ(entered.size(), 1u);
    EXPECT_EQ(entered[0], std::make_tuple(t.from, *next, t.event));
  }
}

TEST(MissionMachine, EveryMissionStateOfTheMachineIsReachable) {
  const auto paths = reachable();
  for (State s : {M::IDLE, M::TAKEOFF, M::EXPLORE, M::PICKUP, M::DROPOFF, M::LAND, M::PAUSE,
                  M::ABORT, M::RETURN, M::LANDED})
    EXPECT_TRUE(paths.count(s)) << state_name(s);
  // Challenge 1's states are not part of this machine.
  EXPECT_FALSE(paths.count(M::SEARCH));
  EXPECT_FALSE(paths.count(M::FOLLOW));
  EXPECT_FALSE(paths.count(M::PLATFORM_LAND));
}

TEST(MissionMachine, NominalMission) {
  MissionMachine m;
  EXPECT_EQ(m.state(), M::IDLE);
  const std::vector<std::pair<Event, State>> steps = {
      {Event::kStart, M::TAKEOFF},     {Event::kTakeoffDone, M::EXPLORE},
      {Event::kObjectSeen, M::PICKUP}, {Event::kPickFailed, M::EXPLORE},
      {Event::kObjectSeen, M::PICKUP}, {Event::kPicked, M::DROPOFF},
      {Event::kDropped, M::EXPLORE},   {Event::kPassDone, M::EXPLORE},
      {Event::kPicked, M::DROPOFF},    {Event::kDropped, M::EXPLORE},
      {Event::kPathDone, M::LAND},     {Event::kLanded, M::LANDED},
      {Event::kStart, M::TAKEOFF}};
  for (const auto& [e, s] : steps) {
    EXPECT_EQ(m.handle(e), std::optional<State>(s)) << name_of(e) << ": " << m.refusal();
  }
}

TEST(MissionMachine, RefusalNamesEventAndState) {
  MissionMachine m;
  EXPECT_FALSE(m.handle(Event::kLowBattery).has_value());
  EXPECT_EQ(m.refusal(), "refused LOW_BATTERY in IDLE");
  EXPECT_EQ(m.state(), M::IDLE);
  ASSERT_TRUE(m.handle(Event::kStart));
  EXPECT_TRUE(m.refusal().empty());
  EXPECT_FALSE(m.handle(Event::kDropped));
  EXPECT_EQ(m.refusal(), "refused DROPPED in TAKEOFF");
  EXPECT_FALSE(m.handle(Event::kResume));
  EXPECT_EQ(m.refusal(), "refused RESUME in TAKEOFF");
  EXPECT_EQ(m.state(), M::TAKEOFF);
}

TEST(MissionMachine, NothingButStartLeavesTheGround) {
  for (State ground : {M::IDLE, M::LANDED}) {
    for (Event e : kAllEvents) {
      MissionMachine m = replay(reachable().at(ground));
      const auto next = m.handle(e);
      if (e == Event::kStart) {
        EXPECT_EQ(next, std::optional<State>(M::TAKEOFF));
      } else {
        EXPECT_FALSE(next) << state_name(ground) << " took " << name_of(e);
        EXPECT_EQ(m.refusal(), "refused " + std::string(name_of(e)) + " in " + state_name(ground));
      }
    }
  }
}

TEST(MissionMachine, PauseResumesToTheStateBeforeIt) {
  const auto paths = reachable();
  for (State s : {M::TAKEOFF, M::EXPLORE, M::PICKUP, M::DROPOFF, M::RETURN}) {
    MissionMachine m = replay(paths.at(s));
    EXPECT_EQ(m.handle(Event::kPause), std::optional<State>(M::PAUSE));
    EXPECT_FALSE(m.handle(Event::kPause));
    EXPECT_EQ(m.refusal(), "refused PAUSE in PAUSE");
    EXPECT_EQ(m.handle(Event::kResume), std::optional<State>(s)) << state_name(s);
    EXPECT_FALSE(m.handle(Event::kResume)) << "resume outside PAUSE";
    // A second pause remembers the new state, not the first one.
    if (s == M::EXPLORE) {
      ASSERT_TRUE(m.handle(Event::kObjectSeen));
      ASSERT_TRUE(m.handle(Event::kPause));
      EXPECT_EQ(m.handle(Event::kResume), std::optional<State>(M::PICKUP));
    }
  }
  for (State s : {M::LAND, M::ABORT}) {
    MissionMachine m = replay(paths.at(s));
    EXPECT_FALSE(m.handle(Event::kPause)) << state_name(s);
  }
}

TEST(MissionMachine, AbortLeavesOnlyByLandOrReturn) {
  const auto paths = reachable();
  for (State s : kAirborne) {
    MissionMachine m = replay(paths.at(s));
    if (s == M::ABORT) continue;
    EXPECT_EQ(m.handle(Event::kAbort), std::optional<State>(M::ABORT)) << state_name(s);
  }
  for (Event e : kAllEvents) {
    MissionMachine m = replay(paths.at(M::ABORT));
    const auto next = m.handle(e);
    if (e == Event::kLand) {
      EXPECT_EQ(next, std::optional<State>(M::LAND));
    } else if (e == Event::kReturn || e == Event::kLowBattery || e == Event::kTimeUp) {
      EXPECT_EQ(next, std::optional<State>(M::RETURN));
    } else {
      EXPECT_FALSE(next) << "ABORT took " << name_of(e);
    }
  }
}

TEST(MissionMachine, OperatorCommandsAndLowBatteryFromAirborneStates) {
  const auto paths = reachable();
  for (State s : kAirborne) {
    SCOPED_TRACE(state_name(s));
    {
      MissionMachine m = replay(paths.at(s));
      const auto next = m.handle(Event::kLand);
      if (s == M::LAND)
        EXPECT_FALSE(next);
      else
        EXPECT_EQ(next, std::optional<State>(M::LAND));
    }
    {
      MissionMachine m = replay(paths.at(s));
      const auto next = m.handle(Event::kReturn);
      if (s == M::RETURN)
        EXPECT_FALSE(next);
      else
        EXPECT_EQ(next, std::optional<State>(M::RETURN));
    }
    {
      MissionMachine m = replay(paths.at(s));
      const auto next = m.handle(Event::kLowBattery);
      if (s == M::RETURN || s == M::LAND)
        EXPECT_FALSE(next);  // already on the way down
      else
        EXPECT_EQ(next, std::optional<State>(M::RETURN));
    }
  }
  MissionMachine m = replay(paths.at(M::RETURN));
  EXPECT_EQ(m.handle(Event::kArrivedHome), std::optional<State>(M::LAND));
  EXPECT_EQ(m.handle(Event::kLanded), std::optional<State>(M::LANDED));
}

TEST(MissionMachine, TrialEndSendsEveryFlyingStateHomeExceptThoseAlreadyGoingDown) {
  const auto paths = reachable();
  for (State s : kAirborne) {
    MissionMachine m = replay(paths.at(s));
    const auto next = m.handle(Event::kTimeUp);
    if (s == M::RETURN || s == M::LAND) {
      EXPECT_FALSE(next) << state_name(s);
      EXPECT_EQ(m.refusal(), "refused TIME_UP in " + state_name(s));
    } else {
      EXPECT_EQ(next, std::optional<State>(M::RETURN)) << state_name(s);
    }
  }
  for (State s : {M::IDLE, M::LANDED}) {
    MissionMachine m = replay(paths.at(s));
    EXPECT_FALSE(m.handle(Event::kTimeUp)) << state_name(s);
  }
}

TEST(MissionMachine, PassesRepeatOnlyFromExploreAndADiscHeldThereIsDelivered) {
  const auto paths = reachable();
  for (const auto& [s, path] : paths) {
    MissionMachine m = replay(path);
    std::vector<std::tuple<State, State, Event>> entered;
    m.on_enter = [&](State from, State to, Event e) { entered.emplace_back(from, to, e); };
    const auto next = m.handle(Event::kPassDone);
    if (s == M::EXPLORE) {
      // A self-transition still enters the state, so the agent starts the next pass.
      EXPECT_EQ(next, std::optional<State>(M::EXPLORE));
      ASSERT_EQ(entered.size(), 1u);
      EXPECT_EQ(entered[0], std::make_tuple(M::EXPLORE, M::EXPLORE, Event::kPassDone));
    } else {
      EXPECT_FALSE(next) << state_name(s);
      EXPECT_TRUE(entered.empty());
    }
  }
  MissionMachine m = replay(paths.at(M::EXPLORE));
  EXPECT_EQ(m.handle(Event::kPicked), std::optional<State>(M::DROPOFF));
  EXPECT_FALSE(m.handle(Event::kPicked));
  EXPECT_EQ(m.refusal(), "refused PICKED in DROPOFF");
}

TEST(MissionMachine, NamesComeFromTheProtocol) {
  EXPECT_EQ(state_name(M::EXPLORE), "EXPLORE");
  EXPECT_EQ(state_name(M::PLATFORM_LAND), "PLATFORM_LAND");
  EXPECT_EQ(state_name(kHistory), "HISTORY");
  EXPECT_EQ(state_name(99), "UNKNOWN(99)");
  std::set<std::string> names;
  for (Event e : kAllEvents)
    EXPECT_TRUE(names.insert(std::string(name_of(e))).second) << name_of(e);
  EXPECT_EQ(name_of(Event::kArrivedHome), "ARRIVED_HOME");
  EXPECT_EQ(name_of(Event::kTakeoffDone), "TAKEOFF_DONE");
  EXPECT_EQ(name_of(Event::kPassDone), "PASS_DONE");
  EXPECT_EQ(name_of(Event::kTimeUp), "TIME_UP");
  EXPECT_EQ(enum_names(Event{}).size(), kAllEvents.size());
}

TEST(MissionMachine, Deterministic) {
  const std::vector<Event> events = {Event::kStart,       Event::kPause,       Event::kResume,
                                     Event::kTakeoffDone, Event::kLowBattery,  Event::kPause,
                                     Event::kResume,      Event::kArrivedHome, Event::kLanded};
  MissionMachine a, b;
  for (Event e : events) {
    EXPECT_EQ(a.handle(e), b.handle(e));
    EXPECT_EQ(a.refusal(), b.refusal());
  }
  EXPECT_EQ(a.state(), M::LANDED);
}

}  // namespace
}  // namespace aerie::mission
