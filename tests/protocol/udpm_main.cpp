// main() of the udpm tests: isolates the process (and the children it starts) in a network
// namespace of its own before any test runs. Listing tests needs no network.
#include <gtest/gtest.h>

#include <cstring>

#include "protocol/udpm_sandbox.hpp"

int main(int argc, char** argv) {
  bool listing = false;
  for (int i = 1; i < argc; ++i) listing |= std::strcmp(argv[i], "--gtest_list_tests") == 0;
  ::testing::InitGoogleTest(&argc, argv);
  if (!listing) {
    const std::string why = aerie::test::prepare_udpm();
    if (!why.empty()) std::fprintf(stderr, "udpm tests will skip: %s\n", why.c_str());
  }
  return RUN_ALL_TESTS();
}
