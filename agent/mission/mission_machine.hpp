// The agent's mission state machine, as a transition table (state, event, next state). State
// names are mission_state_t's (protocol), so the ground station shows the agent's own names.
// IDLE -> TAKEOFF -> EXPLORE -> (PICKUP -> DROPOFF -> EXPLORE)* -> (another pass: EXPLORE)* ->
// RETURN (trial time up) or LAND (the last pass flown) -> LANDED, plus PAUSE (hold, resume to
// where it was), ABORT (climb to a safe altitude, hold) and RETURN (to launch, land). A refused
// transition is returned as a reason (the agent logs and reports it), never dropped silently. Pure
// logic: what a state does is the agent's business (on_enter).
//
// The table (mission_machine.cpp; airborne = TAKEOFF EXPLORE PICKUP DROPOFF LAND PAUSE ABORT
// RETURN):
//   IDLE/LANDED -START-> TAKEOFF -TAKEOFF_DONE-> EXPLORE -PATH_DONE-> LAND -LANDED-> LANDED
//   EXPLORE -OBJECT_SEEN-> PICKUP -PICKED-> DROPOFF -DROPPED-> EXPLORE; PICKUP -PICK_FAILED->
//   EXPLORE; EXPLORE -PICKED-> DROPOFF (the gripper holds a disc outside PICKUP: deliver it);
//   EXPLORE -PASS_DONE-> EXPLORE (the pass ended, passes left: search the region again);
//   RETURN -ARRIVED_HOME-> LAND
//   TAKEOFF/EXPLORE/PICKUP/DROPOFF/RETURN -PAUSE-> PAUSE -RESUME-> kHistory (the state paused)
//   airborne but ABORT -ABORT-> ABORT; airborne but LAND -LAND-> LAND; airborne but RETURN
//   -RETURN-> RETURN; airborne but RETURN/LAND -LOW_BATTERY-> RETURN; airborne but RETURN/LAND
//   -TIME_UP-> RETURN
// So ABORT leaves only by LAND or RETURN (operator, low battery or the trial's end); IDLE and
// LANDED only by START. One row per (state, event), checked at compile time.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "aerie_msgs/mission_state_t.hpp"
#include "protocol/enum_names.hpp"

namespace aerie::mission {

using State = std::int8_t;  // an aerie_msgs::mission_state_t constant

// name_of(e): "START", "TAKEOFF_DONE", ... (the operator and the logs see these).
AERIE_ENUM(Event, std::int8_t,
           kStart,        // operator START with a mission on board
           kTakeoffDone,  // exploration altitude reached
           kPathDone,     // the last waypoint of the last pass reached (no pass left)
           kObjectSeen,   // perception: a pickable object in the own region
           kPicked,       // gripper contact holding
           kPickFailed,   // give up on this object
           kDropped,      // object released (in the box or the dropping zone)
           kPause,        // operator commands: PAUSE, RESUME, ABORT, LAND, RETURN
           kResume, kAbort, kLand, kReturn,
           kLowBattery,   // battery below the return threshold
           kLanded,       // touchdown detected
           kArrivedHome,  // above the launch point (RETURN, then lands)
           kPassDone,     // the last waypoint of a pass reached, another pass to fly
           kTimeUp        // trial time: leave now to be on the ground at launch before the end
);

std::string state_name(State s);  // from mission_state_t (e.g. "EXPLORE"); kHistory: "HISTORY"

// Pseudo-target of a table row: "the state before the last PAUSE" (the history entry), so the
// resume row is still a plain (from, event, to) row. Never a current state.
inline constexpr State kHistory = -1;

struct Transition {
  State from;
  Event event;
  State to;  // a mission_state_t constant or kHistory
};

class MissionMachine {
 public:
  MissionMachine();

  State state() const;
  // Applies the event: the new state, or std::nullopt with `refusal()` saying why (state and
  // event names). Entering a state calls on_enter(previous, next, event) after the state has
  // changed (an exception from on_enter propagates; the state stays changed). Resume goes back
  // to the state the last PAUSE was entered from.
  std::optional<State> handle(Event e);
  // Why the last handle() was refused, e.g. "refused LOW_BATTERY in IDLE"; empty after a
  // transition that was taken.
  const std::string& refusal() const;
  std::function<void(State from, State to, Event e)> on_enter;

  // The whole table, for tests and documentation.
  static std::span<const Transition> table();

 private:
  State state_;
  State history_;  // the state PAUSE was entered from
  std::string refusal_;
};

}  // namespace aerie::mission
