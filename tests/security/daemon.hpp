// The programs of the fleet as the security tests run them on their own: a daemon (aerie-gs,
// aerie-agent, aerie-sim) left running while a test attacks it, and a program run to its end
// with a time limit (a refusal must come quickly, not after memory ran out).
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "protocol/child_process.hpp"

namespace aerie::test::security {

// The text of a file ("" when missing).
std::string slurp(const std::filesystem::path& file);

// A program of build/bin/ (or an absolute path) started with `args`, standard output and error
// to `log`.
class Daemon {
 public:
  Daemon(const std::string& program, const std::vector<std::string>& args,
         std::filesystem::path log);
  ChildProcess& process() { return *process_; }
  std::string log() const { return slurp(log_); }

 private:
  std::filesystem::path log_;
  std::unique_ptr<ChildProcess> process_;
};

struct ProgramRun {
  std::optional<ExitStatus> status;  // nullopt: still running at the limit (then killed)
  std::string output;                // standard output and error
};

// Runs build/bin/`program` with `args` to its end, or kills it after `limit`. Its address space
// is capped at 3 GiB (ulimit -v), so a program that reads an endless input fails there instead
// of taking the machine's memory.
ProgramRun run_program(const std::string& program, const std::vector<std::string>& args,
                       const std::filesystem::path& scratch_dir,
                       std::chrono::milliseconds limit = std::chrono::seconds(20));

}  // namespace aerie::test::security
