#include "protocol/signing.hpp"

#include <gtest/gtest.h>

#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/simulation_keys.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using H = aerie_msgs::header_t;

const Time t0 = Time{} + std::chrono::hours(24 * 365 * 50);

// One node's signer with the simulation key of its id, as a node stamps its messages.
struct Node {
  explicit Node(std::int32_t id) : signer(id, simulation_key(id)) {}
  template <class T>
  T sign(T m, Time at) {
    m.header.utime = to_utime(at);
    m.header.sender = signer.node_id();
    m.header.seq = signer.next_seq<T>();
    signer.sign(m);
    return m;
  }
  Signer signer;
};

aerie_msgs::command_t command(std::int64_t id) {
  aerie_msgs::command_t c{};
  c.target = aerie_msgs::command_t::FLEET;
  c.command_id = id;
  c.kind.value = aerie_msgs::command_kind_t::START;
  return c;
}

aerie_msgs::odometry_t odometry(std::int32_t about) {
  aerie_msgs::odometry_t o{};
  o.agent_id = about;
  o.position.x = 3;
  return o;
}

class SigningTest : public ::testing::Test {
 protected:
  Verifier verifier{simulation_roster({1, 2, 3})};
  Node gs{H::GROUND_STATION}, op{H::OPERATOR}, agent1{1}, agent2{2};
};

TEST_F(SigningTest, SignedCommandFromTheGroundStationIsAccepted) {
  const auto c = gs.sign(command(1), t0);
  const auto v = verifier.verify(c, channels::kCommand, t0 + 10ms);
  EXPECT_TRUE(v.ok()) << v.reason;
}

TEST_F(SigningTest, UnsignedIsRefused) {
  auto c = command(1);
  c.header.sender = H::GROUND_STATION;
  c.header.utime = to_utime(t0);
  c.header.seq = 1;
  EXPECT_EQ(verifier.verify(c, channels::kCommand, t0).verdict, Verdict::kUnsigned);
}

TEST_F(SigningTest, TamperedBytesAreRefused) {
  auto c = gs.sign(command(1), t0);
  c.target = 3;
  const auto v = verifier.verify(c, channels::kCommand, t0);
  EXPECT_EQ(v.verdict, Verdict::kBadSignature) << v.reason;
  auto d = gs.sign(command(2), t0);
  d.signature.ed25519[17] ^= 1;
  EXPECT_EQ(verifier.verify(d, channels::kCommand, t0).verdict, Verdict::kBadSignature);
}

TEST_F(SigningTest, ForgedSenderIsRefused) {
  // Agent 1 signs a command and claims to be the ground station: its key is not the sender's.
  auto c = agent1.sign(command(1), t0);
  c.header.sender = H::GROUND_STATION;
  agent1.signer.sign(c);
  const auto v = verifier.verify(c, channels::kCommand, t0);
  EXPECT_EQ(v.verdict, Verdict::kBadSignature) << v.reason;
}

TEST_F(SigningTest, WrongRoleIsRefused) {
  // Agent 1 signs a command as itself: agents may not command.
  const auto c = agent1.sign(command(1), t0);
  const auto v = verifier.verify(c, channels::kCommand, t0);
  EXPECT_EQ(v.verdict, Verdict::kNotAllowed) << v.reason;
  // The operator's requests go on the operator channel, never to the agents.
  const auto r = op.sign(command(2), t0);
  EXPECT_EQ(verifier.verify(r, channels::kCommand, t0).verdict, Verdict::kNotAllowed);
  EXPECT_TRUE(verifier.verify(r, channels::kOperatorCommand, t0).ok());
}

TEST_F(SigningTest, SpeakingForAnotherAgentIsRefused) {
  const auto o = agent1.sign(odometry(2), t0);
  const auto v = verifier.verify(o, channels::kOdometry, t0);
  EXPECT_EQ(v.verdict, Verdict::kNotAllowed) << v.reason;
  EXPECT_TRUE(verifier.verify(agent2.sign(odometry(2), t0), channels::kOdometry, t0).ok());
}

