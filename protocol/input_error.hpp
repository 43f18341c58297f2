// The base of every error that means "the input is bad" (a file, a value on the command line), as
// opposed to a failure while running: the programs exit with kExitBadInput for it
// (protocol/exit_codes.hpp). ConfigError, FileReadError, coverage's ArenaError and PlanError
// derive from it; what() always names the input and what is wrong with it.
#pragma once

#include <stdexcept>

namespace aerie {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace aerie
