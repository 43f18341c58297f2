// Test environment for LCM over UDP multicast: an isolated network namespace with a multicast
// route on its loopback. Child processes (aerie::ChildProcess, protocol/child_process.hpp)
// inherit it.
#pragma once

#include <string>

namespace aerie::test {

// Moves the calling process into a new network namespace with lo up and 224.0.0.0/4 routed on
// it (needs root). Without root, checks that the existing multicast route goes through lo.
// Returns an empty string when udpm can be used, else why not (for GTEST_SKIP).
std::string prepare_udpm();

// Why udpm tests skip; empty when they can run. Set by prepare_udpm().
const std::string& udpm_skip_reason();

// A udpm URL that stays on this host (ttl=0), on `port`.
std::string udpm_url(int port);

}  // namespace aerie::test
