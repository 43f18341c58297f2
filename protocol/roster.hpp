// The roster of a fleet: every node that may speak on the bus, its role and its Ed25519 public
// key. It is the `nodes:` section of the fleet file, read the same way by every process (the
// ground station, each agent, the simulator, `aerie command`); a process reads only that
// section, so the agent needs nothing else of the file.
//
//   nodes:
//     - {id: 1000, role: ground_station, public_key: 3d4017c3e843895a92b70aa74d1b7ebc...}
//     - {id: 1002, role: operator,       public_key: ...}
//     - {id: 1001, role: simulator,      public_key: ...}   # simulated runs only
//     - {id: 1,    role: agent,          public_key: ...}
//
// A role goes with its ids (header_t): agent 1..MAX_AGENT, ground_station GROUND_STATION,
// simulator SIMULATOR, operator OPERATOR; the RTK correction relay runs inside the ground
// station and signs as it. `aerie keygen --role ROLE [--id N]` writes a private key and prints
// the line for this section.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "protocol/config.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/node_key.hpp"

namespace aerie {

// name_of: "AGENT", "GROUND_STATION", "SIMULATOR", "OPERATOR"; the fleet file writes them in
// lower case.
AERIE_ENUM(Role, std::uint8_t, kAgent, kGroundStation, kSimulator, kOperator);

// "ground_station" for Role::kGroundStation.
std::string role_key(Role role);
// The role of a fleet-file word ("agent", "ground_station", ...; any case).
std::optional<Role> role_from_key(std::string_view word);
// The heartbeat_t::ROLE_* constant of a role.
std::int8_t heartbeat_role(Role role);
// Whether `id` is an id of `role` (header_t's ranges above).
bool id_fits_role(std::int32_t id, Role role);
// The id of a single-node role (ground station, simulator, operator); nullopt for kAgent.
std::optional<std::int32_t> fixed_id(Role role);

struct RosterNode {
  std::int32_t id = 0;
  Role role = Role::kAgent;
  PublicKey key;
};

class Roster {
 public:
  Roster() = default;
  // @throws std::invalid_argument for an id that does not fit its role, or a duplicate id.
  explicit Roster(std::vector<RosterNode> nodes);

  // The `nodes` section of a fleet file (the rest of the file is not read).
  // @throws ConfigError (file:line:col, key) for a missing file or section, a missing or unknown
  //         key, an unknown role, an id that does not fit its role, a duplicate id, or a public
  //         key that is not 64 hex digits of an Ed25519 key.
  static Roster load(const std::filesystem::path& fleet_file);
  // The `nodes` section of a fleet file already open (its keys are marked read, so the caller's
  // reject_unknown() accepts them). An absent section gives an empty roster.
  // @throws ConfigError as load().
  static Roster from_config(const Config& fleet);

  const std::vector<RosterNode>& nodes() const { return nodes_; }
  bool empty() const { return nodes_.empty(); }
  // The node with this id; null when it is not in the roster.
  const RosterNode* find(std::int32_t id) const;
  // The ids of the agents, ascending.
  std::vector<std::int32_t> agent_ids() const;

  // The fleet file's line of a node: "  - {id: 3, role: agent, public_key: HEX}".
  static std::string yaml_line(const RosterNode& node);
  // The whole section, "nodes:\n" and one yaml_line per node.
  std::string yaml() const;

  // Checks that `key` is the key of node `id` in the roster (a node starting with the private
  // key of another, or with a key the fleet file does not know, is refused before it speaks).
  // @throws std::runtime_error saying which, with `where` (the key file) in front.
  void check_own_key(std::int32_t id, const PublicKey& key, const std::string& where) const;

 private:
  std::vector<RosterNode> nodes_;  // ascending id
};

}  // namespace aerie
