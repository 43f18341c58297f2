#include "semaphore/lease_server.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/simulation_keys.hpp"
#include "tests/semaphore/semaphore_fixture.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::dropbox_deny_t;
using testing::ScriptedAgent;

constexpr std::int32_t kGs = aerie_msgs::header_t::GROUND_STATION;

class LeaseServerTest : public ::testing::Test {
 protected:
  LeaseServerTest() : ex(Time{} + 10000s), bus(ex) { start(); }

  void start() {
    server.reset();
    verifier.emplace(testing::fleet_roster(6));
    LeaseServerOptions o;
    o.database = dir.path() / "semaphore.db";
    server.emplace(bus, ex, signer, *verifier, o);
  }
  void run(Duration d) { ex.run_for(d); }

  testing::TempDir dir;
  LockstepExecutor ex;
  InProcessBus bus;
  Signer signer{kGs, testing::key_for(kGs)};
  std::optional<Verifier> verifier;
  std::optional<LeaseServer> server;
};

TEST_F(LeaseServerTest, FirstComeFirstServed) {
  ScriptedAgent a(bus, ex, 1), b(bus, ex, 2), c(bus, ex, 3);
  a.request(100);
  run(100ms);
  b.request(200);
  run(100ms);
  c.request(300);
  run(100ms);
  ASSERT_EQ(a.grants.size(), 1u);
  EXPECT_EQ(a.grants[0].fencing_token, 1);
  EXPECT_EQ(a.grants[0].request_id, 100);
  EXPECT_EQ(a.grants[0].lease_expiry_utime, to_utime(Time{} + 10000s + 20s));
  ASSERT_EQ(b.denies.size(), 1u);
  EXPECT_EQ(b.denies[0].reason, dropbox_deny_t::QUEUED);
  EXPECT_EQ(b.denies[0].queue_position, 1);
  ASSERT_EQ(c.denies.size(), 1u);
  EXPECT_EQ(c.denies[0].queue_position, 2);
  EXPECT_TRUE(b.grants.empty());

  a.release(1);
  run(100ms);
  ASSERT_EQ(b.grants.size(), 1u);
  EXPECT_EQ(b.grants[0].fencing_token, 2);
  EXPECT_TRUE(c.grants.empty());
  b.release(2);
  run(100ms);
  ASSERT_EQ(c.grants.size(), 1u);
  EXPECT_EQ(c.grants[0].fencing_token, 3);
  EXPECT_EQ(server->stats().releases, 2u);
  EXPECT_EQ(server->stats().grants, 3u);
}

TEST_F(LeaseServerTest, RetriedRequestQueuesOnceAndHolderGetsItsGrantAgain) {
  ScriptedAgent a(bus, ex, 1), b(bus, ex, 2);
  a.request(7);
  run(100ms);
  for (int i = 0; i < 3; ++i) {
    b.request(9);
    run(100ms);
  }
  EXPECT_EQ(server->queue().size(), 1u);
  ASSERT_EQ(b.denies.size(), 3u);
  for (const auto& d : b.denies) EXPECT_EQ(d.queue_position, 1);
  a.request(7);  // the holder asks again: same lease
  run(100ms);
  ASSERT_EQ(a.grants.size(), 2u);
  EXPECT_EQ(a.grants[1].fencing_token, a.grants[0].fencing_token);
  EXPECT_EQ(a.grants[1].lease_expiry_utime, a.grants[0].lease_expiry_utime);
  EXPECT_EQ(server->stats().regrants, 1u);
  a.release(1);
  run(100ms);
  ASSERT_EQ(b.grants.size(), 1u);
  b.request(9);  // a late retry of a served request: nothing new
  run(100ms);
  EXPECT_EQ(b.grants.size(), 2u);  // re-sent, same token
  EXPECT_EQ(b.grants[1].fencing_token, 2);
  b.release(2);
  run(100ms);
  b.request(9);  // after the release: ignored, not queued again
  run(100ms);
  EXPECT_FALSE(server->holder());
  EXPECT_TRUE(server->queue().empty());
  EXPECT_EQ(server->stats().ignored, 1u);
}

