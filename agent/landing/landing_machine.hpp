// The Challenge 1 state machine (paper "Finite State Machine"), as a transition table
// (state, event, next state) like the mission machine's:
//   SEARCH -CONVERGED-> FOLLOW -ALIGNED-> LAND -CONTACT-> LANDED (motors off)
//   FOLLOW -LOST-> SEARCH; LAND -LOST-> ABORT; LAND -UNSAFE-> ABORT; ABORT -CLIMBED-> SEARCH
// SEARCH hovers over the track's centre until the tracker converges; FOLLOW rides above the
// deck until over it, slow relative to it and seeing it often enough; LAND is the final
// approach with the lidar safety check; ABORT climbs back to the follow height (or the search
// altitude) and searches again. LANDED is final. A refused event is returned as a reason, never
// dropped silently. Pure logic: what a state does is the agent's business (on_enter).
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>

#include "protocol/enum_names.hpp"

namespace aerie::landing {

// name_of(s): "SEARCH", "FOLLOW", ...
AERIE_ENUM(LandingState, std::int8_t, kSearch, kFollow, kLand, kLanded, kAbort);

AERIE_ENUM(LandingEvent, std::int8_t,
           kConverged,  // the tracker converged (and has seen the deck recently)
           kLost,       // no detection for too long, or the tracker diverged
           kAligned,    // over the deck, slow relative to it, detections often enough
           kUnsafe,     // the lidar safety check failed
           kContact,    // touchdown on the deck
           kClimbed     // the abort's climb is done
);

struct LandingTransition {
  LandingState from;
  LandingEvent event;
  LandingState to;
};

class LandingMachine {
 public:
  LandingState state() const { return state_; }
  // Applies the event: the new state, or std::nullopt with refusal() saying why. Entering a state
  // calls on_enter(previous, next, event) after the state changed.
  std::optional<LandingState> handle(LandingEvent e);
  // E.g. "refused CONTACT in SEARCH"; empty after a transition that was taken.
  const std::string& refusal() const { return refusal_; }
  // Back to SEARCH without an event (a new landing task); on_enter is not called.
  void reset();
  std::function<void(LandingState from, LandingState to, LandingEvent e)> on_enter;

  static std::span<const LandingTransition> table();

 private:
  LandingState state_ = LandingState::kSearch;
  std::string refusal_;
};

}  // namespace aerie::landing
