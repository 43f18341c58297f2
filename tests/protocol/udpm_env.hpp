// Test environment for LCM over UDP multicast: an isolated network namespace with a multicast
// route on its loopback, and child processes that inherit it.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace aerie::test {

// Moves the calling process into a new network namespace with lo up and 224.0.0.0/4 routed on
// it (needs root). Without root, checks that the existing multicast route goes through lo.
// Returns an empty string when udpm can be used, else why not (for GTEST_SKIP).
std::string prepare_udpm();

// Why udpm tests skip; empty when they can run. Set by prepare_udpm().
const std::string& udpm_skip_reason();

// A udpm URL that stays on this host (ttl=0), on `port`.
std::string udpm_url(int port);

// A child process started with execv; killed (SIGKILL) if still running when destroyed.
class Child {
 public:
  explicit Child(const std::vector<std::string>& argv);
  ~Child();
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;

  // Exit status if it ended within `timeout`, nullopt otherwise.
  std::optional<int> wait(std::chrono::milliseconds timeout);
  void signal(int signo);
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  bool reaped_ = false;
};

}  // namespace aerie::test