TEST_F(SigningTest, SenderOutsideTheRosterIsRefused) {
  Node stranger{7};
  const auto o = stranger.sign(odometry(7), t0);
  EXPECT_EQ(verifier.verify(o, channels::kOdometry, t0).verdict, Verdict::kUnknownSender);
}

TEST_F(SigningTest, ReplayIsRefusedAcrossChannels) {
  // A ground-station heartbeat is accepted once; the same bytes again are a replay.
  aerie_msgs::heartbeat_t hb{};
  hb.role = aerie_msgs::heartbeat_t::ROLE_GROUND_STATION;
  const auto m = gs.sign(hb, t0);
  EXPECT_TRUE(verifier.verify(m, channels::kHeartbeat, t0).ok());
  EXPECT_EQ(verifier.verify(m, channels::kHeartbeat, t0).verdict, Verdict::kReplayed);
  // An operator request accepted on its channel, then replayed onto the command channel: refused
  // (the operator may not send there), and replay state is per sender and type, not per channel:
  // a mission sent on agent 1's channel and replayed on agent 2's is refused.
  const auto r = op.sign(command(5), t0);
  EXPECT_TRUE(verifier.verify(r, channels::kOperatorCommand, t0).ok());
  EXPECT_FALSE(verifier.verify(r, channels::kCommand, t0).ok());
  aerie_msgs::mission_t mission{};
  mission.agent_id = 1;
  const auto m1 = gs.sign(mission, t0);
  EXPECT_TRUE(verifier.verify(m1, channels::mission(1), t0).ok());
  EXPECT_EQ(verifier.verify(m1, channels::mission(2), t0).verdict, Verdict::kNotAllowed);
  // The ground station's own commands: one replay state for the type over every channel.
  const auto c1 = gs.sign(command(1), t0);
  const auto c2 = gs.sign(command(2), t0);
  EXPECT_TRUE(verifier.verify(c2, channels::kCommand, t0).ok());
  EXPECT_EQ(verifier.verify(c1, channels::kCommand, t0).verdict, Verdict::kReplayed);
}

TEST_F(SigningTest, FutureAndStaleStampsAreRefused) {
  const auto ahead = gs.sign(command(1), t0 + 3s);
  const auto v = verifier.verify(ahead, channels::kCommand, t0);
  EXPECT_EQ(v.verdict, Verdict::kFuture) << v.reason;
  // A far-future stamp refused leaves no trace: the genuine next message still passes.
  EXPECT_TRUE(verifier.verify(gs.sign(command(2), t0 + 1s), channels::kCommand, t0).ok());
  const auto old = gs.sign(command(3), t0 - 31s);
  EXPECT_EQ(verifier.verify(old, channels::kCommand, t0).verdict, Verdict::kStale);
  // A receiver that does not know the time yet checks everything but the stamp.
  EXPECT_TRUE(verifier.verify(gs.sign(command(4), t0 + 1h), channels::kCommand, std::nullopt).ok());
}

TEST_F(SigningTest, RtcmCopiesOnBothLinksPassToTheDeduplicator) {
  aerie_msgs::rtcm_t m{};
  m.relay_seq = 1;
  m.frame = {0xD3, 0, 0};
  m.length = 3;
  const auto lcm = gs.sign(m, t0);
  EXPECT_TRUE(verifier.verify(lcm, channels::kRtcm, t0).ok());
  EXPECT_TRUE(verifier.verify(lcm, channels::kRtcm, t0).ok());
  EXPECT_EQ(verifier.verify(agent1.sign(m, t0), channels::kRtcm, t0).verdict, Verdict::kNotAllowed);
}

TEST_F(SigningTest, SequenceCountsPerTypeAcrossChannels) {
  EXPECT_EQ(gs.signer.next_seq<aerie_msgs::mission_t>(), 1);
  EXPECT_EQ(gs.signer.next_seq<aerie_msgs::mission_t>(), 2);
  EXPECT_EQ(gs.signer.next_seq<aerie_msgs::command_t>(), 1);
}

}  // namespace
}  // namespace aerie
