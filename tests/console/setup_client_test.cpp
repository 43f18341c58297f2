// The console's arena set-up through the ground station's dashboard API: a real GroundStation
// with missions over the MBZIRC arena and its real Dashboard (tests/web/dashboard_station.hpp),
// the console's SetupClient as the client: the set-up read, an arena file loaded, a keep-out
// corner moved, planned (the preview's regions and figures are the ground station's plan of the
// edited arena, and a second console sees the same set-up), sent (every MAV gets a new mission);
// without the token nothing changes; no ground station, a clear answer.
#include "console/setup_client.hpp"

#include <gtest/gtest.h>

#include <boost/asio/io_context.hpp>

#include "tests/console/farthest_corner.hpp"
#include "tests/web/dashboard_station.hpp"

namespace aerie::console {
namespace {

const std::string kArenaYaml = std::string(AERIE_SOURCE_DIR) + "/deploy/arenas/mbzirc_ch3.yaml";

// Runs `io` until every request in flight has its answer.
void settle(boost::asio::io_context& io) {
  io.restart();
  io.run();
}

TEST(ApiUrl, ReadsHostAndPort) {
  const GroundStationApi a = parse_api_url("http://127.0.0.1:8080");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8080);
  EXPECT_EQ(parse_api_url("http://gs.local:80/").host, "gs.local");
  EXPECT_EQ(parse_api_url("http://[::1]:9000").host, "::1");
  for (const char* bad : {"127.0.0.1:8080", "https://h:1", "http://h", "http://h:0",
                          "http://h:70000", "http://h:80/api", "http://:80", "http://h:8o"})
    EXPECT_THROW(parse_api_url(bad), std::invalid_argument) << bad;
}

TEST(SetupClient, LoadsMovesPlansAndSendsThroughTheGroundStation) {
  web::test::Station station;
  boost::asio::io_context io;
  GroundStationApi api{"127.0.0.1", station.port(), station.token()};
  SetupClient client(io, api);

  client.refresh();
  EXPECT_TRUE(client.busy());
  settle(io);
  ASSERT_EQ(client.answer().state, SetupClient::Answer::State::kAccepted) << client.answer().text;
  ASSERT_TRUE(client.arena());
  ASSERT_TRUE(client.defaults());
  EXPECT_EQ(client.defaults()->mavs, 3);
  EXPECT_EQ(client.fleet_ids(), (std::vector<int>{1, 2, 3}));
  EXPECT_FALSE(client.preview());

  client.load_arena_file(kArenaYaml);
  settle(io);
  ASSERT_EQ(client.answer().state, SetupClient::Answer::State::kAccepted) << client.answer().text;
  EXPECT_EQ(client.answer().text, "mbzirc_ch3.yaml: arena set");
  const SetupArena loaded = *client.arena();
  ASSERT_EQ(loaded.keepout_names.size(), 2u);

  // Planned as loaded, then with the dropping zone's first corner moved 4 m east and 3 m north
  // (the keep-out grows, the area to cover shrinks).
  client.plan(*client.defaults());
  settle(io);
  ASSERT_EQ(client.answer().state, SetupClient::Answer::State::kAccepted) << client.answer().text;
  ASSERT_TRUE(client.preview());
  const SetupPlan before = *client.preview();
  ASSERT_EQ(before.missions.size(), 3u);

  const auto dz = std::find(loaded.keepout_names.begin(), loaded.keepout_names.end(), "DZ");
  ASSERT_NE(dz, loaded.keepout_names.end());
  const std::size_t k = static_cast<std::size_t>(dz - loaded.keepout_names.begin());
  const Ring& ring = loaded.view.keepouts[k];
  // The corner farthest from the ring's centre, pushed outwards.
  const FarCorner corner = farthest_corner(ring, 4);
  const std::size_t far = corner.index;
  const Eigen::Vector2d to = corner.pushed;
  client.move_corner({true, k, far}, to);
  EXPECT_FALSE(client.preview());  // of the arena before the move
  settle(io);
  ASSERT_EQ(client.answer().state, SetupClient::Answer::State::kAccepted) << client.answer().text;
  EXPECT_LT((client.arena()->view.keepouts[k][far] - to).norm(), 0.01);

  client.plan(*client.defaults());
  settle(io);
  ASSERT_TRUE(client.preview()) << client.answer().text;
  const SetupPlan after = *client.preview();
  EXPECT_LT(after.area_m2, before.area_m2 - 1);
  EXPECT_NE(after.makespan_s, before.makespan_s);
  ASSERT_EQ(after.missions.size(), 3u);
  for (const PlannedMission& m : after.missions) {
    EXPECT_FALSE(m.regions.empty()) << "MAV " << m.id;
    EXPECT_GT(m.path.size(), 2u) << "MAV " << m.id;
  }

  // Another console sees the same set-up: the moved corner and the plan.
  SetupClient other(io, api);
  other.refresh();
  settle(io);
  ASSERT_TRUE(other.arena() && other.preview()) << other.answer().text;
  EXPECT_LT((other.arena()->view.keepouts[k][far] - to).norm(), 0.01);
  EXPECT_DOUBLE_EQ(other.preview()->makespan_s, after.makespan_s);

  const auto ids_before = station.mission_ids();
  client.send();
  settle(io);
  ASSERT_EQ(client.answer().state, SetupClient::Answer::State::kAccepted) << client.answer().text;
  EXPECT_EQ(client.answer().text.rfind("send: missions ", 0), 0u) << client.answer().text;
  const auto ids_after = station.mission_ids();
  ASSERT_EQ(ids_after.size(), 3u);
  for (const auto& [id, mission] : ids_after) EXPECT_GT(mission, ids_before.at(id)) << id;
}

TEST(SetupClient, WithoutTheTokenNothingChanges) {
  web::test::Station station;
  boost::asio::io_context io;
  SetupClient client(io, {"127.0.0.1", station.port(), "not-the-token"});
  client.refresh();  // reading needs no token
  settle(io);
  ASSERT_TRUE(client.arena()) << client.answer().text;
  const std::size_t corners = client.arena()->view.boundary.size();
  client.load_arena_file(kArenaYaml);
  settle(io);
  EXPECT_EQ(client.answer().state, SetupClient::Answer::State::kRefused);
  EXPECT_NE(client.answer().text.find("401"), std::string::npos) << client.answer().text;
  client.send();
  settle(io);
  EXPECT_NE(client.answer().text.find("401"), std::string::npos) << client.answer().text;
  EXPECT_EQ(station.unauthorized(), 2u);
  client.refresh();
  settle(io);
  EXPECT_EQ(client.arena()->view.boundary.size(), corners);
}

TEST(SetupClient, AnswersClearlyWithoutAGroundStationOrAFile) {
  boost::asio::io_context io;
  // A port nobody listens on: bound and closed at once.
  boost::asio::ip::tcp::acceptor probe(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
  const std::uint16_t port = probe.local_endpoint().port();
  probe.close();
  SetupClient client(io, {"127.0.0.1", port, "t"});
  client.refresh();
  settle(io);
  EXPECT_EQ(client.answer().state, SetupClient::Answer::State::kRefused);
  EXPECT_NE(client.answer().text.find("cannot connect to the ground station"), std::string::npos)
      << client.answer().text;
  EXPECT_FALSE(client.arena());
  client.load_arena_file("/nonexistent/arena.yaml");
  EXPECT_FALSE(client.busy());
  EXPECT_EQ(client.answer().text, "arena.yaml: cannot read /nonexistent/arena.yaml");
}

TEST(SetupClient, OneRequestAtATime) {
  web::test::Station station;
  boost::asio::io_context io;
  SetupClient client(io, {"127.0.0.1", station.port(), station.token()});
  client.refresh();
  client.plan({});
  EXPECT_EQ(client.answer().text, "plan: another request is in flight");
  settle(io);
  EXPECT_EQ(client.answers(), 1u);
  EXPECT_EQ(client.answer().state, SetupClient::Answer::State::kAccepted);
}

}  // namespace
}  // namespace aerie::console
