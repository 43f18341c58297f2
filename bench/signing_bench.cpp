// What authenticating every message costs: Ed25519 signing and verification (protocol/signing.hpp,
// OpenSSL EVP) of the typical messages, beside HMAC-SHA256 with a pre-shared key over the same
// bytes (the scheme Aerie used before, and MAVLink 2's), and the CPU one second of a fleet's
// traffic takes at the rates the code publishes:
//   each agent signs  odometry 5 Hz (AgentConfig::odometry_period), status 1 Hz, heartbeat 1 Hz;
//              verifies every other agent's odometry (5 Hz each), the ground station's heartbeat
//              (1 Hz; other heartbeats are dropped before verification) and each RTCM frame on
//              both links (the simulated base: 3 MSM7 frames a second; a 1005 every 5 s);
//   the ground station signs its heartbeat (1 Hz) and each RTCM frame twice (LCM and the UDP
//              second link, whose `link` field differs), and verifies every agent's odometry,
//              status and heartbeat.
// BM_*Second/N does exactly one such second of signing and verifying for N MAVs: its time per
// iteration is the CPU per second of flight (1 ms = 0.1 % of a core). The HMAC variant does the
// same number of MAC computations (an HMAC is made and checked the same way).
#include <benchmark/benchmark.h>
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <array>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/command_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"
#include "aerie_msgs/mission_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/rtcm_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"

namespace {

using namespace std::chrono_literals;
using H = aerie_msgs::header_t;
const aerie::Time t0 = aerie::Time{} + 1'760'000'000s;

constexpr double kOdometryHz = 5, kStatusHz = 1, kHeartbeatHz = 1;
constexpr double kRtcmFramesHz = 3;  // the MSM7 frames; the 1005 (0.2 Hz) left out

aerie_msgs::odometry_t odometry(std::int32_t id) {
  aerie_msgs::odometry_t o{};
  o.agent_id = id;
  o.position = {1.0 * id, 2.0, 5};
  o.orientation[0] = 1;
  return o;
}
aerie_msgs::command_t command() {
  aerie_msgs::command_t c{};
  c.target = aerie_msgs::command_t::FLEET;
  c.command_id = 7;
  c.kind.value = aerie_msgs::command_kind_t::START;
  return c;
}
aerie_msgs::mission_t mission() {  // a share of the task arena: about 100 waypoints
  aerie_msgs::mission_t m{};
  m.agent_id = 1;
  m.num_waypoints = 100;
  m.waypoints.resize(100);
  return m;
}
aerie_msgs::rtcm_t rtcm() {  // an MSM7 frame of the simulated base: about 270 bytes
  aerie_msgs::rtcm_t r{};
  r.relay_seq = 1;
  r.frame.assign(270, 0xA5);
  r.length = 270;
  return r;
}
aerie_msgs::agent_status_t status(std::int32_t id) {
  aerie_msgs::agent_status_t s{};
  s.agent_id = id;
  s.detail = "";
  return s;
}
aerie_msgs::heartbeat_t heartbeat(std::int8_t role) {
  aerie_msgs::heartbeat_t hb{};
  hb.role = role;
  return hb;
}

// Stamps and signs as node `signer` would.
template <class T>
T stamped(T m, const aerie::Signer& signer, aerie::Time at) {
  m.header.utime = aerie::to_utime(at);
  m.header.sender = signer.node_id();
  m.header.seq = signer.next_seq<T>();
  signer.sign(m);
  return m;
}

std::array<std::uint8_t, 32> hmac(const std::vector<std::uint8_t>& key,
                                  const std::vector<std::uint8_t>& data) {
  std::array<std::uint8_t, 32> mac{};
  unsigned int len = 0;
  HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()), data.data(), data.size(), mac.data(),
       &len);
  return mac;
}

template <class T>
void sign(benchmark::State& state, T m) {
  const aerie::Signer signer(H::GROUND_STATION, aerie::simulation_key(H::GROUND_STATION));
  m.header.sender = H::GROUND_STATION;
  for (auto _ : state) {
    ++m.header.seq;
    signer.sign(m);
    benchmark::ClobberMemory();
  }
  state.counters["bytes"] = static_cast<double>(aerie::encode(m).size());
}

template <class T>
void verify(benchmark::State& state, T m, std::string_view channel) {
  const aerie::Signer signer(H::GROUND_STATION, aerie::simulation_key(H::GROUND_STATION));
  aerie::Verifier verifier(aerie::simulation_roster({1}));
  // Replay state would refuse the same message twice; each iteration checks a fresh stamp.
  std::vector<T> signed_msgs;
  for (int i = 0; i < 4096; ++i) signed_msgs.push_back(stamped(m, signer, t0 + i * 1us));
  std::size_t i = 0, ok = 0;
  for (auto _ : state) {
    if (i == signed_msgs.size()) {
      state.PauseTiming();
      verifier = aerie::Verifier(aerie::simulation_roster({1}));
      i = 0;
      state.ResumeTiming();
    }
    ok += verifier.verify(signed_msgs[i++], channel, t0).ok();
  }
  if (ok == 0) state.SkipWithError("nothing verified");
}

