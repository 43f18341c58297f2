#include "tests/protocol/udpm_env.hpp"

#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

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

Child::Child(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    execv(args[0], args.data());
    std::perror(args[0]);
    _exit(127);
  }
}

Child::~Child() {
  if (!reaped_ && pid_ > 0) {
    kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
  }
}

std::optional<int> Child::wait(std::chrono::milliseconds timeout) {
  if (reaped_) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    int status = 0;
    const pid_t r = waitpid(pid_, &status, WNOHANG);
    if (r == pid_) {
      reaped_ = true;
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    }
    if (std::chrono::steady_clock::now() > deadline) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

void Child::signal(int signo) {
  if (!reaped_) kill(pid_, signo);
}

}  // namespace aerie::test
