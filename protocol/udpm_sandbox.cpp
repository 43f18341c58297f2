#include "protocol/udpm_sandbox.hpp"

#include <sched.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <stdexcept>

#include "protocol/lcm_bus.hpp"

namespace aerie::test {
namespace {

std::string g_skip = "prepare_udpm() was not called";

std::string run(const std::string& cmd) {
  std::string out;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  if (p == nullptr) return out;
  std::array<char, 256> buf{};
  while (fgets(buf.data(), buf.size(), p) != nullptr) out += buf.data();
  pclose(p);
  return out;
}

bool self_test(std::string& why) {
  try {
    LcmBus bus(udpm_url(7600));
    int got = 0;
    auto sub = bus.subscribe("AERIE_SELFTEST", [&](const BusMessage&) { ++got; });
    const std::uint8_t b = 1;
    bus.publish("AERIE_SELFTEST", std::span(&b, 1));
    bus.handle(std::chrono::milliseconds(1000));
    if (got == 0) why = "a multicast message sent on lo did not come back within 1 s";
    return got > 0;
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
}

}  // namespace

std::string prepare_udpm() {
  const std::string fix =
      " (as root the test isolates itself in a network namespace; otherwise run: "
      "ip link set lo multicast on; ip route add 224.0.0.0/4 dev lo)";
  if (geteuid() == 0 && unshare(CLONE_NEWNET) == 0) {
    const std::string out =
        run("ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo");
    if (!out.empty()) {
      g_skip = "cannot set up multicast on lo in a private network namespace: " + out;
      return g_skip;
    }
  } else {
    const std::string route = run("ip route get 239.255.76.67");
    if (route.find(" dev lo") == std::string::npos) {
      g_skip = "multicast is not routed through lo here" + fix;
      return g_skip;
    }
  }
  std::string why;
  g_skip = self_test(why) ? "" : "LCM udpm self-test failed: " + why + fix;
  return g_skip;
}

const std::string& udpm_skip_reason() { return g_skip; }

std::string udpm_url(int port) { return "udpm://239.255.76.67:" + std::to_string(port) + "?ttl=0"; }

}  // namespace aerie::test
