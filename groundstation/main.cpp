// aerie-gs: the ground station daemon.
#include <CLI/CLI.hpp>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/node_process.hpp"
#include "protocol/signing.hpp"
#include "semaphore/lease_server.hpp"

namespace {

// The nodes of one ground station process, in construction order.
struct GroundStation {
  GroundStation(aerie::Bus& bus, aerie::Executor& ex)
      : heartbeat(bus, ex, aerie_msgs::header_t::GROUND_STATION,
                  aerie_msgs::heartbeat_t::ROLE_GROUND_STATION) {}
  aerie::HeartbeatNode heartbeat;
  std::optional<aerie::Signer> signer;
  std::optional<aerie::Verifier> verifier;
  std::optional<aerie::LeaseServer> semaphore;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aerie-gs: the ground station daemon (missions, fleet status, semaphore, RTK relay)"};
  aerie::NodeProcessOptions options;
  std::filesystem::path key_file;
  aerie::LeaseServerOptions semaphore;
  double lease_s = aerie::to_seconds(semaphore.lease);
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]");
  app.add_option("--keys", key_file,
                 "signing key file (aerie keygen); the ground station signs with key 1000 if the "
                 "file has it, else with its first key");
  app.add_option("--semaphore-db", semaphore.database,
                 "SQLite file of the drop-box semaphore; runs the semaphore server (needs --keys)");
  app.add_option("--lease", lease_s, "drop-box lease lifetime [s]")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  semaphore.lease = aerie::from_seconds(lease_s);
  return aerie::run_node_process(options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) {
    auto gs = std::make_shared<GroundStation>(bus, ex);
    if (!semaphore.database.empty()) {
      if (key_file.empty()) throw std::runtime_error("--semaphore-db needs --keys");
      std::vector<aerie::SigningKey> keys = aerie::load_keys(key_file);
      auto own = std::find_if(keys.begin(), keys.end(), [](const aerie::SigningKey& k) {
        return k.id == aerie_msgs::header_t::GROUND_STATION;
      });
      gs->signer.emplace(own != keys.end() ? *own : keys.front());
      gs->verifier.emplace(std::move(keys));
      gs->semaphore.emplace(bus, ex, *gs->signer, *gs->verifier, semaphore);
    }
    return gs;
  });
}
