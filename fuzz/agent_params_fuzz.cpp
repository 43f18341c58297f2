// aerie-agent's parameter file (`--params FILE`, agent/agent_params.hpp) over the defaults: bad
// text is a ConfigError naming the input, never another exception or a crash.
#include <cstdint>

#include "agent/agent_params.hpp"
#include "fuzz/fuzz_check.hpp"
#include "protocol/config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = aerie::fuzz::text_of(data, size);
  aerie::fuzz::expect_input_error_only("fuzz-params", [&] {
    aerie::AgentConfig config;
    aerie::agent_params().apply(aerie::Config::parse(text, "fuzz-params"), config);
  });
  return 0;
}
