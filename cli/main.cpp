// aerie: the operator's command line. Plans, launches and inspects; it is not a node on the bus.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>

#include "coverage/arena.hpp"
#include "coverage/coverage_check.hpp"
#include "coverage/plan_io.hpp"
#include "coverage/planner.hpp"
#include "coverage/polygon.hpp"
#include "protocol/config.hpp"
#include "protocol/signing.hpp"

namespace {

int show_arena(const std::filesystem::path& file) {
  using namespace aerie::coverage;
  const Arena arena = load_arena(file);
  fmt::print("arena {}\n", file.string());
  fmt::print("  enu origin      lat {:.7f}  lon {:.7f}  h {:.1f} m\n", arena.origin.latitude_deg,
             arena.origin.longitude_deg, arena.origin.height_m);
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (const auto& p : arena.boundary.outer) {
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
  fmt::print("  extent          {:.1f} m east x {:.1f} m north\n", xmax - xmin, ymax - ymin);
  fmt::print("  boundary        {} vertices, {} holes, {:.1f} m^2 without the holes\n",
             arena.boundary.outer.size(), arena.boundary.holes.size(), area(arena.boundary));
  fmt::print("  {:<14}  {:>8}  {:>10}\n", "keep-out", "vertices", "area m^2");
  for (const auto& k : arena.keepouts) {
    fmt::print("  {:<14}  {:>8}  {:>10.1f}\n", k.name, k.ring.size(),
               std::abs(signed_area(k.ring)));
  }
  if (arena.dropbox) {
    fmt::print("  drop box        e {:7.2f}  n {:7.2f}\n", arena.dropbox->x(), arena.dropbox->y());
  }
  for (const auto& [agent, p] : arena.launches) {
    fmt::print("  launch agent {:<2} e {:7.2f}  n {:7.2f}\n", agent, p.x(), p.y());
  }
  return 0;
}

struct PlanOptions {
  std::filesystem::path arena;
  std::optional<int> agents;  // unset: one per launch point in the arena, at least 1
  std::vector<double> altitudes;
  aerie::coverage::PlanParams params;
  std::filesystem::path out;
};

// Exit codes: 0 planned, 2 bad input (nothing written), 1 anything else.
int plan(const PlanOptions& o) {
  using namespace aerie::coverage;
  const auto t0 = std::chrono::steady_clock::now();
  const Arena arena = load_arena(o.arena);
  const int n = o.agents.value_or(std::max<int>(1, static_cast<int>(arena.launches.size())));
  const std::vector<AgentSpec> agents = default_agents(arena, n, o.params, o.altitudes);
  const Plan plan = plan_coverage(arena, agents, o.params);
  for (const std::string& w : plan.warnings) fmt::print(stderr, "aerie plan: warning: {}\n", w);
  const auto c0 = std::chrono::steady_clock::now();
  PlanFigures figures;
  figures.coverage_ratio = coverage_ratio(plan.area, plan_swaths(plan));
  figures.check_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - c0).count();
  const auto problems = validate_plan(plan, flyable_space(arena));
  fmt::print("plan {}  ({} MAVs, fov {:.0f} deg, overlap {:.2f}, {:.1f} m/s, {:.1f} m/s^2)\n",
             o.arena.string(), n, o.params.fov_deg, o.params.overlap, o.params.kinematics.speed,
             o.params.kinematics.acceleration);
  fmt::print("  decomposition: {}; shared by {}\n", plan.decomposition, plan.strategy);
  fmt::print("  {:>3}  {:>6}  {:>6}  {:>9}  {:>6}  {:>8}  {:>8}  {:>8}  {:>8}  {:>7}\n", "MAV",
             "alt m", "swath", "area m^2", "sweeps", "length m", "time s", "sweep m", "sweep s",
             "regions");
  double area = 0;
  int sweeps = 0;
  for (const AgentPlan& a : plan.agents) {
    fmt::print(
        "  {:>3}  {:>6.1f}  {:>6.2f}  {:>9.1f}  {:>6}  {:>8.1f}  {:>8.1f}  {:>8.1f}  {:>8.1f}  "
        "{:>7}\n",
        a.id, a.altitude_m, a.swath_m, a.area_m2, a.sweeps, a.length_m, a.time_s, a.sweep_length_m,
        a.sweep_time_s, a.regions.size());
    area += a.area_m2;
    sweeps += a.sweeps;
  }
  fmt::print("  {:>3}  {:>6}  {:>6}  {:>9.1f}  {:>6}  {:>8.1f}  {:>8}  {:>8.1f}\n", "all", "", "",
             area, sweeps, plan.total_length_m, "", plan.total_sweep_length_m);
  fmt::print("  free area {:.1f} m^2, makespan {:.1f} s, imbalance {:.3f}, coverage {:.4f}\n",
             plan.area.area_m2, plan.makespan_s, plan.imbalance, figures.coverage_ratio);
  fmt::print("  planning {:.1f} ms, coverage check {:.1f} ms\n", plan.planning_ms,
             figures.check_ms);
  for (const std::string& p : problems) fmt::print(stderr, "aerie plan: INVALID: {}\n", p);
  if (!o.out.empty()) {
    write_plan(o.out, plan, figures, arena, o.params);
    fmt::print("  wrote plan.json, plan.geojson, plan.svg and {} .plan files to {}\n",
               plan.agents.size(), o.out.string());
  }
  (void)t0;
  return problems.empty() ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"aerie: operator command line of the Aerie ground station"};
  app.require_subcommand(1);

