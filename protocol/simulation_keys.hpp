// Deterministic node keys for simulated runs (the lockstep mission, the simulator's own tests):
// the key of a node is a function of its id, so every part of one process can make the roster
// without files. Anyone can compute them: never use them for a fleet that flies (aerie keygen
// makes real keys).
#pragma once

#include <cstdint>
#include <vector>

#include "protocol/node_key.hpp"
#include "protocol/roster.hpp"

namespace aerie {

// The private key of node `id` in a simulated run.
PrivateKey simulation_key(std::int32_t id);

// A roster of simulation keys: the ground station, the operator, the simulator and each of
// `agents` (ids 1..header_t::MAX_AGENT). @throws std::invalid_argument for an id out of range.
Roster simulation_roster(const std::vector<std::int32_t>& agents);

}  // namespace aerie
