// The safety test of the drop-box semaphore: several clients hammer the server through a bus
// that loses, delays and duplicates messages; clients crash and restart, the server restarts on
// its database. Two MAVs must never hold the box at once, judged both from the server's grant
// log and from the intervals in which the clients believed they held it.
#include <gtest/gtest.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <random>
#include <tuple>

#include "protocol/inprocess_bus.hpp"
#include "protocol/lockstep_executor.hpp"
#include "semaphore/lease_client.hpp"
#include "semaphore/lease_server.hpp"
#include "tests/semaphore/fault_bus.hpp"
#include "tests/semaphore/semaphore_fixture.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;

constexpr std::int32_t kGs = aerie_msgs::header_t::GROUND_STATION;

struct Scenario {
  std::uint64_t seed = 1;
  int agents = 6;
  Duration duration = 30min;
  testing::Faults faults{0.10, 0.02, 300ms};
  double crash_per_s = 0.002;  // per agent and simulated second
  double stall = 0.05;         // chance a holder never releases (the lease must run out)
  // (down at, down for): the ground station goes away and comes back on the same database.
  std::vector<std::pair<Duration, Duration>> server_outages{
      {7min, 3s}, {13min + 30s, 12s}, {22min, 1s}};
};

struct Interval {
  std::int32_t agent;
  std::int64_t token;
  Time start;
  Time end;
};

struct Outcome {
  std::vector<GrantRecord> grants;
  std::vector<Interval> held;  // client-believed holding intervals
  int max_concurrent = 0;      // most clients holding() at one sampled instant
  std::uint64_t releases = 0, expiries = 0, unreachable = 0, crashes = 0, server_restarts = 0;
  std::uint64_t drops_done = 0, lost = 0;
};

// One MAV's delivery loop around a LeaseClient: explore, ask for the box, drop, release.
class SimAgent {
 public:
  SimAgent(Bus& bus, LockstepExecutor& ex, std::int32_t id, const Scenario& sc, Outcome& out)
      : bus_(bus), ex_(ex), id_(id), sc_(sc), out_(out), rng_(sc.seed * 1000 + id) {
    boot();
    crash_tick_ = ex_.every(1s, [this] { maybe_crash(); });
  }
  ~SimAgent() { leave_holding(); }

  bool holding() const { return client_ && client_->holding(); }

 private:
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }

  void boot() {
    signer_.emplace(id_, testing::key_for(id_));
    verifier_.emplace(testing::fleet_roster(sc_.agents));
    client_.emplace(bus_, ex_, id_, *signer_, *verifier_);
    client_->on_state_change([this](LeaseState s) { on_state(s); });
    explore();
  }

  void explore() {
    next_ = ex_.after(from_seconds(uniform(5, 60)), [this] { client_->request(); });
  }

  void on_state(LeaseState s) {
    if (s == LeaseState::kHolding) {
      start_ = ex_.now();
      token_ = client_->token();
      const double drop_s = uniform(0, 1) < sc_.stall ? 40.0 : uniform(1, 8);
      next_ = ex_.after(from_seconds(drop_s), [this] {
        if (client_->holding()) {
          ++out_.drops_done;
          client_->release();
        }
      });
      return;
    }
    leave_holding();
    if (s == LeaseState::kIdle) {
      explore();
    } else if (s == LeaseState::kUnreachable) {
      ++out_.unreachable;  // drops in the dropping zone instead
      explore();
    }
  }

  void leave_holding() {
    if (start_) {
      out_.held.push_back(Interval{id_, token_, *start_, ex_.now()});
      start_.reset();
    }
  }

  void maybe_crash() {
    if (!client_ || uniform(0, 1) >= sc_.crash_per_s) return;
    ++out_.crashes;
    leave_holding();
    next_.reset();
    client_.reset();
    verifier_.reset();
    next_ = ex_.after(from_seconds(uniform(2, 30)), [this] { boot(); });
  }

  Bus& bus_;
  LockstepExecutor& ex_;
  std::int32_t id_;
  const Scenario& sc_;
  Outcome& out_;
  std::mt19937_64 rng_;
  std::optional<Signer> signer_;
  std::optional<Verifier> verifier_;
  std::optional<LeaseClient> client_;
  std::optional<Time> start_;
  std::int64_t token_ = 0;
  TimerHandle next_;
  TimerHandle crash_tick_;
};

Outcome run_scenario(const Scenario& sc, const std::filesystem::path& db) {
  const Time t0 = Time{} + 1'700'000'000s;
  LockstepExecutor ex(t0);
  InProcessBus inner(ex);
  testing::FaultBus bus(inner, ex, sc.faults, sc.seed);
  Outcome out;
  const Signer gs_signer(kGs, testing::key_for(kGs));
  std::optional<Verifier> gs_verifier;
  std::optional<LeaseServer> server;
  LeaseServerStats total;
  auto start_server = [&] {
    gs_verifier.emplace(testing::fleet_roster(sc.agents));
    LeaseServerOptions o;
    o.database = db;
    server.emplace(bus, ex, gs_signer, *gs_verifier, o);
  };
  auto stop_server = [&] {
    total.releases += server->stats().releases;
    total.expiries += server->stats().expiries;
    server.reset();
  };
  start_server();
  std::vector<TimerHandle> outages;
  for (const auto& [at, gap] : sc.server_outages) {
    outages.push_back(ex.after(at, [&, gap = gap] {
      stop_server();
      outages.push_back(ex.after(gap, [&] {
        ++out.server_restarts;
        start_server();
      }));
    }));
  }
  std::vector<std::unique_ptr<SimAgent>> agents;
  for (int i = 1; i <= sc.agents; ++i) {
    agents.push_back(std::make_unique<SimAgent>(bus, ex, i, sc, out));
  }
  auto check = ex.every(100ms, [&] {
    int n = 0;
    for (const auto& a : agents) n += a->holding() ? 1 : 0;
    out.max_concurrent = std::max(out.max_concurrent, n);
  });
  ex.run_until(t0 + sc.duration);
  check.reset();
  agents.clear();  // closes the intervals still open
  out.grants = server->store().grants();
  stop_server();
  out.releases = total.releases;
  out.expiries = total.expiries;
  out.lost = bus.lost();
  return out;
}

