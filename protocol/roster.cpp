#include "protocol/roster.hpp"

#include "protocol/input_error.hpp"

#include <algorithm>
#include <cctype>
#include <map>
#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"

namespace aerie {

namespace {
using H = aerie_msgs::header_t;
}  // namespace

std::string role_key(Role role) {
  std::string s(name_of(role));
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::optional<Role> role_from_key(std::string_view word) {
  std::string s(word);
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return enum_from_name<Role>(s);
}

std::int8_t heartbeat_role(Role role) {
  using B = aerie_msgs::heartbeat_t;
  switch (role) {
    case Role::kAgent:
      return B::ROLE_AGENT;
    case Role::kGroundStation:
      return B::ROLE_GROUND_STATION;
    case Role::kSimulator:
      return B::ROLE_SIMULATOR;
    case Role::kOperator:
      return B::ROLE_OPERATOR;
  }
  return -1;
}

std::optional<std::int32_t> fixed_id(Role role) {
  switch (role) {
    case Role::kAgent:
      return std::nullopt;
    case Role::kGroundStation:
      return H::GROUND_STATION;
    case Role::kSimulator:
      return H::SIMULATOR;
    case Role::kOperator:
      return H::OPERATOR;
  }
  return std::nullopt;
}

bool id_fits_role(std::int32_t id, Role role) {
  if (role == Role::kAgent) return id >= 1 && id <= H::MAX_AGENT;
  return fixed_id(role) == id;
}

namespace {

std::string id_rule(Role role) {
  if (role == Role::kAgent) return "an agent's id is 1.." + std::to_string(H::MAX_AGENT);
  return "the " + role_key(role) + "'s id is " + std::to_string(*fixed_id(role));
}

}  // namespace

Roster::Roster(std::vector<RosterNode> nodes) : nodes_(std::move(nodes)) {
  std::sort(nodes_.begin(), nodes_.end(),
            [](const RosterNode& a, const RosterNode& b) { return a.id < b.id; });
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const RosterNode& n = nodes_[i];
    if (!id_fits_role(n.id, n.role)) {
      throw std::invalid_argument("roster: node " + std::to_string(n.id) + " cannot be a " +
                                  role_key(n.role) + ": " + id_rule(n.role));
    }
    if (i > 0 && nodes_[i - 1].id == n.id)
      throw std::invalid_argument("roster: node " + std::to_string(n.id) + " appears twice");
  }
}

Roster Roster::load(const std::filesystem::path& fleet_file) {
  const Config cfg = Config::load(fleet_file);
  if (!cfg.has("nodes")) {
    throw cfg.error("",
                    "no 'nodes' section: the fleet's public keys and roles (aerie keygen "
                    "prints each node's line)");
  }
  return from_config(cfg);
}

Roster Roster::from_config(const Config& fleet) {
  if (!fleet.has("nodes")) return Roster();
  const std::vector<Config> items = fleet.children("nodes");
  if (items.empty()) throw fleet.error("nodes", "lists no node");
  std::vector<RosterNode> nodes;
  std::map<std::int32_t, std::size_t> seen;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const Config& c = items[i];
    RosterNode n;
    const auto id = c.get<std::int64_t>("id");
    const std::string word = c.get<std::string>("role");
    const auto role = role_from_key(word);
    if (!role) {
      throw c.error("role", "unknown role '" + word +
                                "' (valid: agent, ground_station, simulator, operator)");
    }
    n.role = *role;
    if (id < INT32_MIN || id > INT32_MAX || !id_fits_role(static_cast<std::int32_t>(id), n.role))
      throw c.error("id", id_rule(n.role));
    n.id = static_cast<std::int32_t>(id);
    if (auto [it, fresh] = seen.emplace(n.id, i); !fresh) {
      throw c.error("id", "duplicate node id " + std::to_string(n.id) + " (also nodes[" +
                              std::to_string(it->second) + "])");
    }
    try {
      n.key = PublicKey::from_hex(c.get<std::string>("public_key"));
    } catch (const std::invalid_argument& e) {
      throw c.error("public_key", e.what());
    }
    c.reject_unknown();
    nodes.push_back(std::move(n));
  }
  return Roster(std::move(nodes));
}

const RosterNode* Roster::find(std::int32_t id) const {
  auto it = std::lower_bound(nodes_.begin(), nodes_.end(), id,
                             [](const RosterNode& n, std::int32_t v) { return n.id < v; });
  return it != nodes_.end() && it->id == id ? &*it : nullptr;
}

std::vector<std::int32_t> Roster::agent_ids() const {
  std::vector<std::int32_t> ids;
  for (const RosterNode& n : nodes_)
    if (n.role == Role::kAgent) ids.push_back(n.id);
  return ids;
}

std::string Roster::yaml_line(const RosterNode& node) {
  return "  - {id: " + std::to_string(node.id) + ", role: " + role_key(node.role) +
         ", public_key: " + node.key.hex() + "}";
}

std::string Roster::yaml() const {
  std::string s = "nodes:\n";
  for (const RosterNode& n : nodes_) s += yaml_line(n) + "\n";
  return s;
}

void Roster::check_own_key(std::int32_t id, const PublicKey& key, const std::string& where) const {
  const RosterNode* n = find(id);
  if (n == nullptr) {
    throw InputError(where + ": node " + std::to_string(id) +
                     " is not in the fleet file's nodes section");
  }
  if (!(n->key == key)) {
    throw InputError(where + ": this private key is not the key of node " + std::to_string(id) +
                     " in the fleet file (another node's key, or an outdated entry)");
  }
}

}  // namespace aerie
