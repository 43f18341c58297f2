#include "cli/loopback_multicast.hpp"

#include <sched.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace aerie::cli {

namespace {

// The command's output (stdout and stderr) and whether it exited with 0.
bool run(const std::string& command, std::string& output) {
  FILE* p = ::popen((command + " 2>&1").c_str(), "r");
  if (p == nullptr) return false;
  std::array<char, 256> buf{};
  while (std::fgets(buf.data(), buf.size(), p) != nullptr) output += buf.data();
  return ::pclose(p) == 0;
}

}  // namespace

std::string keep_multicast_on_loopback() {
  std::string route;
  if (run("ip route get 239.255.76.67", route) && route.find(" dev lo ") != std::string::npos)
    return "";
  const std::string fix =
      "LCM multicast needs a route on loopback: run as root (a private network namespace), or "
      "sudo ip link set lo multicast on && sudo ip route add 224.0.0.0/4 dev lo";
  if (::geteuid() != 0) return fix;
  if (::unshare(CLONE_NEWNET) != 0)
    return std::string("cannot enter a private network namespace: ") + std::strerror(errno);
  std::string out;
  if (!run("ip link set lo up && ip link set lo multicast on && ip route add 224.0.0.0/4 dev lo",
           out))
    return "cannot route multicast on loopback in the private network namespace: " + out;
  return "";
}

}  // namespace aerie::cli
