#include "groundstation/fleet_config.hpp"

#include <map>

#include "protocol/config.hpp"

namespace aerie {

namespace {

void positive(const Config& c, std::string_view key, double v) {
  if (!(v > 0)) throw c.error(key, "must be positive");
}

FleetConfig from_config(const Config& cfg) {
  FleetConfig f;
  f.source = cfg.source();
  coverage::PlanParams& p = f.params;
  if (auto cam = cfg.child_if("camera")) {
    p.fov_deg = cam->get_or<double>("fov_deg", p.fov_deg);
    if (!(p.fov_deg > 0 && p.fov_deg < 180)) throw cam->error("fov_deg", "must be in (0, 180)");
    p.aspect = cam->get_or<double>("aspect", p.aspect);
    if (!(p.aspect > 0 && p.aspect <= 1)) throw cam->error("aspect", "must be in (0, 1]");
    p.overlap = cam->get_or<double>("overlap", p.overlap);
    if (!(p.overlap >= 0 && p.overlap < 1)) throw cam->error("overlap", "must be in [0, 1)");
  }
  p.kinematics.speed = cfg.get_or<double>("speed_mps", p.kinematics.speed);
  positive(cfg, "speed_mps", p.kinematics.speed);
  p.kinematics.acceleration = cfg.get_or<double>("acceleration_mps2", p.kinematics.acceleration);
  positive(cfg, "acceleration_mps2", p.kinematics.acceleration);
  p.altitude_m = cfg.get_or<double>("altitude_m", p.altitude_m);
  positive(cfg, "altitude_m", p.altitude_m);
  p.altitude_step_m = cfg.get_or<double>("altitude_step_m", p.altitude_step_m);
  if (!(p.altitude_step_m >= 0)) throw cfg.error("altitude_step_m", "must not be negative");

  const std::vector<Config> agents = cfg.children("agents");
  if (agents.empty()) throw cfg.error("agents", "needs at least one agent");
  std::map<int, std::size_t> seen;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const Config& a = agents[i];
    FleetAgent agent;
    agent.id = a.get<int>("id");
    if (agent.id < 1 || agent.id > 999) throw a.error("id", "must be in 1..999");
    if (auto [it, fresh] = seen.emplace(agent.id, i); !fresh) {
      throw a.error("id", "duplicate agent id " + std::to_string(agent.id) + " (also agents[" +
                              std::to_string(it->second) + "])");
    }
    if (a.has("altitude_m")) {
      agent.altitude_m = a.get<double>("altitude_m");
      positive(a, "altitude_m", *agent.altitude_m);
    }
    if (auto l = a.child_if("launch")) {
      const bool enu = l->has("east") || l->has("north");
      const bool geo = l->has("latitude") || l->has("longitude");
      if (enu == geo) {
        throw a.error("launch", "give either east and north [m] or latitude and longitude [deg]");
      }
      if (enu) {
        agent.launch_enu = coverage::Point(l->get<double>("east"), l->get<double>("north"));
      } else {
        Geodetic g;
        g.latitude_deg = l->get<double>("latitude");
        g.longitude_deg = l->get<double>("longitude");
        if (!(g.latitude_deg >= -90 && g.latitude_deg <= 90))
          throw l->error("latitude", "must be in -90..90");
        if (!(g.longitude_deg >= -180 && g.longitude_deg <= 180))
          throw l->error("longitude", "must be in -180..180");
        agent.launch_wgs84 = g;
      }
    }
    f.agents.push_back(agent);
  }
  if (auto pts = cfg.child_if("points")) f.points = PointsTable::from_config(*pts);
  if (auto t = cfg.child_if("platform_track")) {
    PlatformTrack track{{t->get<double>("east"), t->get<double>("north")},
                        t->get<double>("heading_deg")};
    if (!track.centre.allFinite()) throw t->error("east", "east and north must be finite");
    if (!(std::abs(track.heading_deg) <= 360))
      throw t->error("heading_deg", "must be in -360..360");
    f.platform_track = track;
  }
  f.roster = Roster::from_config(cfg);
  cfg.reject_unknown();
  return f;
}

}  // namespace

