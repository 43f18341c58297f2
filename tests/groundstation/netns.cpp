#include "tests/groundstation/netns.hpp"

#include <sched.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

namespace aerie::test {
namespace {

std::string g_address = "127.0.0.1";
std::string g_skip = "isolate_network() was not called";

}  // namespace

std::string isolate_network() {
  if (geteuid() != 0) {
    g_skip = "not root: cannot make a private network namespace, so no broadcast is sent";
    return g_skip;
  }
  if (unshare(CLONE_NEWNET) != 0) {
    g_skip = "unshare(CLONE_NEWNET) failed, so no broadcast is sent";
    return g_skip;
  }
  if (std::system("ip link set lo up") != 0) {
    g_skip = "'ip link set lo up' failed in the private network namespace";
    return g_skip;
  }
  g_address = "127.255.255.255";
  g_skip.clear();
  return g_skip;
}

// Runs before the first test (not when tests are only listed).
class IsolatedNetwork : public ::testing::Environment {
 public:
  void SetUp() override {
    const std::string why = isolate_network();
    if (!why.empty()) std::fprintf(stderr, "relay tests: %s\n", why.c_str());
  }
};
[[maybe_unused]] const auto* const g_env = ::testing::AddGlobalTestEnvironment(new IsolatedNetwork);

const std::string& udp_link_address() { return g_address; }
const std::string& broadcast_skip_reason() { return g_skip; }

}  // namespace aerie::test
