#include "protocol/child_process.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/prctl.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <map>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace aerie {

namespace {

std::vector<std::string> environment(const std::vector<std::pair<std::string, std::string>>& add) {
  std::map<std::string, std::string> env;
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string kv(*e);
    const auto eq = kv.find('=');
    if (eq != std::string::npos) env[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  for (const auto& [k, v] : add) env[k] = v;
  std::vector<std::string> out;
  for (const auto& [k, v] : env) out.push_back(k + "=" + v);
  return out;
}

ChildOptions with_argv(std::vector<std::string> argv) {
  ChildOptions o;
  o.argv = std::move(argv);
  return o;
}

std::vector<char*> pointers(std::vector<std::string>& strings) {
  std::vector<char*> p;
  for (std::string& s : strings) p.push_back(s.data());
  p.push_back(nullptr);
  return p;
}

}  // namespace

ChildProcess::ChildProcess(ChildOptions o) {
  if (o.argv.empty()) throw std::invalid_argument("ChildProcess: no program given");
  program_ = o.argv[0];
  // Everything the child needs is prepared before fork(): between fork and exec only
  // async-signal-safe calls are allowed (the parent may have threads).
  std::vector<std::string> env = environment(o.env);
  std::vector<char*> argv = pointers(o.argv);
  std::vector<char*> envp = pointers(env);
  int log = -1;
  if (!o.log.empty()) {
    log = ::open(o.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (log < 0) {
      throw std::runtime_error("cannot start " + program_ + ": cannot write " + o.log.string() +
                               ": " + std::strerror(errno));
    }
  }
  // exec's failure comes back through this pipe; a successful exec closes it (O_CLOEXEC).
  int report[2];
  if (::pipe2(report, O_CLOEXEC) != 0) {
    if (log >= 0) ::close(log);
    throw std::runtime_error("cannot start " + program_ + ": " + std::strerror(errno));
  }
  const pid_t parent = ::getpid();
  pid_ = ::fork();
  if (pid_ < 0) {
    const int err = errno;
    if (log >= 0) ::close(log);
    ::close(report[0]);
    ::close(report[1]);
    throw std::runtime_error("cannot start " + program_ + ": " + std::strerror(err));
  }
  if (pid_ == 0) {
    if (o.parent_death_signal != 0) {
      ::prctl(PR_SET_PDEATHSIG, o.parent_death_signal);
      if (::getppid() != parent) ::_exit(127);  // the parent ended before prctl took effect
    }
    if (log >= 0) {
      ::dup2(log, STDOUT_FILENO);
      ::dup2(log, STDERR_FILENO);
    }
    ::execve(argv[0], argv.data(), envp.data());
    const int err = errno;
    [[maybe_unused]] const ssize_t n = ::write(report[1], &err, sizeof err);
    ::_exit(127);
  }
  if (log >= 0) ::close(log);
  ::close(report[1]);
  int err = 0;
  ssize_t n;
  do {
    n = ::read(report[0], &err, sizeof err);
  } while (n < 0 && errno == EINTR);
  ::close(report[0]);
  if (n == static_cast<ssize_t>(sizeof err)) {
    reap(true);
    throw std::runtime_error("cannot run " + program_ + ": " + std::strerror(err));
  }
  pidfd_ = static_cast<int>(::syscall(SYS_pidfd_open, pid_, 0));
}

ChildProcess::ChildProcess(std::vector<std::string> argv)
    : ChildProcess(with_argv(std::move(argv))) {}

ChildProcess::~ChildProcess() {
  terminate();
  if (pidfd_ >= 0) ::close(pidfd_);
}

bool ChildProcess::reap(bool block) {
  if (status_) return true;
  int st = 0;
  rusage ru{};
  pid_t r;
  do {
    r = ::wait4(pid_, &st, block ? 0 : WNOHANG, &ru);
  } while (r < 0 && errno == EINTR);
  if (r != pid_) return false;
  status_ = WIFEXITED(st) ? ExitStatus{WEXITSTATUS(st), 0} : ExitStatus{-1, WTERMSIG(st)};
  cpu_s_ = static_cast<double>(ru.ru_utime.tv_sec + ru.ru_stime.tv_sec) +
           static_cast<double>(ru.ru_utime.tv_usec + ru.ru_stime.tv_usec) * 1e-6;
  return true;
}

bool ChildProcess::running() { return !reap(false); }

std::optional<ExitStatus> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!reap(false)) {
    // Rounded up: the wait is never shorter than asked.
    const auto left =
        std::chrono::ceil<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left <= std::chrono::milliseconds::zero()) return std::nullopt;
    if (pidfd_ >= 0) {
      pollfd p{pidfd_, POLLIN, 0};
      ::poll(&p, 1, static_cast<int>(std::min<std::chrono::milliseconds::rep>(left.count(), 1000)));
    } else {
      // No pidfd (Linux before 5.3): look again shortly.
      std::this_thread::sleep_for(std::min(left, std::chrono::milliseconds(5)));
    }
  }
  return status_;
}

ExitStatus ChildProcess::wait() {
  reap(true);
  return *status_;
}

void ChildProcess::signal(int signo) {
  if (running()) ::kill(pid_, signo);
}

ExitStatus ChildProcess::terminate(std::chrono::milliseconds grace) {
  if (!running()) return *status_;
  ::kill(pid_, SIGTERM);
  if (auto s = wait_for(grace)) return *s;
  return kill();
}

ExitStatus ChildProcess::kill() {
  if (running()) ::kill(pid_, SIGKILL);
  return wait();
}

}  // namespace aerie
