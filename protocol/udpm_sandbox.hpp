// LCM over UDP multicast kept on this host, for tests and benchmarks (never linked into a
// daemon): an isolated network namespace with a multicast route on its loopback, which child
// processes started afterwards inherit, and udpm URLs that stay on the host.
#pragma once

#include <string>

namespace aerie::test {

// Moves the calling process into a new network namespace with lo up and 224.0.0.0/4 routed on
// it (needs root). Without root, checks that the existing multicast route goes through lo.
// Either way, a message published on udpm_url(7600) must come back within 1 s.
// Returns an empty string when udpm can be used, else why not (for GTEST_SKIP or a benchmark's
// "not measured" line).
std::string prepare_udpm();

// Why udpm tests skip; empty when they can run. Set by prepare_udpm().
const std::string& udpm_skip_reason();

// A udpm URL that stays on this host (ttl=0), on `port`.
std::string udpm_url(int port);

}  // namespace aerie::test