template <class T>
void mac(benchmark::State& state, T m) {
  const std::vector<std::uint8_t> key(32, 0x5A);
  const std::vector<std::uint8_t> bytes = aerie::encode(m);
  for (auto _ : state) benchmark::DoNotOptimize(hmac(key, bytes));
}

void BM_Ed25519SignOdometry(benchmark::State& s) { sign(s, odometry(1)); }
void BM_Ed25519SignCommand(benchmark::State& s) { sign(s, command()); }
void BM_Ed25519SignMission(benchmark::State& s) { sign(s, mission()); }
void BM_Ed25519SignRtcm(benchmark::State& s) { sign(s, rtcm()); }
void BM_Ed25519VerifyCommand(benchmark::State& s) {
  verify(s, command(), aerie::channels::kCommand);
}
void BM_Ed25519VerifyMission(benchmark::State& s) {
  verify(s, mission(), aerie::channels::mission(1));
}
void BM_Ed25519VerifyRtcm(benchmark::State& s) { verify(s, rtcm(), aerie::channels::kRtcm); }
void BM_HmacSha256Odometry(benchmark::State& s) { mac(s, odometry(1)); }
void BM_HmacSha256Command(benchmark::State& s) { mac(s, command()); }
void BM_HmacSha256Mission(benchmark::State& s) { mac(s, mission()); }
void BM_HmacSha256Rtcm(benchmark::State& s) { mac(s, rtcm()); }
BENCHMARK(BM_Ed25519SignOdometry);
BENCHMARK(BM_Ed25519SignCommand);
BENCHMARK(BM_Ed25519SignMission);
BENCHMARK(BM_Ed25519SignRtcm);
BENCHMARK(BM_Ed25519VerifyCommand);
BENCHMARK(BM_Ed25519VerifyMission);
BENCHMARK(BM_Ed25519VerifyRtcm);
BENCHMARK(BM_HmacSha256Odometry);
BENCHMARK(BM_HmacSha256Command);
BENCHMARK(BM_HmacSha256Mission);
BENCHMARK(BM_HmacSha256Rtcm);

// Odometry verification by an agent, from the other agents (sender in the roster of N).
void BM_Ed25519VerifyOdometry(benchmark::State& state) {
  const aerie::Signer signer(2, aerie::simulation_key(2));
  aerie::Verifier verifier(aerie::simulation_roster({1, 2}));
  std::vector<aerie_msgs::odometry_t> msgs;
  for (int i = 0; i < 4096; ++i) msgs.push_back(stamped(odometry(2), signer, t0 + i * 1us));
  std::size_t i = 0, ok = 0;
  for (auto _ : state) {
    if (i == msgs.size()) {
      state.PauseTiming();
      verifier = aerie::Verifier(aerie::simulation_roster({1, 2}));
      i = 0;
      state.ResumeTiming();
    }
    ok += verifier.verify(msgs[i++], aerie::channels::kOdometry, t0).ok();
  }
  if (ok == 0) state.SkipWithError("nothing verified");
}
BENCHMARK(BM_Ed25519VerifyOdometry);

// The messages one second of a fleet of N brings, pre-signed (a receiver does not sign them).
struct FleetSecond {
  explicit FleetSecond(int n)
      : roster([n] {
          std::vector<std::int32_t> ids;
          for (int id = 1; id <= n; ++id) ids.push_back(id);
          return aerie::simulation_roster(ids);
        }()) {}
  aerie::Roster roster;
};

std::vector<aerie::Signer> agent_signers(int n) {
  std::vector<aerie::Signer> s;
  for (int id = 1; id <= n; ++id) s.emplace_back(id, aerie::simulation_key(id));
  return s;
}

// One second of agent 1's signing and verifying in a fleet of N.
void BM_AgentSecond(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const FleetSecond fleet(n);
  const std::vector<aerie::Signer> agents = agent_signers(n);
  const aerie::Signer gs(H::GROUND_STATION, aerie::simulation_key(H::GROUND_STATION));
  const aerie::Signer& self = agents[0];
  aerie::Time t = t0;
  std::uint64_t verified = 0, signed_count = 0;
  for (auto _ : state) {
    state.PauseTiming();
    aerie::Verifier verifier(fleet.roster);
    std::vector<aerie_msgs::odometry_t> odo;
    for (int k = 0; k < kOdometryHz; ++k)
      for (int id = 2; id <= n; ++id)
        odo.push_back(
            stamped(odometry(id), agents[static_cast<std::size_t>(id - 1)], t + k * 200ms));
    const auto hb = stamped(heartbeat(aerie_msgs::heartbeat_t::ROLE_GROUND_STATION), gs, t);
    std::vector<aerie_msgs::rtcm_t> frames;
    for (int k = 0; k < 2 * kRtcmFramesHz; ++k) frames.push_back(stamped(rtcm(), gs, t + k * 1ms));
    state.ResumeTiming();
    for (const auto& o : odo) verified += verifier.verify(o, aerie::channels::kOdometry, t).ok();
    verified += verifier.verify(hb, aerie::channels::kHeartbeat, t).ok();
    for (const auto& f : frames) verified += verifier.verify(f, aerie::channels::kRtcm, t).ok();
    for (int k = 0; k < kOdometryHz; ++k) benchmark::DoNotOptimize(stamped(odometry(1), self, t));
    for (int k = 0; k < kStatusHz; ++k) benchmark::DoNotOptimize(stamped(status(1), self, t));
    for (int k = 0; k < kHeartbeatHz; ++k)
      benchmark::DoNotOptimize(stamped(heartbeat(aerie_msgs::heartbeat_t::ROLE_AGENT), self, t));
    signed_count += static_cast<std::uint64_t>(kOdometryHz + kStatusHz + kHeartbeatHz);
    t += 1s;
  }
  state.counters["verified_per_s"] =
      static_cast<double>(verified) / static_cast<double>(state.iterations());
  state.counters["signed_per_s"] =
      static_cast<double>(signed_count) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_AgentSecond)->Arg(3)->Arg(100)->Unit(benchmark::kMillisecond);

