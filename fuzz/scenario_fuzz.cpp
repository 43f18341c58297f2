// The simulator's scenario file (sim/scenario.hpp: world, MAVs, objects, wind, sensors, camera,
// platform): bad text is a ConfigError naming the input, never another exception or a crash.
#include <cstdint>

#include "fuzz/fuzz_check.hpp"
#include "protocol/config.hpp"
#include "sim/scenario.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = aerie::fuzz::text_of(data, size);
  aerie::fuzz::expect_input_error_only("fuzz-scenario", [&] {
    (void)aerie::sim::Scenario::from_config(aerie::Config::parse(text, "fuzz-scenario"));
  });
  return 0;
}