  std::filesystem::path arena_file;
  auto* arena = app.add_subcommand("arena", "read an arena file and print it in the enu frame");
  arena->add_option("ARENA", arena_file, "arena GeoJSON file")
      ->required()
      ->check(CLI::ExistingFile);

  std::filesystem::path key_file;
  int key_id = 1;
  bool force = false;
  auto* keygen = app.add_subcommand("keygen", "write a new random signing key file (mode 0600)");
  keygen->add_option("FILE", key_file, "key file to write")->required();
  keygen->add_option("--id", key_id, "key id")->check(CLI::PositiveNumber)->capture_default_str();
  keygen->add_flag("--force", force, "replace an existing file");

  PlanOptions po;
  auto* plan_cmd = app.add_subcommand("plan", "plan the coverage of an arena by N MAVs");
  plan_cmd->add_option("ARENA", po.arena, "arena file (GeoJSON, or YAML: see README)")->required();
  plan_cmd->add_option("--agents,-n", po.agents,
                       "number of MAVs 1..16 (default: one per launch point)");
  plan_cmd->add_option("--altitude", po.altitudes,
                       "altitude [m]: one value (then + --altitude-step per MAV) or one per MAV");
  plan_cmd->add_option("--altitude-step", po.params.altitude_step_m, "altitude added per MAV [m]")
      ->capture_default_str();
  plan_cmd->add_option("--fov", po.params.fov_deg, "camera lateral field of view [deg]")
      ->capture_default_str();
  plan_cmd
      ->add_option("--aspect", po.params.aspect,
                   "camera footprint length along track / width across track, (0, 1]")
      ->capture_default_str();
  plan_cmd->add_option("--overlap", po.params.overlap, "view overlap between sweeps, 0..1")
      ->capture_default_str();
  plan_cmd->add_option("--speed", po.params.kinematics.speed, "speed limit [m/s]")
      ->capture_default_str();
  plan_cmd->add_option("--accel", po.params.kinematics.acceleration, "acceleration limit [m/s^2]")
      ->capture_default_str();
  plan_cmd->add_option("--out,-o", po.out,
                       "directory for plan.json, plan.geojson, plan.svg, *.plan");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    fmt::print(stderr, "aerie: {} (see --help)\n", e.what());
    return 2;
  }
  try {
    if (plan_cmd->parsed()) {
      try {
        return plan(po);
      } catch (const aerie::coverage::ArenaError& e) {
        fmt::print(stderr, "aerie plan: {}\n", e.what());
        return 2;
      } catch (const aerie::coverage::PlanError& e) {
        fmt::print(stderr, "aerie plan: {}\n", e.what());
        return 2;
      } catch (const aerie::ConfigError& e) {
        fmt::print(stderr, "aerie plan: {}\n", e.what());
        return 2;
      }
    }
    if (arena->parsed()) return show_arena(arena_file);
    if (keygen->parsed()) {
      if (std::filesystem::exists(key_file) && !force) {
        fmt::print(stderr, "aerie keygen: {} exists; pass --force to replace it\n",
                   key_file.string());
        return 1;
      }
      aerie::write_keys(key_file, {aerie::generate_key(key_id)});
      fmt::print("wrote key {} to {}\n", key_id, key_file.string());
      return 0;
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie: {}\n", e.what());
    return 1;
  }
  return 0;
}