std::vector<params::Spec> fleet_keys() {
  const coverage::PlanParams d;
  const auto n = params::format_number;
  return {
      {"camera.fov_deg", "real", "deg", n(d.fov_deg), "(0, 180)",
       "Lateral field of view of the nadir camera."},
      {"camera.aspect", "real", "-", n(d.aspect), "(0, 1]",
       "Footprint length along track over its width across track."},
      {"camera.overlap", "real", "-", n(d.overlap), "[0, 1)",
       "View overlap between neighbouring sweeps."},
      {"speed_mps", "real", "m/s", n(d.kinematics.speed), "> 0", "Cruise speed of every MAV."},
      {"acceleration_mps2", "real", "m/s^2", n(d.kinematics.acceleration), "> 0",
       "Acceleration limit of every MAV."},
      {"altitude_m", "real", "m", n(d.altitude_m), "> 0",
       "Altitude of the first agent that gives none."},
      {"altitude_step_m", "real", "m", n(d.altitude_step_m), ">= 0",
       "Added per agent in the list to the default altitude, so agents fly at distinct heights."},
      {"agents", "list", "-", "", "at least one", "The MAVs of the fleet."},
      {"agents[].id", "integer", "-", "", "1 .. 999, unique", "Agent id (required)."},
      {"agents[].altitude_m", "real", "m", "", "> 0", "Its altitude above the enu origin."},
      {"agents[].launch.east", "real", "m", "", "any",
       "Launch point east in enu (with north; else the arena's launch point of the id)."},
      {"agents[].launch.north", "real", "m", "", "any", "Launch point north in enu."},
      {"agents[].launch.latitude", "real", "deg", "", "-90 .. 90",
       "Launch point latitude, WGS84 (with longitude, instead of east and north)."},
      {"agents[].launch.longitude", "real", "deg", "", "-180 .. 180",
       "Launch point longitude, WGS84."},
      {"points.red", "integer", "-", "1", "0 .. 1000", "Points per delivered red object."},
      {"points.green", "integer", "-", "2", "0 .. 1000", "Points per delivered green object."},
      {"points.blue", "integer", "-", "4", "0 .. 1000", "Points per delivered blue object."},
      {"points.yellow", "integer", "-", "4", "0 .. 1000",
       "Points per delivered yellow (moving) object."},
      {"points.orange", "integer", "-", "0", "0 .. 1000",
       "Points per delivered orange (large) object."},
      {"platform_track.east", "real", "m", "", "any",
       "Challenge 1: the platform track's crossing point in enu (with north and heading_deg; "
       "given, every mission is to land on the platform)."},
      {"platform_track.north", "real", "m", "", "any", "Its north coordinate."},
      {"platform_track.heading_deg", "real", "deg", "", "-360 .. 360",
       "The line through the track's circle centres, counter-clockwise from east."},
      {"nodes", "list", "-", "", "at least one",
       "The roster: every node that signs on the bus (needed by every daemon)."},
      {"nodes[].id", "integer", "-", "", "agent 1 .. 999; 1000, 1001, 1002",
       "Node id: an agent id, or the ground station's, simulator's, operator's."},
      {"nodes[].role", "string", "-", "", "agent, ground_station, simulator, operator",
       "What the node may send (protocol/message_policy.hpp)."},
      {"nodes[].public_key", "string", "-", "", "64 hex digits",
       "Its Ed25519 public key, as aerie keygen prints it."},
  };
}

FleetConfig load_fleet(const std::filesystem::path& file) {
  return from_config(Config::load(file));
}

FleetConfig parse_fleet(const std::string& text, const std::string& source) {
  return from_config(Config::parse(text, source));
}

std::vector<coverage::AgentSpec> agent_specs(const FleetConfig& fleet,
                                             const coverage::Arena& arena) {
  // default_agents gives the shared default launch point (and checks the count).
  coverage::Arena no_launches = arena;
  no_launches.launches.clear();
  const std::vector<coverage::AgentSpec> defaults =
      coverage::default_agents(no_launches, 1, fleet.params);
  const LocalFrame frame(arena.origin);
  std::vector<coverage::AgentSpec> out;
  for (std::size_t i = 0; i < fleet.agents.size(); ++i) {
    const FleetAgent& a = fleet.agents[i];
    coverage::AgentSpec s;
    s.id = a.id;
    s.altitude_m = a.altitude_m.value_or(fleet.params.altitude_m +
                                         static_cast<double>(i) * fleet.params.altitude_step_m);
    if (a.launch_enu) {
      s.launch = *a.launch_enu;
    } else if (a.launch_wgs84) {
      Geodetic g = *a.launch_wgs84;
      g.height_m = arena.origin.height_m;
      const Eigen::Vector3d e = frame.to_enu(g);
      s.launch = coverage::Point(e.x(), e.y());
    } else if (auto it = arena.launches.find(a.id); it != arena.launches.end()) {
      s.launch = it->second;
    } else {
      s.launch = defaults.front().launch;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace aerie
