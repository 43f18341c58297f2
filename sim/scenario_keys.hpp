// The documentation of the scenario file: every key Scenario::load reads, with type, unit,
// default, range and a sentence (`aerie-sim --print-scenario-keys`). The loader and this table
// are two lists; tests/sim/scenario_test.cpp holds them to each other (every documented key is
// accepted, every key the loader reads is documented).
#pragma once

#include <vector>

#include "protocol/params.hpp"

namespace aerie::sim {

// Every key of the scenario file; "[]." stands for each item of a list.
std::vector<params::Spec> scenario_keys();

}  // namespace aerie::sim
