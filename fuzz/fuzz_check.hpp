// What a fuzz target uses besides its input: a check of an invariant that aborts (so both
// libFuzzer and the replay driver report the input), and the split of an input into the chunks
// a stream reader is fed.
#pragma once

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <vector>

// Aborts with `what` when `cond` is false: a property every input must keep.
#define AERIE_FUZZ_CHECK(cond, what)                                                          \
  do {                                                                                        \
    if (!(cond)) {                                                                            \
      std::fprintf(stderr, "fuzz check failed at %s:%d: %s (%s)\n", __FILE__, __LINE__, what, \
                   #cond);                                                                    \
      std::abort();                                                                           \
    }                                                                                         \
  } while (0)

namespace aerie::fuzz {

// The input after its first byte, cut into chunks of 1..(first byte % 64 + 1) bytes, lengths
// cycling through that range: a stream reader must give the same answer however its bytes come.
inline std::vector<std::span<const std::uint8_t>> chunks(std::span<const std::uint8_t> input) {
  std::vector<std::span<const std::uint8_t>> out;
  if (input.empty()) return out;
  const std::size_t longest = input[0] % 64 + 1;
  std::size_t at = 1, n = 1;
  while (at < input.size()) {
    const std::size_t take = std::min(n, input.size() - at);
    out.push_back(input.subspan(at, take));
    at += take;
    n = n % longest + 1;
  }
  return out;
}

}  // namespace aerie::fuzz

#include <string>
#include <string_view>

#include "protocol/input_error.hpp"

namespace aerie::fuzz {

// Runs `read` (a reader of outside input named `source`); an InputError is the answer to bad
// input and must name the source. Any other exception escapes: libFuzzer and the replay driver
// report it as a crash.
template <class F>
void expect_input_error_only(std::string_view source, F&& read) {
  try {
    read();
  } catch (const InputError& e) {
    AERIE_FUZZ_CHECK(std::string_view(e.what()).find(source) != std::string_view::npos,
                     "an input error names its input");
  }
}

inline std::string text_of(const std::uint8_t* data, std::size_t size) {
  return {reinterpret_cast<const char*>(data), size};
}

}  // namespace aerie::fuzz
