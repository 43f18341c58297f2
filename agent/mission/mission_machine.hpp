// The agent's mission state machine, as a transition table (state, event, next state). State
// names are mission_state_t's (protocol), so the ground station shows the agent's own names.
// IDLE -> TAKEOFF -> EXPLORE -> (PICKUP -> DROPOFF -> EXPLORE)* -> LAND -> LANDED, plus PAUSE
// (hold, resume to where it was), ABORT (climb to a safe altitude, hold) and RETURN (to launch,
// land). A refused transition is returned as a reason (the agent logs and reports it), never
// dropped silently. Pure logic: what a state does is the agent's business (on_enter).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "aerie_msgs/mission_state_t.hpp"

namespace aerie::mission {

using State = std::int8_t;  // an aerie_msgs::mission_state_t constant

enum class Event : std::int8_t {
  kStart,        // operator START with a mission on board
  kTakeoffDone,  // exploration altitude reached
  kPathDone,     // the last waypoint of the exploration path reached
  kObjectSeen,   // perception: a pickable object in the own region
  kPicked,       // gripper contact holding
  kPickFailed,   // give up on this object
  kDropped,      // object released (in the box or the dropping zone)
  kPause,
  kResume,
  kAbort,
  kLand,
  kReturn,       // operator commands
  kLowBattery,   // battery below the return threshold
  kLanded,       // touchdown detected
  kArrivedHome,  // above the launch point (RETURN, then lands)
};

std::string event_name(Event e);
std::string state_name(State s);  // from mission_state_t (e.g. "EXPLORE")

struct Transition {
  State from;
  Event event;
  State to;
};

class MissionMachine {
 public:
  MissionMachine();

  State state() const;
  // Applies the event: the new state, or std::nullopt with `refusal()` saying why (state and
  // event names). Entering a state calls on_enter(previous, next, event).
  std::optional<State> handle(Event e);
  const std::string& refusal() const;
  std::function<void(State from, State to, Event e)> on_enter;

  // The whole table, for tests and documentation.
  static std::span<const Transition> table();
};

}  // namespace aerie::mission
