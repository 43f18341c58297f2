// aerie-gs: the ground station daemon.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "groundstation/rtcm_relay.hpp"
#include "protocol/heartbeat.hpp"
#include "protocol/node_process.hpp"

namespace {

struct GroundStation {
  std::unique_ptr<aerie::HeartbeatNode> heartbeat;
  std::unique_ptr<aerie::RtcmRelay> rtcm;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aerie-gs: the ground station daemon (missions, fleet status, semaphore, RTK relay)"};
  aerie::NodeProcessOptions options;
  app.add_option("--bus", options.bus_url, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--duration", options.duration_s, "stop after this many seconds [s]");
  std::string rtcm_source;
  aerie::RtcmRelayOptions rtcm;
  double stall_s = aerie::to_seconds(rtcm.stall_timeout);
  bool no_udp = false;
  app.add_option("--rtcm-source", rtcm_source,
                 "relay RTCM 3 corrections from tcp://IP:PORT, udp://[IP]:PORT, "
                 "serial://DEVICE[?baud=N] or file://PATH[?rate=BYTES_PER_S][&loop=1]");
  app.add_option("--rtcm-udp-address", rtcm.udp_address,
                 "IPv4 (broadcast) address of the RTK second link")
      ->capture_default_str();
  app.add_option("--rtcm-udp-port", rtcm.udp_port, "UDP port of the RTK second link")
      ->capture_default_str();
  app.add_flag("--rtcm-no-udp", no_udp, "send RTCM on LCM only");
  app.add_option("--rtcm-stall", stall_s, "reconnect a source silent for this long [s]")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  return aerie::run_node_process(options, [&](aerie::Bus& bus, aerie::RealtimeExecutor& ex) {
    auto gs = std::make_shared<GroundStation>();
    gs->heartbeat =
        std::make_unique<aerie::HeartbeatNode>(bus, ex, aerie_msgs::header_t::GROUND_STATION,
                                               aerie_msgs::heartbeat_t::ROLE_GROUND_STATION);
    if (!rtcm_source.empty()) {
      rtcm.source = aerie::RtcmSource::parse(rtcm_source);
      rtcm.stall_timeout = aerie::from_seconds(stall_s);
      rtcm.udp_enabled = !no_udp;
      gs->rtcm = std::make_unique<aerie::RtcmRelay>(bus, ex, rtcm);
    }
    return gs;
  });
}
