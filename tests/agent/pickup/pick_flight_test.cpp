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
#include <random>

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
    if (!out.touched) {
      for (std::size_t e = events_before; e < world.events().size(); ++e) {
        const sim::Event& ev = world.events()[e];
        if (ev.kind == K::PICKUP || ev.kind == K::PICKUP_FAILED) {
          out.touched = true;
          out.offset_m = ev.value;  // the misalignment the simulator logs
        }
      }
    }
    if (picking && agent.state() != mission_state_t::PICKUP) break;
  }
  out.attempted = agent.picks().attempts > 0;
  out.held = agent.state() == mission_state_t::DROPOFF && world.mavs()[0].carrying >= 0;
  out.detail = agent.detail();
  EXPECT_EQ(fleet.count_events(K::CRASH), 0) << "seed " << seed;
  return out;
}

struct Tally {
  int runs = 0, attempted = 0, touched = 0, held = 0;
  double worst_offset_m = 0;
  void add(const Outcome& o) {
    ++runs;
    attempted += o.attempted;
    touched += o.attempted && o.touched;
    held += o.attempted && o.held;
    if (o.touched) worst_offset_m = std::max(worst_offset_m, o.offset_m);
  }
};

Tally fly(int attempts, std::uint64_t first_seed) {
  Tally all, still, moving;
  for (int i = 0; i < attempts; ++i) {
    const bool mv = i % 2 == 1;
    const Outcome o = fly_attempt(first_seed + static_cast<std::uint64_t>(i), mv);
    (mv ? moving : still).add(o);
    all.add(o);
    if (!o.held)
      std::printf("  seed %llu %s: attempted %d touched %d held %d (%s; last: %s)\n",
                  static_cast<unsigned long long>(first_seed + i), mv ? "moving" : "static",
                  o.attempted, o.touched, o.held, o.detail.c_str(), o.trace.c_str());
  }
  auto line = [](const char* what, const Tally& t) {
    std::printf(
        "%s: %d runs, %d pick attempts, servoing %d/%d (%.1f %%), gripping %d/%d (%.1f %%), "
        "worst touch offset %.3f m\n",
        what, t.runs, t.attempted, t.touched, t.attempted,
        100.0 * t.touched / std::max(t.attempted, 1), t.held, t.attempted,
        100.0 * t.held / std::max(t.attempted, 1), t.worst_offset_m);
  };
  line("static discs", still);
  line("moving discs (5 km/h)", moving);
  line("all", all);
  return all;
}

TEST(PickFlight, TenAttemptsOnStaticAndMovingDiscsInWind) {
  const Tally t = fly(10, 1);
  // A moving disc may drive out of sight before the MAV comes close enough to choose it. The
  // servoing and gripping targets (98 %, 90 %) are measured over the hundred attempts; these ten
  // show the pick works at all: on the simulator's contact-geometry gripper, with delivery and
  // passes on board, seeds 1-10 touch and hold 6 of 8 (agent/pickup/README.md).
  EXPECT_GE(t.attempted, 7);
  EXPECT_GE(t.touched, t.attempted / 2);
  EXPECT_GE(t.held, t.attempted / 2);
}

TEST(PickFlight, DISABLED_HundredAttempts) {
  const Tally t = fly(100, 1001);
  EXPECT_GE(t.attempted, 90);
  EXPECT_GE(t.touched, 0.98 * t.attempted);
  EXPECT_GE(t.held, 0.90 * t.attempted);
}

}  // namespace
}  // namespace aerie
