#include "tests/security/demo_run.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "tests/security/attacker.hpp"

namespace aerie::test::security {

DemoRun::DemoRun(DemoRunOptions options) : options_(std::move(options)) {
  std::filesystem::remove_all(options_.out);
  std::filesystem::create_directories(options_.out);
  ChildOptions c;
  c.argv = {AERIE_BIN_DIR "/aerie",
            "demo",
            "--agents",
            std::to_string(options_.agents),
            "--rate",
            fmt::format("{}", options_.rate),
            "--duration",
            fmt::format("{}", options_.duration_s),
            "--passes",
            std::to_string(options_.passes),
            "--bus",
            options_.bus_url,
            "--out",
            options_.out.string()};
  if (!options_.pickup) c.argv.push_back("--no-pickup");
  c.log = options_.out / "demo.log";
  demo_ = std::make_unique<ChildProcess>(std::move(c));
}

DemoRun::~DemoRun() {
  if (demo_->running()) demo_->terminate();
}

std::vector<pid_t> DemoRun::agent_pids() const {
  return children_named(demo_->pid(), "aerie-agent");
}

bool DemoRun::started() const { return static_cast<int>(agent_pids().size()) == options_.agents; }

std::optional<ExitStatus> DemoRun::wait(std::chrono::milliseconds timeout) {
  return demo_->wait_for(timeout);
}

nlohmann::json DemoRun::summary() const {
  std::ifstream in(options_.out / "summary.json");
  if (!in) throw std::runtime_error("no summary.json in " + options_.out.string());
  return nlohmann::json::parse(in);
}

std::string DemoRun::file(const std::string& name) const {
  std::ifstream in(options_.out / name);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace aerie::test::security
