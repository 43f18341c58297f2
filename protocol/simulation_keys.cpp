#include "protocol/simulation_keys.hpp"

#include <array>

#include "aerie_msgs/header_t.hpp"

namespace aerie {

PrivateKey simulation_key(std::int32_t id) {
  std::array<std::uint8_t, 32> seed{};
  for (std::size_t i = 0; i < seed.size(); ++i)
    seed[i] = static_cast<std::uint8_t>(id * 31 + static_cast<int>(i) * 7 + 1);
  return PrivateKey::from_seed(seed);
}

Roster simulation_roster(const std::vector<std::int32_t>& agents) {
  using H = aerie_msgs::header_t;
  std::vector<RosterNode> nodes = {
      {H::GROUND_STATION, Role::kGroundStation, simulation_key(H::GROUND_STATION).public_key()},
      {H::OPERATOR, Role::kOperator, simulation_key(H::OPERATOR).public_key()},
      {H::SIMULATOR, Role::kSimulator, simulation_key(H::SIMULATOR).public_key()}};
  for (std::int32_t id : agents)
    nodes.push_back({id, Role::kAgent, simulation_key(id).public_key()});
  return Roster(std::move(nodes));
}

}  // namespace aerie
