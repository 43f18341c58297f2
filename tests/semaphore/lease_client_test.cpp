#include "semaphore/lease_client.hpp"

#include <gtest/gtest.h>

#include <optional>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "semaphore/lease_server.hpp"
#include "tests/semaphore/fault_bus.hpp"
#include "tests/semaphore/semaphore_fixture.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

constexpr std::int32_t kGs = aerie_msgs::header_t::GROUND_STATION;
const Time t0 = Time{} + 50000s;

// One client with its own keys and verifier, recording its state changes.
struct Agent {
  Agent(Bus& bus, Executor& ex, std::int32_t id, LeaseClientOptions o = {})
      : signer(id, testing::key_for(id)),
        verifier(testing::fleet_roster(6)),
        client(bus, ex, id, signer, verifier, o) {
    client.on_state_change([this](LeaseState s) { states.push_back(s); });
  }
  Signer signer;
  Verifier verifier;
  LeaseClient client;
  std::vector<LeaseState> states;
};

class LeaseClientTest : public ::testing::Test {
 protected:
  LeaseClientTest() : ex(t0), bus(ex) {}
  void start_server() {
    LeaseServerOptions o;
    o.database = dir.path() / "semaphore.db";
    server.emplace(bus, ex, signer, verifier, o);
  }

  testing::TempDir dir;
  LockstepExecutor ex;
  InProcessBus bus;
  Signer signer{kGs, testing::key_for(kGs)};
  Verifier verifier{testing::fleet_roster(6)};
  std::optional<LeaseServer> server;
};

TEST_F(LeaseClientTest, RequestHoldRelease) {
  start_server();
  Agent a(bus, ex, 1);
  EXPECT_EQ(a.client.state(), LeaseState::kIdle);
  EXPECT_TRUE(a.client.request());
  EXPECT_EQ(a.client.state(), LeaseState::kRequesting);
  EXPECT_FALSE(a.client.request());  // already asking
  ex.run_for(10ms);
  ASSERT_EQ(a.client.state(), LeaseState::kHolding);
  EXPECT_TRUE(a.client.holding());
  EXPECT_EQ(a.client.token(), 1);
  EXPECT_EQ(a.client.holding_until(), t0 + 20s - 2s);  // server expiry minus the margin
  a.client.release();
  EXPECT_EQ(a.client.state(), LeaseState::kIdle);
  EXPECT_FALSE(a.client.holding());
  ex.run_for(10ms);
  EXPECT_FALSE(server->holder());
  EXPECT_EQ(a.states, (std::vector<LeaseState>{LeaseState::kRequesting, LeaseState::kHolding,
                                               LeaseState::kIdle}));
}

TEST_F(LeaseClientTest, WaitsItsTurnThenHolds) {
  start_server();
  Agent a(bus, ex, 1), b(bus, ex, 2);
  a.client.request();
  ex.run_for(10ms);
  b.client.request();
  ex.run_for(10ms);
  EXPECT_EQ(b.client.state(), LeaseState::kQueued);
  EXPECT_EQ(b.client.queue_position(), 1);
  ex.run_for(10s);  // b keeps polling; stays queued, never unreachable
  EXPECT_EQ(b.client.state(), LeaseState::kQueued);
  EXPECT_EQ(server->queue().size(), 1u);
  a.client.release();
  ex.run_for(10ms);
  EXPECT_EQ(b.client.state(), LeaseState::kHolding);
  EXPECT_EQ(b.client.token(), 2);
}

TEST_F(LeaseClientTest, LeaseEndsSafetyMarginBeforeServerExpiry) {
  start_server();
  Agent a(bus, ex, 1), b(bus, ex, 2);
  a.client.request();
  ex.run_for(10ms);
  b.client.request();
  ex.run_until(t0 + 18s - 1ms);
  EXPECT_TRUE(a.client.holding());
  ex.run_until(t0 + 18s);
  EXPECT_FALSE(a.client.holding());
  EXPECT_EQ(a.client.state(), LeaseState::kIdle);
  EXPECT_EQ(b.client.state(), LeaseState::kQueued);  // the server's lease runs to t0 + 20 s
  ex.run_until(t0 + 20s + 10ms);
  EXPECT_EQ(b.client.state(), LeaseState::kHolding);
  a.client.release();  // nothing to release any more: no message
  EXPECT_EQ(server->stats().refused, 0u);
}

