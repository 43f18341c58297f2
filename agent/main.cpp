// aerie-agent: the autonomy stack of one MAV.
#include <CLI/CLI.hpp>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/node_process.hpp"

int main(int argc, char** argv) {
  CLI::App app{"aerie-agent: the on-board autonomy stack of one MAV"};
  aerie::NodeProcessOptions options;
  int id = 1;
  app.add_option("--id", id, "agent id")
      ->check(CLI::Range(1, static_cast<int>(aerie_msgs::header_t::MAX_AGENT)));
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]");
  CLI11_PARSE(app, argc, argv);
  return aerie::run_node_process(options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) {
    return std::make_shared<aerie::HeartbeatNode>(bus, ex, id, aerie_msgs::heartbeat_t::ROLE_AGENT);
  });
}
