// Constants that more than one part of Aerie relies on, defined once: the physics every model
// shares, the fleet's network defaults and the link-loss time-out both ends of a link agree on.
#pragma once

#include <chrono>
#include <cstdint>

#include "protocol/time.hpp"

namespace aerie {

// [m/s^2] standard gravity (CGPM 1901), used by every model of the MAV and by its estimator.
inline constexpr double kG = 9.80665;

// Default LCM URL of the fleet bus: UDP multicast that stays on this host (ttl=0).
inline constexpr const char* kDefaultBusUrl = "udpm://239.255.76.67:7667?ttl=0";

// UDP port of the RTK correction relay's second link (the ground station broadcasts one datagram
// per RTCM frame to it; every agent listens on it).
inline constexpr std::uint16_t kRtcmUdpPort = 7702;

// Silence after which a peer counts as gone: the agent flies on alone without the ground
// station's heartbeat, the ground station marks a MAV lost without its heartbeat and status.
inline constexpr Duration kLinkLossTimeout = std::chrono::seconds(3);

// [m] the largest east or north extent of an arena anything in Aerie takes: the coverage planner
// refuses a larger arena (its planning time grows with the number of sweeps), the simulator a
// larger world.
inline constexpr double kMaxArenaExtent = 2'000;

}  // namespace aerie
