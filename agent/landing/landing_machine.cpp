#include "agent/landing/landing_machine.hpp"

#include <array>

namespace aerie::landing {
namespace {

using S = LandingState;
using E = LandingEvent;

constexpr std::array<LandingTransition, 7> kTable = {{
    {S::kSearch, E::kConverged, S::kFollow},
    {S::kFollow, E::kAligned, S::kLand},
    {S::kFollow, E::kLost, S::kSearch},
    {S::kLand, E::kContact, S::kLanded},
    {S::kLand, E::kUnsafe, S::kAbort},
    {S::kLand, E::kLost, S::kAbort},
    {S::kAbort, E::kClimbed, S::kSearch},
}};

constexpr bool unique_rows(const std::array<LandingTransition, kTable.size()>& t) {
  for (std::size_t i = 0; i < t.size(); ++i)
    for (std::size_t j = i + 1; j < t.size(); ++j)
      if (t[i].from == t[j].from && t[i].event == t[j].event) return false;
  return true;
}
static_assert(unique_rows(kTable), "two rows for one (state, event)");

constexpr bool landed_is_final(const std::array<LandingTransition, kTable.size()>& t) {
  for (const LandingTransition& r : t)
    if (r.from == S::kLanded) return false;
  return true;
}
static_assert(landed_is_final(kTable), "LANDED must be final");

}  // namespace

std::span<const LandingTransition> LandingMachine::table() { return kTable; }

void LandingMachine::reset() {
  state_ = S::kSearch;
  refusal_.clear();
}

std::optional<LandingState> LandingMachine::handle(LandingEvent e) {
  for (const LandingTransition& t : kTable) {
    if (t.from != state_ || t.event != e) continue;
    const S previous = state_;
    state_ = t.to;
    refusal_.clear();
    if (on_enter) on_enter(previous, t.to, e);
    return t.to;
  }
  refusal_ = "refused " + std::string(name_of(e)) + " in " + std::string(name_of(state_));
  return std::nullopt;
}

}  // namespace aerie::landing
