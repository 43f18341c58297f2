// What an NTRIP caster answers the relay's client (groundstation/ntrip_protocol.hpp), in chunks
// of any size as TCP delivers them: ICY, SOURCETABLE or HTTP/1.1 heads, sized, chunked or
// streamed bodies. Bad bytes are a std::runtime_error (documented), never another exception or a
// crash; chunking changes neither the head, nor the body, nor whether the answer is refused; a
// sourcetable body is parsed (std::invalid_argument for a bad STR line) as
// `aerie rtk sourcetable` does.
#include <cstdint>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "fuzz/fuzz_check.hpp"
#include "groundstation/ntrip_protocol.hpp"
#include "groundstation/ntrip_sourcetable.hpp"

namespace {

struct Outcome {
  std::optional<aerie::ntrip::AnswerHead::Form> form;
  int status = 0;
  bool chunked = false, done = false, refused = false;
  std::string body;
  bool operator==(const Outcome&) const = default;
};

Outcome read(const std::vector<std::span<const std::uint8_t>>& pieces) {
  Outcome o;
  aerie::ntrip::AnswerReader reader([&](std::span<const std::uint8_t> b) {
    AERIE_FUZZ_CHECK(reader.head().has_value(), "the body comes after the head");
    o.body.append(reinterpret_cast<const char*>(b.data()), b.size());
  });
  try {
    for (const auto& p : pieces) reader.feed(p);
    reader.finish();
  } catch (const std::runtime_error& e) {
    AERIE_FUZZ_CHECK(e.what()[0] != '\0', "a refused answer says why");
    o.refused = true;
  }
  if (const auto& h = reader.head()) {
    o.form = h->form;
    o.status = h->status;
    o.chunked = h->chunked;
  }
  o.done = reader.done();
  return o;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> input(data, size);
  if (input.empty()) return 0;
  const Outcome chunked = read(aerie::fuzz::chunks(input));
  const Outcome whole = read({input.subspan(1)});
  AERIE_FUZZ_CHECK(chunked.refused == whole.refused, "refusing does not depend on the chunks");
  if (!whole.refused)
    AERIE_FUZZ_CHECK(chunked == whole, "the answer read does not depend on the chunks");
  if (!whole.refused && whole.form) {
    try {
      (void)aerie::ntrip::parse_sourcetable(whole.body);
    } catch (const std::invalid_argument& e) {
      AERIE_FUZZ_CHECK(e.what()[0] != '\0', "a bad sourcetable says why");
    }
  }
  return 0;
}
