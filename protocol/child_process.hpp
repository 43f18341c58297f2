// A child process: started with its arguments, extra environment and a log file, tied to its
// parent's life, stopped politely (SIGTERM) and then firmly (SIGKILL), waited for with a time-out.
//
// Why not Boost.Process: Debian 12's Boost 1.74 has only its v1 API (v2 came with 1.80), whose
// terminate() is SIGKILL alone, which has no parent-death signal and no resource usage, and
// whose wait_for() is deprecated; what the launchers here need is ~150 lines over POSIX.
#pragma once

#include <sys/types.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace aerie {

struct ChildOptions {
  // argv[0] is the program's path (no PATH search). @pre not empty.
  std::vector<std::string> argv;
  // Added to (or replacing in) the parent's environment.
  std::vector<std::pair<std::string, std::string>> env;
  // Standard output and error go to this file (created or truncated); empty: the parent's.
  std::filesystem::path log;
  // Sent to the child when the thread that started it ends (Linux PR_SET_PDEATHSIG), so a
  // parent that crashes leaves no orphans; 0: none.
  int parent_death_signal = SIGKILL;
};

// How a child ended: its exit code, or the signal that ended it.
struct ExitStatus {
  int code = -1;   // exit code when it exited, -1 when a signal ended it
  int signal = 0;  // the signal that ended it, 0 when it exited
  bool exited() const { return signal == 0; }
  // The shell's convention: the exit code, or 128 + the signal.
  int shell_code() const { return signal != 0 ? 128 + signal : code; }
  // Compares the shell code: `status == 0` exited with 0, `status == 128 + SIGKILL` was killed.
  friend bool operator==(const ExitStatus& s, int shell_code) {
    return s.shell_code() == shell_code;
  }
  friend std::ostream& operator<<(std::ostream& out, const ExitStatus& s) {
    return s.exited() ? out << "exit code " << s.code : out << "signal " << s.signal;
  }
};

class ChildProcess {
 public:
  // Forks and execs. @throws std::runtime_error naming the program when the log file cannot be
  // written, or the program cannot be run (exec's reason, e.g. "No such file or directory").
  explicit ChildProcess(ChildOptions options);
  // The same with the parent's environment and output.
  explicit ChildProcess(std::vector<std::string> argv);
  // terminate() with a 5 s grace if it is still running.
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  const std::string& program() const { return program_; }

  // Whether it is still running (reaps it if it ended).
  bool running();
  // Its status once it ended within `timeout` (zero: just look), nullopt while it runs.
  std::optional<ExitStatus> wait_for(std::chrono::milliseconds timeout);
  // Blocks until it ends.
  ExitStatus wait();
  // Sends `signo` while it runs.
  void signal(int signo);
  // SIGTERM, then SIGKILL if it has not ended after `grace`; returns how it ended.
  ExitStatus terminate(std::chrono::milliseconds grace = std::chrono::seconds(5));
  // SIGKILL at once (as a crash would end it); returns how it ended.
  ExitStatus kill();

  // Once it ended: how, and its user + system CPU time [s].
  const std::optional<ExitStatus>& status() const { return status_; }
  double cpu_seconds() const { return cpu_s_; }

 private:
  bool reap(bool block);

  std::string program_;
  pid_t pid_ = -1;
  int pidfd_ = -1;  // readable when the child ends (Linux pidfd); -1 where unavailable
  std::optional<ExitStatus> status_;
  double cpu_s_ = 0;
};

}  // namespace aerie
