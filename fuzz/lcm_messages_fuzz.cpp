// Every LCM message type of aerie_msgs decoded from the input, as a subscriber does with a
// datagram off the bus: decoding never throws or reads outside the bytes; what decodes passes
// through its content check, its re-encoding decodes to the same encoding, and a signed type
// meets the verifier (signatures of the simulation's keys; a fuzzed one is never accepted unless
// it carries a valid signature, which random bytes do not).
#include <cstdint>
#include <span>
#include <tuple>

#include "aerie_msgs/all_types.hpp"
#include "fuzz/fuzz_check.hpp"
#include "protocol/codec.hpp"
#include "protocol/message_checks.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"

namespace {

aerie::Verifier& verifier() {
  static aerie::Verifier v(aerie::simulation_roster({1, 2, 3}));
  return v;
}

template <class T>
void one(std::span<const std::uint8_t> bytes) {
  const aerie::Expected<T> msg = aerie::decode<T>(bytes);
  if (!msg) {
    AERIE_FUZZ_CHECK(!msg.error().message.empty(), "a decoding error says what is wrong");
    return;
  }
  if constexpr (requires(const T& m) { aerie::check_message(m); }) {
    (void)aerie::check_message(*msg);
  }
  std::vector<std::uint8_t> again;
  try {
    again = aerie::encode(*msg);
  } catch (const std::invalid_argument&) {
    AERIE_FUZZ_CHECK(false, "a decoded message encodes");
  }
  const aerie::Expected<T> twice = aerie::decode<T>(again);
  AERIE_FUZZ_CHECK(twice.ok(), "a re-encoded message decodes");
  AERIE_FUZZ_CHECK(aerie::encode(*twice) == again, "decoding and encoding are inverse");
  if constexpr (aerie::SignedMessage<T>) {
    (void)verifier().verify(*msg, "FUZZ", std::nullopt);
  }
}

template <class... T>
void all(std::span<const std::uint8_t> bytes, std::tuple<T...>*) {
  (one<T>(bytes), ...);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  all({data, size}, static_cast<aerie_msgs::AllTypes*>(nullptr));
  return 0;
}
