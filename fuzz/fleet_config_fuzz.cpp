// The ground station's fleet file (groundstation/fleet_config.hpp: agents, altitudes, camera,
// points, the nodes' keys): bad text is a ConfigError naming the input, never another exception
// or a crash; a fleet read has agents with distinct ids.
#include <cstdint>
#include <set>

#include "fuzz/fuzz_check.hpp"
#include "groundstation/fleet_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = aerie::fuzz::text_of(data, size);
  aerie::fuzz::expect_input_error_only("fuzz-fleet", [&] {
    const aerie::FleetConfig fleet = aerie::parse_fleet(text, "fuzz-fleet");
    AERIE_FUZZ_CHECK(!fleet.agents.empty(), "a fleet has agents");
    std::set<int> ids;
    for (const auto& a : fleet.agents) ids.insert(a.id);
    AERIE_FUZZ_CHECK(ids.size() == fleet.agents.size(), "agent ids are distinct");
  });
  return 0;
}
