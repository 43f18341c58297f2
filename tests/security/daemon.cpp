#include "tests/security/daemon.hpp"

#include <fstream>
#include <sstream>

namespace aerie::test::security {

std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

Daemon::Daemon(const std::string& program, const std::vector<std::string>& args,
               std::filesystem::path log)
    : log_(std::move(log)) {
  ChildOptions o;
  o.argv = {program.front() == '/' ? program : std::string(AERIE_BIN_DIR) + "/" + program};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  o.log = log_;
  process_ = std::make_unique<ChildProcess>(std::move(o));
}

ProgramRun run_program(const std::string& program, const std::vector<std::string>& args,
                       const std::filesystem::path& scratch_dir, std::chrono::milliseconds limit) {
  const std::filesystem::path log = scratch_dir / (program + ".out");
  std::vector<std::string> sh = {"-c", "ulimit -v 3145728 && exec \"$0\" \"$@\"",
                                 std::string(AERIE_BIN_DIR) + "/" + program};
  sh.insert(sh.end(), args.begin(), args.end());
  Daemon d("/bin/sh", sh, log);
  ProgramRun r;
  r.status = d.process().wait_for(limit);
  if (!r.status) d.process().kill();
  r.output = d.log();
  return r;
}

}  // namespace aerie::test::security
