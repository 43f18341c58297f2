// The exit codes of every Aerie program (aerie, aerie-gs, aerie-agent, aerie-sim), one scheme,
// documented in the top README ("Exit codes"):
//   0  success: the work is done (or --help / --print-* printed what was asked);
//   1  runtime failure: the program started and something failed while it ran (the bus cannot be
//      opened, an I/O error, a plan that does not validate, a command the ground station
//      refused, a simulated mission that did not complete);
//   2  bad usage or bad input, nothing was done: an unknown or malformed option, a value out of
//      range (NaN, negative), a configuration, arena, fleet, scenario, parameter or key file that
//      cannot be used (InputError, std::invalid_argument);
//   3  no answer in time: a peer on the bus did not answer (aerie command).
#pragma once

#include <exception>
#include <stdexcept>

#include "protocol/input_error.hpp"

namespace aerie {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitNoAnswer = 3;

// The exit code for an exception that ended a program: kExitBadInput for InputError and
// std::invalid_argument, kExitFailure for anything else.
inline int exit_code_of(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e) != nullptr) return kExitBadInput;
  if (dynamic_cast<const std::invalid_argument*>(&e) != nullptr) return kExitBadInput;
  return kExitFailure;
}

}  // namespace aerie
