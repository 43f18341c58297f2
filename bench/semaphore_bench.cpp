// Cost of the drop-box lease server's reactions, as the ground station pays them: a request
// that is granted (decode, verify, enqueue, the grant's synchronous=FULL commit, sign and send
// the grant), a retried request from a waiting agent (no database write), and a release. The
// request bytes are made outside the timed part, so the figures are the server's alone. The
// database lives in the system temp directory: the grant figure is dominated by its fsync.
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <optional>

#include <spdlog/spdlog.h>

#include "aerie_msgs/dropbox_release_t.hpp"
#include "aerie_msgs/dropbox_request_t.hpp"
#include "aerie_msgs/header_t.hpp"
#include "protocol/channels.hpp"
#include "protocol/codec.hpp"
#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "protocol/signing.hpp"
#include "protocol/simulation_keys.hpp"
#include "semaphore/lease_server.hpp"

namespace {

using namespace std::chrono_literals;
using aerie::Time;

aerie::PrivateKey key_for(std::int32_t id) { return aerie::simulation_key(id); }

// A server on a fresh database, and signed agent messages made on demand.
struct Rig {
  Rig()
      : dir(std::filesystem::temp_directory_path() /
            ("aerie_semaphore_bench_" + std::to_string(::getpid()))),
        ex(Time{} + 1'700'000'000s),
        bus(ex),
        gs_signer(aerie_msgs::header_t::GROUND_STATION,
                  key_for(aerie_msgs::header_t::GROUND_STATION)),
        verifier(aerie::simulation_roster({1, 2})) {
    spdlog::set_level(spdlog::level::warn);  // the per-grant info line is not what is measured
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    aerie::LeaseServerOptions o;
    o.database = dir / "semaphore.db";
    server.emplace(bus, ex, gs_signer, verifier, o);
    ex.run_until(ex.now());
  }
  ~Rig() {
    server.reset();
    std::filesystem::remove_all(dir);
  }

  template <class T>
  std::vector<std::uint8_t> sign(T m, std::int32_t agent) {
    m.header.utime = aerie::to_utime(ex.now());
    m.header.sender = agent;
    m.header.seq = ++seq[agent];
    aerie::Signer(agent, key_for(agent)).sign(m);
    return aerie::encode(m);
  }
  std::vector<std::uint8_t> request(std::int32_t agent, std::int64_t id) {
    aerie_msgs::dropbox_request_t r{};
    r.agent_id = agent;
    r.request_id = id;
    return sign(r, agent);
  }
  std::vector<std::uint8_t> release(std::int32_t agent, std::int64_t token) {
    aerie_msgs::dropbox_release_t r{};
    r.agent_id = agent;
    r.fencing_token = token;
    return sign(r, agent);
  }
  void deliver(std::string_view channel, const std::vector<std::uint8_t>& bytes) {
    bus.publish(channel, bytes);
    ex.run_until(ex.now());  // the reactions due now; not the lease's expiry timer
  }

  std::filesystem::path dir;
  aerie::LockstepExecutor ex;
  aerie::InProcessBus bus;
  aerie::Signer gs_signer;
  aerie::Verifier verifier;
  std::optional<aerie::LeaseServer> server;
  std::map<std::int32_t, std::int64_t> seq;
};

void BM_RequestToGrant(benchmark::State& state) {
  Rig rig;
  std::int64_t id = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const auto req = rig.request(1, ++id);
    state.ResumeTiming();
    rig.deliver(aerie::channels::kDropboxRequest, req);
    state.PauseTiming();
    if (!rig.server->holder()) {
      state.SkipWithError("not granted");
      break;
    }
    rig.deliver(aerie::channels::kDropboxRelease, rig.release(1, rig.server->holder()->token));
    state.ResumeTiming();
  }
}
BENCHMARK(BM_RequestToGrant)->Unit(benchmark::kMicrosecond);

void BM_RetriedRequestWhileQueued(benchmark::State& state) {
  Rig rig;
  rig.deliver(aerie::channels::kDropboxRequest, rig.request(1, 1));  // 1 holds the box
  for (auto _ : state) {
    state.PauseTiming();
    const auto req = rig.request(2, 1);  // 2 waits, and asks again
    state.ResumeTiming();
    rig.deliver(aerie::channels::kDropboxRequest, req);
  }
  if (rig.server->queue().size() != 1) state.SkipWithError("queued more than once");
}
BENCHMARK(BM_RetriedRequestWhileQueued)->Unit(benchmark::kMicrosecond);

void BM_Release(benchmark::State& state) {
  Rig rig;
  std::int64_t id = 0;
  for (auto _ : state) {
    state.PauseTiming();
    rig.deliver(aerie::channels::kDropboxRequest, rig.request(1, ++id));
    if (!rig.server->holder()) {
      state.SkipWithError("not granted");
      break;
    }
    const auto rel = rig.release(1, rig.server->holder()->token);
    state.ResumeTiming();
    rig.deliver(aerie::channels::kDropboxRelease, rel);
  }
}
BENCHMARK(BM_Release)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
