// The dashboard on aerie-gs's composition for the web tests: a real GroundStation with missions
// over the MBZIRC arena (deploy/) and the operator gateway, on a real-time executor in a thread of
// its own, served on 127.0.0.1 (a free port); the test is the client.
#pragma once

#include <future>
#include <map>
#include <memory>
#include <string>
#include <thread>

#include <boost/asio/ip/tcp.hpp>

#include "aerie_msgs/header_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "protocol/channels.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "web/access_token.hpp"
#include "web/dashboard.hpp"

namespace aerie::web::test {

namespace asio = boost::asio;
using tcp = asio::ip::tcp;

class Station {
 public:
  explicit Station(HttpLimits limits = {}) : bus_(ex_) {
    GroundStationOptions o;
    o.key = simulation_key(aerie_msgs::header_t::GROUND_STATION);
    o.roster = simulation_roster({1, 2, 3});
    o.arena = coverage::load_arena_geojson(std::string(AERIE_SOURCE_DIR) +
                                           "/deploy/arenas/mbzirc_ch3.geojson");
    o.fleet = load_fleet(std::string(AERIE_SOURCE_DIR) + "/deploy/fleets/mbzirc3.yaml");
    o.status_period = Duration::zero();
    gs_ = std::make_unique<GroundStation>(bus_, ex_, &ex_, std::move(o));
    requests_on_bus_ = bus_.subscribe(std::string(channels::kOperatorCommand),
                                      [this](const BusMessage&) { ++operator_messages_; });
    DashboardOptions d;
    d.listen.endpoint = tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0);
    d.token = token_;
    d.limits = limits;
    dashboard_ = std::make_unique<Dashboard>(*gs_, bus_, ex_, ex_, simulation_roster({1, 2, 3}),
                                             simulation_key(aerie_msgs::header_t::OPERATOR), d);
    port_ = dashboard_->local_endpoint().port();
    thread_ = std::thread([this] { ex_.run(); });
  }
  ~Station() {
    ex_.stop();
    thread_.join();
    dashboard_.reset();
    gs_.reset();
  }

  std::uint16_t port() const { return port_; }
  const std::string& token() const { return token_; }

  template <class F>
  auto on_station(F f) {
    std::promise<decltype(f())> done;
    auto result = done.get_future();
    ex_.post([&] { done.set_value(f()); });
    return result.get();
  }
  std::uint64_t operator_messages() {
    return on_station([this] { return operator_messages_; });
  }
  std::uint64_t operator_requests() {
    return on_station([this] { return gs_->missions()->operator_requests(); });
  }
  std::uint64_t unauthorized() {
    return on_station([this] { return dashboard_->unauthorized(); });
  }
  // The fleet view's snapshots built so far (its status loop).
  std::uint64_t snapshot_version() {
    return on_station([this] { return gs_->view().snapshot()->version; });
  }
  // The mission id of each MAV's newest mission, by MAV id.
  std::map<int, std::int64_t> mission_ids() {
    return on_station([this] {
      std::map<int, std::int64_t> ids;
      for (const auto& [id, track] : gs_->missions()->missions()) ids[id] = track.mission_id;
      return ids;
    });
  }
  std::size_t websocket_clients() {
    return on_station([this] { return dashboard_->server().websocket_clients(); });
  }
  std::size_t dropped_clients() {
    return on_station([this] { return dashboard_->server().dropped_clients(); });
  }

 private:
  RealtimeExecutor ex_;
  InProcessBus bus_;
  std::string token_ = make_access_token();
  std::unique_ptr<GroundStation> gs_;
  std::unique_ptr<Dashboard> dashboard_;
  Subscription requests_on_bus_;
  std::uint64_t operator_messages_ = 0;
  std::uint16_t port_ = 0;
  std::thread thread_;
};

}  // namespace aerie::web::test