class SemaphoreHammer : public ::testing::Test {
 protected:
  SemaphoreHammer() : level_(spdlog::get_level()) { spdlog::set_level(spdlog::level::err); }
  ~SemaphoreHammer() override { spdlog::set_level(level_); }
  testing::TempDir dir;
  spdlog::level::level_enum level_;
};

class SemaphoreHammerSeeds : public SemaphoreHammer,
                             public ::testing::WithParamInterface<std::uint64_t> {};

TEST_P(SemaphoreHammerSeeds, NeverTwoHoldersUnderLossCrashesAndRestarts) {
  Scenario sc;
  sc.seed = GetParam();
  const Outcome out = run_scenario(sc, dir.path() / "hammer.db");
  const Duration margin = LeaseClientOptions{}.safety_margin;

  // The server's grant log: tokens 1, 2, 3, ... and leases that never overlap.
  ASSERT_GT(out.grants.size(), 100u);
  for (std::size_t i = 0; i < out.grants.size(); ++i) {
    const GrantRecord& g = out.grants[i];
    EXPECT_EQ(g.lease.token, static_cast<std::int64_t>(i + 1));
    if (i + 1 < out.grants.size()) {
      ASSERT_TRUE(g.ended) << "lease " << g.lease.token << " never ended but a later one exists";
      EXPECT_GE(out.grants[i + 1].lease.granted, *g.ended)
          << "leases " << g.lease.token << " and " << g.lease.token + 1;
      EXPECT_LE(*g.ended, g.lease.expiry + sc.server_outages[1].second);
    }
  }

  // The clients' beliefs: intervals that never overlap, each inside its server lease.
  auto held = out.held;
  std::sort(held.begin(), held.end(),
            [](const Interval& a, const Interval& b) { return a.start < b.start; });
  ASSERT_GT(held.size(), 100u);
  for (std::size_t i = 0; i < held.size(); ++i) {
    const Interval& h = held[i];
    if (i > 0) {
      EXPECT_GE(h.start, held[i - 1].end)
          << "agents " << held[i - 1].agent << " and " << h.agent << " both held the box";
    }
    ASSERT_GE(h.token, 1);
    ASSERT_LE(h.token, static_cast<std::int64_t>(out.grants.size()));
    const GrantRecord& g = out.grants[static_cast<std::size_t>(h.token - 1)];
    EXPECT_EQ(g.lease.agent_id, h.agent);
    EXPECT_GE(h.start, g.lease.granted);
    EXPECT_LE(h.end, g.lease.expiry - margin);
    if (g.ended) {
      EXPECT_LE(h.end, *g.ended);
    }
  }
  EXPECT_LE(out.max_concurrent, 1);

  // And the run exercised what it claims to.
  EXPECT_GT(out.releases, 50u);
  EXPECT_GT(out.expiries, 5u);
  EXPECT_GT(out.crashes, 3u);
  EXPECT_GT(out.unreachable, 0u);
  EXPECT_EQ(out.server_restarts, 3u);
  EXPECT_GT(out.lost, 100u);
  std::printf(
      "hammer: %zu grants, %zu client holds, %llu drops, %llu releases, %llu expiries, "
      "%llu client crashes, %llu unreachable, %llu server restarts, %llu lost\n",
      out.grants.size(), out.held.size(), static_cast<unsigned long long>(out.drops_done),
      static_cast<unsigned long long>(out.releases), static_cast<unsigned long long>(out.expiries),
      static_cast<unsigned long long>(out.crashes),
      static_cast<unsigned long long>(out.unreachable),
      static_cast<unsigned long long>(out.server_restarts),
      static_cast<unsigned long long>(out.lost));
}

INSTANTIATE_TEST_SUITE_P(Seeds, SemaphoreHammerSeeds, ::testing::Range<std::uint64_t>(1, 6));

using LogRow = std::tuple<std::int64_t, std::int32_t, std::int64_t, std::int64_t, std::int64_t,
                          std::int64_t, std::string>;
std::vector<LogRow> log_of(const Outcome& o) {
  std::vector<LogRow> rows;
  for (const GrantRecord& g : o.grants) {
    rows.emplace_back(g.lease.token, g.lease.agent_id, g.lease.request_id,
                      to_utime(g.lease.granted), to_utime(g.lease.expiry),
                      g.ended ? to_utime(*g.ended) : -1, g.end_reason);
  }
  return rows;
}

TEST_F(SemaphoreHammer, SameSeedSameGrantLog) {
  Scenario sc;
  sc.seed = 7;
  sc.duration = 8min;
  sc.server_outages = {{3min, 4s}};
  const auto a = log_of(run_scenario(sc, dir.path() / "a.db"));
  const auto b = log_of(run_scenario(sc, dir.path() / "b.db"));
  ASSERT_GT(a.size(), 10u);
  EXPECT_EQ(a, b);
  sc.seed = 8;
  const auto c = log_of(run_scenario(sc, dir.path() / "c.db"));
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace aerie
