// Faults injected into a lockstep mission at a simulated time, for seeded campaigns: what goes
// wrong, when, and with what. A fault is written `KIND@T[:ARG]` (T in simulated seconds after
// the ground station's START, as `aerie demo --kill-gs-at`):
//
//   gs-killed@T             the ground station's process dies
//   (LockstepMission::kill_ground_station) mav-lost@T[:ID]         MAV ID (default: the highest id)
//   is lost: its on-board computer stops
//                           (the agent node is gone, nothing more on the bus from it) and its
//                           motors stop, so it falls where it was; the others go on
//   rtk-link-down@T         the relay's second correction link (UDP broadcast in the field) is
//                           down from T: corrections still reach the agents over the bus
//   corrections-stopped@T   the base receiver's stream into the relay stops at T: no more
//                           corrections on any link
//   packet-loss@T[:P]       from T on, every message between the agents and the ground station
//                           (each delivery of the radio's bus traffic, and each second-link
//                           datagram) is lost with probability P (default 0.3), independently
//                           and seeded from the scenario's seed; the simulator's own channels
//                           (truth, clock, world events: wires, not radio) are not touched
//
// Each lasts until the end of the run. The kinds' names are FaultKind's, lower case with '-'.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "protocol/enum_names.hpp"

namespace aerie::sil {

AERIE_ENUM(FaultKind, std::uint8_t, kGsKilled, kMavLost, kRtkLinkDown, kCorrectionsStopped,
           kPacketLoss);

struct Fault {
  FaultKind kind = FaultKind::kGsKilled;
  double at_s = 0;                // [s] simulated, after START; >= 0, finite
  std::optional<int> mav_id;      // mav-lost: which MAV (unset: the highest id)
  double loss_probability = 0.3;  // packet-loss: in [0, 1]
};

// "gs-killed" for kGsKilled: the name used in fault specs.
std::string fault_kind_name(FaultKind kind);

// Parses `KIND@T[:ARG]`. @throws std::invalid_argument saying what is wrong with `spec` (an
// unknown kind with the known ones, T not a finite number >= 0, an argument the kind does not
// take or out of range).
Fault parse_fault(std::string_view spec);

// The spec that parse_fault reads back into `f` ("packet-loss@60:0.3").
std::string to_spec(const Fault& f);

}  // namespace aerie::sil
