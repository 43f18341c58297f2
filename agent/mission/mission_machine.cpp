#include "agent/mission/mission_machine.hpp"

#include <array>

#include "protocol/enum_names.hpp"

namespace aerie::mission {
namespace {

using M = aerie_msgs::mission_state_t;

constexpr State kIdle = M::IDLE, kTakeoff = M::TAKEOFF, kExplore = M::EXPLORE, kPickup = M::PICKUP,
                kDropoff = M::DROPOFF, kLand = M::LAND, kPause = M::PAUSE, kAbort = M::ABORT,
                kReturn = M::RETURN, kLanded = M::LANDED;

// The states in which the MAV flies (operator LAND/RETURN/ABORT and low battery apply).
constexpr std::array<State, 8> kAirborne = {kTakeoff, kExplore, kPickup, kDropoff,
                                            kLand,    kPause,   kAbort,  kReturn};

constexpr std::size_t kRows = 12 + 5 + 1 + 7 + 7 + 7 + 6 + 6;

// Built from the rules (so "from every airborne state" is written once), still a plain table.
constexpr std::array<Transition, kRows> make_table() {
  std::array<Transition, kRows> t{};
  std::size_t n = 0;
  const auto row = [&](State from, Event e, State to) { t[n++] = Transition{from, e, to}; };
  // The mission.
  row(kIdle, Event::kStart, kTakeoff);
  row(kLanded, Event::kStart, kTakeoff);  // a new mission after landing
  row(kTakeoff, Event::kTakeoffDone, kExplore);
  row(kExplore, Event::kPathDone, kLand);
  row(kExplore, Event::kPassDone, kExplore);  // another pass over the region
  row(kExplore, Event::kObjectSeen, kPickup);
  row(kPickup, Event::kPicked, kDropoff);
  row(kExplore, Event::kPicked, kDropoff);  // holding a disc while exploring: deliver it
  row(kPickup, Event::kPickFailed, kExplore);
  row(kDropoff, Event::kDropped, kExplore);
  row(kReturn, Event::kArrivedHome, kLand);
  row(kLand, Event::kLanded, kLanded);
  // PAUSE and the history entry.
  for (State s : {kTakeoff, kExplore, kPickup, kDropoff, kReturn}) row(s, Event::kPause, kPause);
  row(kPause, Event::kResume, kHistory);
  // ABORT from every airborne state but itself.
  for (State s : kAirborne)
    if (s != kAbort) row(s, Event::kAbort, kAbort);
  // Operator LAND from every airborne state but LAND (ABORT leaves only by LAND or RETURN).
  for (State s : kAirborne)
    if (s != kLand) row(s, Event::kLand, kLand);
  // Operator RETURN from every airborne state but RETURN.
  for (State s : kAirborne)
    if (s != kReturn) row(s, Event::kReturn, kReturn);
  // Low battery: return from every airborne state not already returning or landing.
  for (State s : kAirborne)
    if (s != kReturn && s != kLand) row(s, Event::kLowBattery, kReturn);
  // The trial's end: home in time, from every airborne state not already returning or landing.
  for (State s : kAirborne)
    if (s != kReturn && s != kLand) row(s, Event::kTimeUp, kReturn);
  if (n != kRows) throw "kRows does not match the rows written";  // compile-time error
  return t;
}

constexpr std::array<Transition, kRows> kTable = make_table();

constexpr bool unique_rows(const std::array<Transition, kRows>& t) {
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j)
      if (t[i].from == t[j].from && t[i].event == t[j].event) return false;
  return true;
}
static_assert(unique_rows(kTable), "two rows for one (state, event)");

}  // namespace

std::string state_name(State s) {
  if (s == kHistory) return "HISTORY";
  return constant_name<M>(s);
}

MissionMachine::MissionMachine() : state_(kIdle), history_(kIdle) {}

State MissionMachine::state() const { return state_; }

const std::string& MissionMachine::refusal() const { return refusal_; }

std::span<const Transition> MissionMachine::table() { return kTable; }

std::optional<State> MissionMachine::handle(Event e) {
  for (const Transition& t : kTable) {
    if (t.from != state_ || t.event != e) continue;
    const State previous = state_;
    const State next = t.to == kHistory ? history_ : t.to;
    if (next == kPause) history_ = previous;
    state_ = next;
    refusal_.clear();
    if (on_enter) on_enter(previous, next, e);
    return next;
  }
  refusal_ = "refused " + std::string(name_of(e)) + " in " + state_name(state_);
  return std::nullopt;
}

}  // namespace aerie::mission
