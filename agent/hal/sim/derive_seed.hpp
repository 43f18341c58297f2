// The seeds of a simulated run's random streams: each component (the world's wind and objects,
// each MAV's sensors and camera) draws from its own stream, derived from the scenario seed, so
// adding a draw to one stream changes no other. Shared by the simulator and by the camera an
// agent process renders itself, which must draw what the simulator would.
#pragma once

#include <cstdint>

namespace aerie::hal {

// A seed for component `component` (and `index`, e.g. a MAV id) derived from `seed`
// (splitmix64 of a mix of the three).
constexpr std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t component,
                                    std::uint64_t index = 0) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ull * (component * 1000003ull + index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace aerie::hal
