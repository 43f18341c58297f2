// Picks flown on the real World and SimHal in lockstep: one agent (camera, detector, tracker,
// target choice, servo, gripper) on a simulated MAV with the scenario's wind and gusts, sent by
// the real ground station; a single small disc, static or moving at 5 km/h on a random heading,
// is put a few metres ahead of the exploring MAV once it is well inside the arena. Each attempt
// runs until the agent leaves PICKUP. Servoing: the magnet touched the disc (the simulator's PICKUP
// / PICKUP_FAILED events); gripping: the disc held after the lift (the agent in DROPOFF with the
// world's MAV carrying it). Only the test reads ground truth.
//
// ctest runs 10 attempts; the 100 of the figures:
//   build/bin/pick_flight_test --gtest_also_run_disabled_tests --gtest_filter='*Hundred*'
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <map>
#include <random>
#include <string>

#include <fmt/format.h>

#include "aerie_msgs/body_state_t.hpp"
#include "aerie_msgs/mission_state_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"
#include "coverage/arena.hpp"
#include "groundstation/fleet_config.hpp"
#include "sil/lockstep_mission.hpp"

namespace aerie {
namespace {

using namespace std::chrono_literals;
using aerie_msgs::mission_state_t;
using K = aerie_msgs::sim_event_kind_t;

const char* const kArena = AERIE_SOURCE_DIR "/deploy/arenas/mbzirc_ch3.yaml";
const char* const kFleet = AERIE_SOURCE_DIR "/deploy/fleets/mbzirc3.yaml";
const char* const kScenario = AERIE_SOURCE_DIR "/deploy/scenarios/ch3.yaml";

struct Outcome {
  bool attempted = false;  // the agent entered PICKUP
  bool touched = false;    // the magnet touched the disc
  bool held = false;       // the disc held after the lift
  double offset_m = -1;    // [m] pad to disc centre at the first touch (world truth)
  std::string cause;       // why an attempt did not end with the disc held (empty if held)
  std::string detail;
  std::string trace;  // the pick's last state seen while it ran
};

Outcome fly_attempt(std::uint64_t seed, bool moving) {
  sim::Scenario s = sim::Scenario::load(kScenario);
  s.seed = seed;
  s.mavs.resize(1);
  s.objects.static_count = moving ? 0 : 1;
  s.objects.moving_count = moving ? 1 : 0;
  s.objects.large_count = 0;
  std::mt19937_64 rng(seed * 7919 + (moving ? 1 : 0));
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  // The scenario's wind (2.2 m/s, gusts 1 m/s) from a random direction.
  const double wind = s.wind.mean_mps.head<2>().norm(), wind_dir = angle(rng);
  s.wind.mean_mps = Eigen::Vector3d(wind * std::cos(wind_dir), wind * std::sin(wind_dir), 0);
  sil::LockstepMissionOptions options;
  options.agent.targets.enabled = true;
  sil::LockstepMission fleet(s, options);
  // The disc waits far outside the arena, still, until it is put ahead of the exploring MAV: a
  // MAV taking off or flying in must not find and pick it where the scenario dropped it.
  for (sim::ObjectState& o : fleet.world().objects())
    if (o.kind == aerie_msgs::body_state_t::KIND_SMALL_OBJECT) {
      o.position.head<2>() = Eigen::Vector2d(0, 500);
      o.moving = false;
    }
  FleetConfig cfg = load_fleet(kFleet);
  cfg.agents.resize(1);
  cfg.agents[0].altitude_m = 5;
  fleet.start_ground_station(coverage::load_arena(kArena), cfg);
  AgentNode& agent = fleet.agent(1);
  Outcome out;
  for (int i = 0; i < 120 && agent.state() != mission_state_t::EXPLORE; ++i)
    fleet.executor().run_for(1s);
  if (agent.state() != mission_state_t::EXPLORE) {
    out.detail = "never explored";
    return out;
  }
  // Where discs lie in a trial: at least 10 m inside the arena's edges (a moving disc turns
  // there) and clear of the landing zone and the dropping zone.
  sim::World& world = fleet.world();
  const sim::MavState& mav = world.mavs()[0];
  auto clear = [&] {
    const Eigen::Vector2d p = mav.position.head<2>();
    return std::abs(p.x()) < 33 && std::abs(p.y()) < 18 && p.norm() > 10 &&
           mav.velocity.head<2>().norm() > 1;
  };
  for (int i = 0; i < 600 && !clear(); ++i) fleet.executor().run_for(200ms);
  if (!clear()) {
    out.detail = "never inside the arena";
    return out;
  }
  // The disc 4-6 m ahead of the MAV, up to 1.5 m to either side.
  Eigen::Vector2d ahead = mav.velocity.head<2>();
  ahead = ahead.norm() > 0.3 ? Eigen::Vector2d(ahead.normalized()) : Eigen::Vector2d(1, 0);
  const Eigen::Vector2d side(-ahead.y(), ahead.x());
  std::uniform_real_distribution<double> along(4, 6), across(-1.5, 1.5);
  sim::ObjectState* disc = nullptr;
  for (sim::ObjectState& o : world.objects())
    if (o.kind == aerie_msgs::body_state_t::KIND_SMALL_OBJECT) disc = &o;
  if (disc == nullptr) {
    out.detail = "no disc in the world";
    return out;
  }
  disc->position.head<2>() = mav.position.head<2>() + ahead * along(rng) + side * across(rng);
  if (moving) {
    disc->moving = true;
    disc->speed = 5.0 / 3.6;
    disc->heading = angle(rng);
  }
  const std::size_t events_before = world.events().size();
  bool picking = false;
  for (int i = 0; i < 1200; ++i) {
    fleet.executor().run_for(100ms);
    if (agent.state() == mission_state_t::PICKUP) {
      picking = true;
      // Where the pick stood, for the report of a failure.
      const pickup::Servo* servo = agent.servo();
      const tracking::Track* t = agent.target() ? agent.objects().track(*agent.target()) : nullptr;
      out.trace = fmt::format(
          "{} target {} unseen {:.1f} s, MAV {:.1f} m over the disc, {:.2f} m beside it, disc "
          "{:.2f} m from its track",
          servo != nullptr ? std::string(name_of(servo->phase())) : "-",
          agent.target() ? *agent.target() : -1,
          t != nullptr ? to_seconds(fleet.executor().now().time_since_epoch()) - t->seen_s : -1.0,
          mav.position.z() - disc->position.z(),
          (mav.position.head<2>() - disc->position.head<2>()).norm(),
          t != nullptr ? (t->position().head<2>() - disc->position.head<2>()).norm() : -1.0);
    }
    if (picking && agent.state() != mission_state_t::PICKUP) break;
  }
  // The simulator's verdicts on the touches: latched, refused (its reason) or lost in flight.
  bool latched = false, dropped = false;
  std::string refused;
  for (std::size_t e = events_before; e < world.events().size(); ++e) {
    const sim::Event& ev = world.events()[e];
    if (ev.kind == K::PICKUP || ev.kind == K::PICKUP_FAILED) {
      if (!out.touched) out.offset_m = ev.value;  // the misalignment the simulator logs
      out.touched = true;
    }
    if (ev.kind == K::PICKUP) latched = true;
    if (ev.kind == K::PICKUP_FAILED) refused = ev.detail;
    if (ev.kind == K::LOST) dropped = true;
  }
  out.attempted = agent.picks().attempts > 0;
  out.held = agent.state() == mission_state_t::DROPOFF && world.mavs()[0].carrying >= 0;
  out.detail = agent.detail();
  const std::string& reason = agent.detail();
  if (out.held) {
    out.cause.clear();
  } else if (!out.attempted) {
    out.cause = "no attempt";
  } else if (agent.state() == mission_state_t::DROPOFF || dropped) {
    out.cause = "slip after lift";
  } else if (reason.find("target lost") != std::string::npos) {
    out.cause = out.touched ? "lost track after a touch" : "lost track";
  } else if (reason.find("time-out") != std::string::npos) {
    out.cause = "time-out";
  } else if (latched) {
    out.cause = "gripped, Hall contact missed";
  } else if (!refused.empty()) {
    out.cause = "touched, not gripped (" + refused.substr(0, refused.find(' ')) + ")";
  } else if (reason.find("not held") != std::string::npos) {
    out.cause = "missed contact";
  } else {
    out.cause = "other";
  }
  EXPECT_EQ(fleet.count_events(K::CRASH), 0) << "seed " << seed;
  return out;
}

struct Tally {
  int runs = 0, attempted = 0, touched = 0, held = 0;
  double worst_offset_m = 0;
  std::map<std::string, int> causes;  // why attempts (and runs without one) did not hold
  void add(const Outcome& o) {
    ++runs;
    attempted += o.attempted;
    touched += o.attempted && o.touched;
    held += o.attempted && o.held;
    if (o.touched) worst_offset_m = std::max(worst_offset_m, o.offset_m);
    if (!o.held) ++causes[o.cause];
  }
  void add(const Tally& t) {
    runs += t.runs;
    attempted += t.attempted;
    touched += t.touched;
    held += t.held;
    worst_offset_m = std::max(worst_offset_m, t.worst_offset_m);
    for (const auto& [c, n] : t.causes) causes[c] += n;
  }
};

struct Tallies {
  Tally still, moving;
  Tally all() const {
    Tally a = still;
    a.add(moving);
    return a;
  }
};

void print(const Tallies& t) {
  auto line = [](const char* what, const Tally& t) {
    std::string causes;
    for (const auto& [c, n] : t.causes)
      causes += fmt::format("{}{} {}", causes.empty() ? "" : ", ", n, c);
    std::printf(
        "%s: %d runs, %d pick attempts, servoing (touched) %d/%d (%.1f %%), gripping (held) %d/%d "
        "(%.1f %%), worst touch offset %.3f m; not held: %s\n",
        what, t.runs, t.attempted, t.touched, t.attempted,
        100.0 * t.touched / std::max(t.attempted, 1), t.held, t.attempted,
        100.0 * t.held / std::max(t.attempted, 1), t.worst_offset_m,
        causes.empty() ? "none" : causes.c_str());
  };
  line("static discs", t.still);
  line("moving discs (5 km/h)", t.moving);
  line("all", t.all());
  std::fflush(stdout);
}

// Attempts on seeds first_seed.. (even offsets static, odd moving), one line each.
Tallies fly(int attempts, std::uint64_t first_seed) {
  Tallies t;
  for (int i = 0; i < attempts; ++i) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(i);
    const bool mv = seed % 2 == 0;
    const Outcome o = fly_attempt(seed, mv);
    (mv ? t.moving : t.still).add(o);
    if (o.held)
      std::printf("  seed %llu %s: held, touch offset %.3f m\n",
                  static_cast<unsigned long long>(seed), mv ? "moving" : "static", o.offset_m);
    else
      std::printf("  seed %llu %s: %s (touched %d; %s; last: %s)\n",
                  static_cast<unsigned long long>(seed), mv ? "moving" : "static", o.cause.c_str(),
                  o.touched, o.detail.c_str(), o.trace.c_str());
    std::fflush(stdout);
  }
  return t;
}

TEST(PickFlight, TenAttemptsOnStaticAndMovingDiscsInWind) {
  const Tallies ts = fly(10, 1);
  print(ts);
  const Tally t = ts.all();
  // A moving disc may drive out of sight before the MAV comes close enough to choose it. The
  // servoing and gripping targets (98 %, 90 %) are measured over the hundred attempts; these ten
  // show the pick works at all: on the simulator's contact-geometry gripper, with delivery and
  // passes on board, seeds 1-10 touch and hold 6 of 8 (agent/pickup/README.md).
  EXPECT_GE(t.attempted, 7);
  EXPECT_GE(t.touched, t.attempted / 2);
  EXPECT_GE(t.held, t.attempted / 2);
}

// The hundred, seeds 1001-1100 in ten blocks of ten (so a subset or gtest's sharding can run
// part of them: --gtest_filter='*Hundred*/3'); the figures over every block that ran, and the
// targets checked once all ten have.
class HundredAttempts : public ::testing::TestWithParam<int> {
 public:
  static void TearDownTestSuite() {
    std::printf("hundred attempts, %d of 10 blocks:\n", blocks_);
    print(total_);
    if (blocks_ < 10) return;
    const Tally t = total_.all();
    EXPECT_GE(t.attempted, 90);
    EXPECT_GE(t.touched, 0.98 * t.attempted);
    EXPECT_GE(t.held, 0.90 * t.attempted);
  }

 protected:
  static inline Tallies total_;
  static inline int blocks_ = 0;
};

TEST_P(HundredAttempts, TenSeeds) {
  const Tallies t = fly(10, 1001 + 10 * static_cast<std::uint64_t>(GetParam()));
  total_.still.add(t.still);
  total_.moving.add(t.moving);
  ++blocks_;
}

INSTANTIATE_TEST_SUITE_P(DISABLED_Block, HundredAttempts, ::testing::Range(0, 10));

}  // namespace
}  // namespace aerie
