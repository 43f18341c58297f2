// The real relay core between the simulated base receiver and the agents' GNSS receivers, in
// lockstep (one process, simulated clock, InProcessBus): the base's RTCM 3 stream goes into
// RtcmRelayCore::feed(); each agent hears the LCM link on the bus and the second link through the
// core's sink, drops duplicates with RtcmDedup and hands each frame once to its SimHal. The fix
// follows the relay: FIXED with either link, FLOAT when both are cut.
#include <gtest/gtest.h>

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "aerie_msgs/header_t.hpp"
#include "groundstation/rtcm_relay_core.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/message_io.hpp"
#include "protocol/rtcm_dedup.hpp"
#include "protocol/simulation_keys.hpp"
#include "sim/lockstep_rig.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

sim::Scenario three_at_rest(std::uint64_t seed) {
  sim::Scenario s;
  s.seed = seed;
  s.objects.enabled = false;
  s.mavs = {sim::MavStart{1, {0, 0, 0}, 0}, sim::MavStart{2, {5, 0, 0}, 0},
            sim::MavStart{3, {10, 0, 0}, 0}};
  return s;
}

// An agent's correction input: both links, duplicates dropped, frames to its GNSS receiver.
struct AgentRtk {
  AgentRtk(Bus& bus, sim::SimHal& hal) : hal(hal) {
    sub = subscribe<aerie_msgs::rtcm_t>(bus, std::string(channels::kRtcm),
                                        [this](const aerie_msgs::rtcm_t& m, std::string_view) {
                                          if (lcm_up) take(m);
                                        });
  }
  void take(const aerie_msgs::rtcm_t& m) {
    if (dedup.accept(m)) hal.send_rtcm(m.frame);
  }
  sim::SimHal& hal;
  RtcmDedup dedup;
  bool lcm_up = true;
  Subscription sub;
};

struct RelayInTheLoop {
  explicit RelayInTheLoop(std::uint64_t seed = 3)
      : ex(from_utime(1'760'000'000'000'000)),
        bus(ex),
        rig(three_at_rest(seed), ex, bus, /*direct_rtcm=*/false),
        core(bus, ex, signer, options(),
             [this](std::span<const std::uint8_t> d) { return second(d); }) {
    for (int id = 1; id <= 3; ++id)
      agents.emplace(id, std::make_unique<AgentRtk>(bus, rig.hal(id)));
    rig.on_rtcm = [this](std::span<const std::uint8_t> f) { core.feed(f); };
  }
  static RtcmRelayCoreOptions options() {
    RtcmRelayCoreOptions o;
    o.source_name = "sim://base";
    return o;
  }
  // The second link: the datagram decoded by every agent, as a UDP broadcast would reach them.
  bool second(std::span<const std::uint8_t> d) {
    if (!udp_up) return false;
    auto m = decode<aerie_msgs::rtcm_t>(d);
    if (!m) return false;
    for (auto& [id, a] : agents) a->take(*m);
    return true;
  }
  void set_lcm(bool up) {
    for (auto& [id, a] : agents) a->lcm_up = up;
  }
  bool all(hal::FixType f) {
    for (int id = 1; id <= 3; ++id)
      if (rig.hal(id).fix() != f) return false;
    return true;
  }

  LockstepExecutor ex;
  InProcessBus bus;
  Signer signer{aerie_msgs::header_t::GROUND_STATION,
                simulation_key(aerie_msgs::header_t::GROUND_STATION)};
  sim::LockstepRig rig;
  RtcmRelayCore core;
  std::map<int, std::unique_ptr<AgentRtk>> agents;
  bool udp_up = true;
};

TEST(RelayInTheLoop, SimulatedBaseThroughTheRelayKeepsEveryAgentFixed) {
  RelayInTheLoop r;
  r.ex.run_for(20s);
  EXPECT_TRUE(r.all(hal::FixType::kFixed));
  const std::uint64_t base_frames = r.rig.base().frames_sent();
  ASSERT_GT(base_frames, 20u);
  const RtcmRelayHealth h = r.core.health();
  EXPECT_EQ(h.source.frames, base_frames);
  EXPECT_EQ(h.source.bytes, r.rig.base().bytes_sent());
  EXPECT_EQ(h.source.crc_errors, 0u);
  EXPECT_EQ(h.lcm.frames, base_frames);
  EXPECT_EQ(h.udp.frames, base_frames);
  EXPECT_GT(h.source.bytes_per_s, 100.0);  // simulated time: the base's ~1 kB/s
  for (int id = 1; id <= 3; ++id) {
    // Each frame reached the receiver once although it came on both links.
    EXPECT_EQ(r.rig.hal(id).rtcm_stats().frames, base_frames) << id;
    EXPECT_EQ(r.agents.at(id)->dedup.stats().duplicates, base_frames) << id;
  }
  std::printf("relay in the loop: %llu frames, %.0f bytes/s, %.2f frames/s (simulated time)\n",
              static_cast<unsigned long long>(base_frames), h.source.bytes_per_s,
              h.source.frames_per_s);
}

TEST(RelayInTheLoop, EitherLinkAloneSufficesBothCutLosesTheFix) {
  RelayInTheLoop r;
  r.ex.run_for(10s);
  ASSERT_TRUE(r.all(hal::FixType::kFixed));
  r.udp_up = false;  // second link down: LCM alone
  r.ex.run_for(20s);
  EXPECT_TRUE(r.all(hal::FixType::kFixed));
  EXPECT_GT(r.core.health().udp.send_failures, 0u);
  r.udp_up = true;
  r.set_lcm(false);  // LCM down: the second link alone
  r.ex.run_for(20s);
  EXPECT_TRUE(r.all(hal::FixType::kFixed));
  r.udp_up = false;  // both down
  r.ex.run_for(10s);
  EXPECT_TRUE(r.all(hal::FixType::kFloat));
  r.udp_up = true;
  r.set_lcm(true);
  r.ex.run_for(10s);
  EXPECT_TRUE(r.all(hal::FixType::kFixed));
}

TEST(RelayInTheLoop, RunsAreDeterministic) {
  const auto run = [] {
    RelayInTheLoop r(5);
    std::vector<std::uint8_t> trace;
    auto sub = subscribe<aerie_msgs::rtcm_t>(r.bus, std::string(channels::kRtcm),
                                             [&](const aerie_msgs::rtcm_t& m, std::string_view) {
                                               const auto b = encode(m);
                                               trace.insert(trace.end(), b.begin(), b.end());
                                             });
    r.ex.run_for(15s);
    const auto h = encode(to_message(r.core.health()));
    trace.insert(trace.end(), h.begin(), h.end());
    return trace;
  };
  const auto a = run();
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, run());
}

}  // namespace
}  // namespace aerie
