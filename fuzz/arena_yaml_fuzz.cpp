// Aerie's arena YAML reader (coverage/arena.hpp), as a request body or a file gives it: bad text is
// an InputError naming the input, never another exception or a crash; an arena read has finite enu
// coordinates, rings of at least three and at most kMaxArenaVertices points.
#include <cmath>
#include <cstdint>

#include "coverage/arena.hpp"
#include "fuzz/fuzz_check.hpp"

namespace {

void check_ring(const aerie::coverage::Ring& ring) {
  AERIE_FUZZ_CHECK(ring.size() >= 3, "a ring has three points");
  AERIE_FUZZ_CHECK(ring.size() <= aerie::coverage::kMaxArenaVertices, "the readers' ring bound");
  for (const auto& p : ring)
    AERIE_FUZZ_CHECK(std::isfinite(p.x()) && std::isfinite(p.y()), "enu coordinates are finite");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = aerie::fuzz::text_of(data, size);
  aerie::fuzz::expect_input_error_only("fuzz-arena", [&] {
    const aerie::coverage::Arena a = aerie::coverage::parse_arena_yaml(text, "fuzz-arena");
    check_ring(a.boundary.outer);
    for (const auto& h : a.boundary.holes) check_ring(h);
    for (const auto& k : a.keepouts) check_ring(k.ring);
  });
  return 0;
}
