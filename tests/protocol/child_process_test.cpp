#include "protocol/child_process.hpp"

#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <thread>

namespace aerie {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

ChildOptions shell(const std::string& script) {
  ChildOptions o;
  o.argv = {"/bin/sh", "-c", script};
  return o;
}

TEST(ChildProcessTest, ExitCodeAndCpuTime) {
  ChildProcess c(shell("exit 3"));
  const ExitStatus s = c.wait();
  EXPECT_TRUE(s.exited());
  EXPECT_EQ(s.code, 3);
  EXPECT_EQ(s.shell_code(), 3);
  EXPECT_FALSE(c.running());
  EXPECT_GE(c.cpu_seconds(), 0.0);
}

TEST(ChildProcessTest, EnvironmentAndLogFile) {
  const fs::path log = fs::temp_directory_path() / ("child_log_" + std::to_string(::getpid()));
  ChildOptions o = shell("echo \"$AERIE_CHILD_TEST\"; echo to-stderr >&2");
  o.env = {{"AERIE_CHILD_TEST", "hello"}};
  o.log = log;
  ASSERT_EQ(ChildProcess(o).wait().code, 0);
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "hello\nto-stderr\n");
  fs::remove(log);
}

TEST(ChildProcessTest, WaitForTimesOut) {
  ChildProcess c(shell("exec sleep 5"));
  EXPECT_FALSE(c.wait_for(50ms).has_value());
  EXPECT_TRUE(c.running());
  const ExitStatus s = c.kill();
  EXPECT_EQ(s.signal, SIGKILL);
  EXPECT_EQ(s.shell_code(), 128 + SIGKILL);
}

TEST(ChildProcessTest, TerminateIsSigtermFirst) {
  ChildProcess c(shell("trap 'exit 7' TERM; while :; do sleep 0.02; done"));
  std::this_thread::sleep_for(100ms);  // let the shell install its trap
  const ExitStatus s = c.terminate(5s);
  EXPECT_EQ(s.code, 7);
}

TEST(ChildProcessTest, TerminateKillsAfterTheGrace) {
  ChildProcess c(shell("trap '' TERM; while :; do sleep 0.02; done"));
  std::this_thread::sleep_for(100ms);
  const auto t0 = std::chrono::steady_clock::now();
  const ExitStatus s = c.terminate(200ms);
  EXPECT_EQ(s.signal, SIGKILL);
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 200ms);
}

TEST(ChildProcessTest, AMissingProgramThrowsNamingIt) {
  try {
    ChildProcess c({"/no/such/aerie-program"});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/aerie-program"), std::string::npos) << e.what();
  }
}

TEST(ChildProcessTest, TheChildDiesWithItsParent) {
  // This test process adopts orphans, so the grandchild comes back here when its parent ends.
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t parent = ::fork();
  ASSERT_GE(parent, 0);
  if (parent == 0) {
    ::close(pipe_fds[0]);
    try {
      auto* c = new ChildProcess(shell("exec sleep 30"));  // never destroyed: the parent "crashes"
      const pid_t pid = c->pid();
      [[maybe_unused]] const ssize_t n = ::write(pipe_fds[1], &pid, sizeof pid);
    } catch (...) {
    }
    ::_exit(0);
  }
  ::close(pipe_fds[1]);
  pid_t grandchild = -1;
  ASSERT_EQ(::read(pipe_fds[0], &grandchild, sizeof grandchild),
            static_cast<ssize_t>(sizeof grandchild));
  ::close(pipe_fds[0]);
  ASSERT_EQ(::waitpid(parent, nullptr, 0), parent);
  int st = 0;
  pid_t r = 0;
  for (int i = 0; i < 500 && r == 0; ++i) {
    r = ::waitpid(grandchild, &st, WNOHANG);
    if (r == 0) std::this_thread::sleep_for(10ms);
  }
  ::prctl(PR_SET_CHILD_SUBREAPER, 0);
  ASSERT_EQ(r, grandchild) << "the child outlived its parent by 5 s";
  EXPECT_TRUE(WIFSIGNALED(st));
  EXPECT_EQ(WTERMSIG(st), SIGKILL);
}

}  // namespace
}  // namespace aerie