TEST_F(LeaseClientTest, UnreachableServerIsReported) {
  Agent a(bus, ex, 1);  // no server at all
  a.client.request();
  ex.run_until(t0 + 5s - 1ms);
  EXPECT_EQ(a.client.state(), LeaseState::kRequesting);
  ex.run_until(t0 + 5s);
  EXPECT_EQ(a.client.state(), LeaseState::kUnreachable);
  EXPECT_EQ(a.states.back(), LeaseState::kUnreachable);
  ex.run_for(60s);  // no retries in Unreachable: nothing more happens
  EXPECT_EQ(a.client.state(), LeaseState::kUnreachable);
  // The server comes up: the next delivery asks again and gets the box.
  start_server();
  EXPECT_TRUE(a.client.request());
  ex.run_for(10ms);
  EXPECT_EQ(a.client.state(), LeaseState::kHolding);
}

TEST_F(LeaseClientTest, QueuedClientGoesUnreachableWhenTheServerDies) {
  start_server();
  Agent a(bus, ex, 1), b(bus, ex, 2);
  a.client.request();
  ex.run_for(10ms);
  b.client.request();
  ex.run_for(3s);
  EXPECT_EQ(b.client.state(), LeaseState::kQueued);
  server.reset();
  ex.run_for(6s);
  EXPECT_EQ(b.client.state(), LeaseState::kUnreachable);
  EXPECT_EQ(a.client.state(), LeaseState::kHolding);  // a's lease is still good until its end
}

TEST_F(LeaseClientTest, RetriesThroughALossyLink) {
  start_server();
  testing::FaultBus lossy(bus, ex, testing::Faults{0.5, 0.0, 100ms}, 42);
  Agent a(lossy, ex, 1);
  int held = 0, unreachable = 0;
  for (int i = 0; i < 50; ++i) {
    a.client.request();
    ex.run_for(6s);
    if (a.client.state() == LeaseState::kHolding) ++held;
    if (a.client.state() == LeaseState::kUnreachable) ++unreachable;
    a.client.release();
    ex.run_for(21s);  // a lost release costs one lease
  }
  EXPECT_GE(held, 45);  // 50% loss each way, five tries in 5 s
  EXPECT_EQ(held + unreachable, 50);
  EXPECT_GT(lossy.lost(), 0u);
}

TEST_F(LeaseClientTest, UnsolicitedGrantIsReleased) {
  start_server();
  Agent a(bus, ex, 1);
  a.client.request();
  ex.run_for(10ms);
  ASSERT_EQ(a.client.state(), LeaseState::kHolding);
  // The agent crashes and restarts while holding; the new incarnation does not know the lease.
  // A delayed copy of the old grant cannot be replayed (signed, seq), but the server re-sends it
  // if the old incarnation's request arrives late: emulate with a scripted retry.
  testing::ScriptedAgent old_self(bus, ex, 1);
  std::optional<Agent> fresh;
  fresh.emplace(bus, ex, 1);
  old_self.request(a.client.request_id());  // the server re-sends grant 1
  ex.run_for(10ms);
  EXPECT_EQ(fresh->client.state(), LeaseState::kIdle);
  EXPECT_FALSE(server->holder());  // fresh released the grant it never asked for
}

TEST_F(LeaseClientTest, RejectsForgedGrants) {
  start_server();
  Agent a(bus, ex, 1);
  Publisher<aerie_msgs::dropbox_grant_t> forger(bus, ex, std::string(channels::kDropboxGrant),
                                                kGs);  // unsigned
  a.client.request();
  aerie_msgs::dropbox_grant_t g{};
  g.agent_id = 1;
  g.request_id = a.client.request_id();
  g.fencing_token = 99;
  g.lease_expiry_utime = to_utime(t0 + 1000s);
  forger.publish(g);
  ex.run_for(10ms);
  EXPECT_EQ(a.client.token(), 1);  // the genuine grant, not the forged one
  EXPECT_EQ(a.client.drops().unauthenticated, 1u);
}

TEST(LeaseClient, RejectsBadArguments) {
  LockstepExecutor ex;
  InProcessBus bus(ex);
  Signer s(1, testing::key_for(1));
  Verifier v(testing::fleet_roster(1));
  EXPECT_THROW(LeaseClient(bus, ex, 0, s, v), std::invalid_argument);
  EXPECT_THROW(LeaseClient(bus, ex, 1000, s, v), std::invalid_argument);
  LeaseClientOptions o;
  o.retry_interval = 0s;
  EXPECT_THROW(LeaseClient(bus, ex, 1, s, v, o), std::invalid_argument);
}

TEST(LeaseClient, StateNames) {
  EXPECT_EQ(name_of(LeaseState::kUnreachable), "UNREACHABLE");
  EXPECT_EQ(name_of(LeaseState::kHolding), "HOLDING");
}

}  // namespace
}  // namespace aerie