TEST_F(LeaseServerTest, SilentHolderLosesTheLeaseAtExpiry) {
  ScriptedAgent a(bus, ex, 1), b(bus, ex, 2);
  a.request(1);
  run(1s);
  auto poll = ex.every(
      1s, [&] { b.request(2); }, 0s);
  run(18s);
  EXPECT_TRUE(b.grants.empty());
  EXPECT_EQ(server->holder()->agent_id, 1);
  run(2s);  // 20 s after the grant
  ASSERT_FALSE(b.grants.empty());
  for (const auto& g : b.grants) EXPECT_EQ(g.fencing_token, 2);  // then re-sent to its polls
  EXPECT_EQ(b.grants[0].header.utime, to_utime(Time{} + 10000s + 20s));
  EXPECT_EQ(server->stats().expiries, 1u);
  EXPECT_EQ(server->store().grant(1)->end_reason, "expired");
}

TEST_F(LeaseServerTest, LateReleaseAndForeignTokenAreRefused) {
  ScriptedAgent a(bus, ex, 1), b(bus, ex, 2), c(bus, ex, 3);
  a.request(1);
  run(100ms);
  auto poll = ex.every(
      1s, [&] { b.request(2); }, 0s);
  run(21s);
  poll.reset();
  ASSERT_FALSE(b.grants.empty());
  a.release(1);  // too late: lease 1 expired, b holds 2
  c.release(2);  // never c's
  run(100ms);
  ASSERT_EQ(a.denies.size(), 1u);
  EXPECT_EQ(a.denies[0].reason, dropbox_deny_t::STALE_TOKEN);
  EXPECT_EQ(a.denies[0].fencing_token, 1);
  ASSERT_EQ(c.denies.size(), 1u);
  EXPECT_EQ(c.denies[0].reason, dropbox_deny_t::NOT_HOLDER);
  EXPECT_EQ(server->holder()->agent_id, 2);
  EXPECT_EQ(server->stats().refused, 2u);
  EXPECT_FALSE(server->check_fence(1, 1));  // a drop under the stale token
  EXPECT_TRUE(server->check_fence(2, 2));
  EXPECT_EQ(server->stats().refused, 3u);
}

TEST_F(LeaseServerTest, RestartRemembersTheHolderAndKeepsTokensIncreasing) {
  ScriptedAgent a(bus, ex, 1);
  a.request(1);
  run(1s);
  ASSERT_EQ(a.grants.size(), 1u);
  const std::int64_t first = a.grants[0].fencing_token;
  server.reset();  // the ground station goes down ...
  run(2s);
  start();  // ... and comes back on the same database
  ScriptedAgent b(bus, ex, 2);
  b.request(5);
  run(100ms);
  EXPECT_TRUE(b.grants.empty());
  ASSERT_EQ(b.denies.size(), 1u);
  EXPECT_EQ(b.denies[0].reason, dropbox_deny_t::QUEUED);
  ASSERT_TRUE(server->holder());
  EXPECT_EQ(server->holder()->agent_id, 1);
  a.request(1);  // the holder re-asks: the same grant comes back
  run(100ms);
  ASSERT_EQ(a.grants.size(), 2u);
  EXPECT_EQ(a.grants[1].fencing_token, first);
  a.release(first);
  run(100ms);
  ASSERT_EQ(b.grants.size(), 1u);
  EXPECT_GT(b.grants[0].fencing_token, first);

  // And again, this time the holder never releases: the lease runs out on the new server.
  const std::int64_t second = b.grants[0].fencing_token;
  server.reset();
  run(1s);
  start();
  auto poll = ex.every(
      1s, [&] { a.request(2); }, 0s);
  run(15s);
  EXPECT_EQ(server->holder()->token, second);
  run(6s);
  ASSERT_GE(a.grants.size(), 3u);
  EXPECT_GT(a.grants.back().fencing_token, second);
  EXPECT_EQ(server->store().grant(second)->end_reason, "expired");
}

TEST_F(LeaseServerTest, RestoredLeasePastItsExpiryEndsAtStart) {
  ScriptedAgent a(bus, ex, 1);
  a.request(1);
  run(1s);
  server.reset();
  run(60s);
  start();
  run(1ms);
  EXPECT_FALSE(server->holder());
  EXPECT_EQ(server->store().grant(1)->end_reason, "expired");
}

