// Child processes of the udpm tests; they inherit the network namespace that prepare_udpm()
// (protocol/udpm_sandbox.hpp) set up.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <optional>
#include <string>
#include <vector>

namespace aerie::test {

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
