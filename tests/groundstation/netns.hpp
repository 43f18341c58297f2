// Network isolation of the relay tests: as root, the test process moves itself into a network
// namespace of its own with only lo up, so the relay's UDP broadcast (to 127.255.255.255 on lo)
// and every server the tests start stay inside it. Not as root, the UDP link is pointed at
// 127.0.0.1 instead and the broadcast test skips.
#pragma once

#include <string>

namespace aerie::test {

// Unshares the network namespace and brings lo up; returns why not (empty on success). A gtest
// environment in netns.cpp calls it before the first test.
std::string isolate_network();

// Where the relay's UDP link sends in tests: 127.255.255.255 inside the private namespace,
// 127.0.0.1 otherwise.
const std::string& udp_link_address();

// Empty when broadcast can be tested, else why not (for GTEST_SKIP).
const std::string& broadcast_skip_reason();

}  // namespace aerie::test