TEST_F(LeaseServerTest, UnsignedWrongKeyReplayedAndImpostorRequestsAreRejected) {
  ScriptedAgent a(bus, ex, 1), b(bus, ex, 2);
  // Unsigned.
  Publisher<aerie_msgs::dropbox_request_t> unsigned_pub(bus, ex,
                                                        std::string(channels::kDropboxRequest), 3);
  aerie_msgs::dropbox_request_t r{};
  r.agent_id = 3;
  r.request_id = 1;
  unsigned_pub.publish(r);
  // Signed with a key the server does not know for that agent.
  const Signer stranger(4, simulation_key(77));
  Publisher<aerie_msgs::dropbox_request_t> stranger_pub(
      bus, ex, std::string(channels::kDropboxRequest), 4, &stranger);
  r.agent_id = 4;
  stranger_pub.publish(r);
  // Agent 2 asking on behalf of agent 5 (a valid key, the wrong agent).
  const Signer two(2, testing::key_for(2));
  Publisher<aerie_msgs::dropbox_request_t> impostor(bus, ex, std::string(channels::kDropboxRequest),
                                                    2, &two);
  r.agent_id = 5;
  impostor.publish(r);
  run(100ms);
  EXPECT_FALSE(server->holder());
  EXPECT_EQ(server->stats().drops.unauthenticated, 3u);

  // A replay of a genuine request, after the agent released.
  std::vector<std::uint8_t> captured;
  auto spy = bus.subscribe(std::string(channels::kDropboxRequest), [&](const BusMessage& m) {
    if (captured.empty()) captured.assign(m.data.begin(), m.data.end());
  });
  a.request(10);
  run(100ms);
  a.release(1);
  run(100ms);
  EXPECT_FALSE(server->holder());
  bus.publish(channels::kDropboxRequest, captured);
  run(100ms);
  EXPECT_FALSE(server->holder());
  EXPECT_EQ(server->stats().drops.unauthenticated, 4u);
  EXPECT_EQ(server->stats().grants, 1u);
}

TEST_F(LeaseServerTest, WithdrawnAndSilentWaitersAreSkipped) {
  ScriptedAgent a(bus, ex, 1), b(bus, ex, 2), c(bus, ex, 3), d(bus, ex, 4);
  a.request(1);
  run(100ms);
  b.request(1);  // waits, then withdraws
  c.request(1);  // waits, then goes silent
  run(100ms);
  b.release(0);
  run(100ms);
  EXPECT_EQ(server->queue().size(), 1u);
  auto poll = ex.every(
      1s, [&] { d.request(1); }, 0s);
  run(15s);  // c has been silent for 15 s > queue_timeout
  a.release(1);
  run(100ms);
  EXPECT_TRUE(b.grants.empty());
  EXPECT_TRUE(c.grants.empty());
  ASSERT_EQ(d.grants.size(), 1u);
  EXPECT_EQ(server->stats().skipped, 1u);
}

TEST_F(LeaseServerTest, OptionsFromConfig) {
  const Config c = Config::parse("database: /tmp/x.db\nlease_s: 12.5\n", "gs.yaml");
  const LeaseServerOptions o = LeaseServerOptions::from_config(c);
  EXPECT_EQ(o.database, "/tmp/x.db");
  EXPECT_EQ(o.lease, 12500ms);
  EXPECT_EQ(o.queue_timeout, 10s);
  c.reject_unknown();
  EXPECT_THROW(LeaseServerOptions::from_config(Config::parse("database: x\nlease_s: 0\n", "y")),
               ConfigError);
}

TEST_F(LeaseServerTest, BadDatabasePathThrowsNamingTheFile) {
  LeaseServerOptions o;
  o.database = "/no/such/dir/semaphore.db";
  Verifier v(testing::fleet_roster(1));
  try {
    LeaseServer s(bus, ex, signer, v, o);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/no/such/dir/semaphore.db"), std::string::npos);
  }
}

}  // namespace
}  // namespace aerie