// One second of the ground station's signing and verifying with N MAVs.
void BM_GroundStationSecond(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const FleetSecond fleet(n);
  const std::vector<aerie::Signer> agents = agent_signers(n);
  const aerie::Signer gs(H::GROUND_STATION, aerie::simulation_key(H::GROUND_STATION));
  aerie::Time t = t0;
  std::uint64_t verified = 0;
  for (auto _ : state) {
    state.PauseTiming();
    aerie::Verifier verifier(fleet.roster);
    std::vector<aerie_msgs::odometry_t> odo;
    std::vector<aerie_msgs::agent_status_t> st;
    std::vector<aerie_msgs::heartbeat_t> hb;
    for (int id = 1; id <= n; ++id) {
      const aerie::Signer& a = agents[static_cast<std::size_t>(id - 1)];
      for (int k = 0; k < kOdometryHz; ++k) odo.push_back(stamped(odometry(id), a, t + k * 200ms));
      st.push_back(stamped(status(id), a, t));
      hb.push_back(stamped(heartbeat(aerie_msgs::heartbeat_t::ROLE_AGENT), a, t));
    }
    state.ResumeTiming();
    for (const auto& o : odo) verified += verifier.verify(o, aerie::channels::kOdometry, t).ok();
    for (const auto& s : st) verified += verifier.verify(s, aerie::channels::kAgentStatus, t).ok();
    for (const auto& h : hb) verified += verifier.verify(h, aerie::channels::kHeartbeat, t).ok();
    benchmark::DoNotOptimize(
        stamped(heartbeat(aerie_msgs::heartbeat_t::ROLE_GROUND_STATION), gs, t));
    for (int k = 0; k < 2 * kRtcmFramesHz; ++k) benchmark::DoNotOptimize(stamped(rtcm(), gs, t));
    t += 1s;
  }
  state.counters["verified_per_s"] =
      static_cast<double>(verified) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_GroundStationSecond)->Arg(3)->Arg(100)->Unit(benchmark::kMillisecond);

// The same seconds with an HMAC per message made or checked (the pre-shared-key baseline).
void hmac_second(benchmark::State& state, bool agent) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<std::uint8_t> key(32, 0x5A);
  const auto odo = aerie::encode(odometry(1)), st = aerie::encode(status(1)),
             hb = aerie::encode(heartbeat(0)), fr = aerie::encode(rtcm());
  for (auto _ : state) {
    if (agent) {
      for (int k = 0; k < kOdometryHz * (n - 1); ++k) benchmark::DoNotOptimize(hmac(key, odo));
      benchmark::DoNotOptimize(hmac(key, hb));
      for (int k = 0; k < 2 * kRtcmFramesHz; ++k) benchmark::DoNotOptimize(hmac(key, fr));
      for (int k = 0; k < kOdometryHz; ++k) benchmark::DoNotOptimize(hmac(key, odo));
      benchmark::DoNotOptimize(hmac(key, st));
      benchmark::DoNotOptimize(hmac(key, hb));
    } else {
      for (int k = 0; k < kOdometryHz * n; ++k) benchmark::DoNotOptimize(hmac(key, odo));
      for (int k = 0; k < n; ++k) benchmark::DoNotOptimize(hmac(key, st));
      for (int k = 0; k < n; ++k) benchmark::DoNotOptimize(hmac(key, hb));
      benchmark::DoNotOptimize(hmac(key, hb));
      for (int k = 0; k < 2 * kRtcmFramesHz; ++k) benchmark::DoNotOptimize(hmac(key, fr));
    }
  }
}
void BM_AgentSecondHmac(benchmark::State& s) { hmac_second(s, true); }
void BM_GroundStationSecondHmac(benchmark::State& s) { hmac_second(s, false); }
BENCHMARK(BM_AgentSecondHmac)->Arg(3)->Arg(100)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_GroundStationSecondHmac)->Arg(3)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
