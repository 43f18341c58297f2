#include "tests/security/attacker.hpp"

#include <dirent.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/roster.hpp"

namespace aerie::test::security {

std::optional<NodeKey> demo_node_key(const std::filesystem::path& demo_out, std::int32_t node) {
  // aerie demo writes one private key file per node into OUT/keys before the processes start.
  std::string name;
  if (node == aerie_msgs::header_t::GROUND_STATION) {
    name = "gs";
  } else if (node == aerie_msgs::header_t::OPERATOR) {
    name = "operator";
  } else if (node == aerie_msgs::header_t::SIMULATOR) {
    name = "sim";
  } else {
    name = "agent-" + std::to_string(node);
  }
  const std::filesystem::path file = demo_out / "keys" / (name + ".key");
  if (!std::filesystem::exists(file)) return std::nullopt;
  return NodeKey{node, PrivateKey::load(file)};
}

std::filesystem::path FleetKeys::key_file(std::int32_t node) const {
  return dir / ("node-" + std::to_string(node) + ".key");
}

std::filesystem::path FleetKeys::gs_key() const {
  return key_file(aerie_msgs::header_t::GROUND_STATION);
}

FleetKeys make_fleet_keys(const std::filesystem::path& dir, const std::vector<std::int32_t>& nodes,
                          const std::filesystem::path& fleet) {
  FleetKeys f;
  f.dir = dir;
  f.fleet = dir / "fleet.yaml";
  std::vector<RosterNode> roster;
  for (std::int32_t id : nodes) {
    PrivateKey key = PrivateKey::generate();
    key.save(f.key_file(id));
    Role role = Role::kAgent;
    if (id == aerie_msgs::header_t::GROUND_STATION) role = Role::kGroundStation;
    if (id == aerie_msgs::header_t::OPERATOR) role = Role::kOperator;
    if (id == aerie_msgs::header_t::SIMULATOR) role = Role::kSimulator;
    roster.push_back({id, role, key.public_key()});
    f.nodes.emplace(id, NodeKey{id, std::move(key)});
  }
  std::ifstream in(fleet);
  std::stringstream text;
  text << in.rdbuf() << "\n" << Roster(std::move(roster)).yaml();
  std::ofstream(f.fleet) << text.str();
  return f;
}

Attacker::Attacker(const std::string& url, bool sim_clock) : bus_(url), want_sim_(sim_clock) {
  bus_.attach(driver_);
}

void Attacker::follow_sim_clock(std::filesystem::path fleet_file) {
  fleet_file_ = std::move(fleet_file);
  try_follow();
}

void Attacker::try_follow() {
  if (!want_sim_ || sim_ || fleet_file_.empty() || !std::filesystem::exists(fleet_file_)) return;
  try {
    roster_ = Roster::load(fleet_file_);
  } catch (const std::exception&) {
    return;  // still being written: the next round reads it
  }
  sim_.emplace(driver_, bus_, *roster_);
}

Time Attacker::now() const { return sim_ ? sim_->now() : driver_.now(); }

bool Attacker::clock_synced() const { return !want_sim_ || (sim_ && sim_->synced()); }

void Attacker::run_for(std::chrono::milliseconds wall) {
  try_follow();
  driver_.run_for(wall);
}

bool Attacker::run_until(const std::function<bool()>& done, std::chrono::milliseconds wall) {
  const auto deadline = std::chrono::steady_clock::now() + wall;
  while (!done() && std::chrono::steady_clock::now() < deadline) {
    try_follow();
    driver_.run_for(std::chrono::milliseconds(20));
  }
  return done();
}

void Attacker::send_raw(std::string_view channel, std::span<const std::uint8_t> bytes) {
  bus_.publish(channel, bytes);
}

std::optional<long> rss_kib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return std::nullopt;
}

std::vector<pid_t> children_named(pid_t parent, const std::string& name) {
  std::vector<pid_t> out;
  DIR* proc = ::opendir("/proc");
  if (proc == nullptr) return out;
  while (const dirent* e = ::readdir(proc)) {
    const std::string pid = e->d_name;
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    // /proc/PID/stat: "PID (comm) STATE PPID ..."; comm may hold spaces, so split at the last ')'.
    std::ifstream in("/proc/" + pid + "/stat");
    std::string stat((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto open = stat.find('('), close = stat.rfind(')');
    if (open == std::string::npos || close == std::string::npos) continue;
    const std::string comm = stat.substr(open + 1, close - open - 1);
    std::istringstream rest(stat.substr(close + 1));
    std::string state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent && comm == name) out.push_back(static_cast<pid_t>(std::stol(pid)));
  }
  ::closedir(proc);
  return out;
}

}  // namespace aerie::test::security
