#include "coverage/arena.hpp"

#include "protocol/bounded_read.hpp"
#include "protocol/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <sstream>

namespace aerie::coverage {
namespace {

using nlohmann::json;

struct Reader {
  std::string source;

  [[noreturn]] void fail(const std::string& where, const std::string& what) const {
    throw ArenaError(source + ": " + where + (where.empty() ? "" : ": ") + what);
  }

  Geodetic position(const json& p, const std::string& where) const {
    if (!p.is_array() || p.size() < 2 || p.size() > 3) {
      fail(where, "a position must be [longitude, latitude] or [longitude, latitude, height]");
    }
    for (const auto& v : p) {
      if (!v.is_number()) fail(where, "a position holds numbers only");
    }
    Geodetic g{p[1].get<double>(), p[0].get<double>(), p.size() == 3 ? p[2].get<double>() : 0.0};
    if (!(g.longitude_deg >= -180 && g.longitude_deg <= 180)) {
      fail(where, "longitude " + std::to_string(g.longitude_deg) + " is outside -180..180");
    }
    if (!(g.latitude_deg >= -90 && g.latitude_deg <= 90)) {
      fail(where, "latitude " + std::to_string(g.latitude_deg) + " is outside -90..90");
    }
    return g;
  }

  std::vector<Geodetic> ring(const json& r, const std::string& where) const {
    if (!r.is_array()) fail(where, "a ring must be an array of positions");
    std::vector<Geodetic> pts;
    for (std::size_t i = 0; i < r.size(); ++i) {
      pts.push_back(position(r[i], where + ", position " + std::to_string(i)));
    }
    if (pts.size() < 4)
      fail(where, "a ring needs at least 4 positions (3 points and the first again)");
    const Geodetic& a = pts.front();
    const Geodetic& b = pts.back();
    if (a.latitude_deg != b.latitude_deg || a.longitude_deg != b.longitude_deg) {
      fail(where, "the ring is not closed (RFC 7946: the last position repeats the first)");
    }
    pts.pop_back();
    return pts;
  }
};

// obj[key] when obj is an object holding a string there, else "" (json::value() throws for a
// value of another type).
std::string string_at(const json& obj, const char* key) {
  if (!obj.is_object()) return "";
  const auto it = obj.find(key);
  return it != obj.end() && it->is_string() ? it->get<std::string>() : "";
}

std::string describe(std::size_t index, const json& props) {
  std::string s = "feature " + std::to_string(index);
  if (props.is_object() && props.contains("role") && props["role"].is_string()) {
    s += " (" + props["role"].get<std::string>();
    if (props.contains("name") && props["name"].is_string()) {
      s += " '" + props["name"].get<std::string>() + "'";
    }
    s += ")";
  }
  return s;
}

Ring to_enu(const LocalFrame& frame, const std::vector<Geodetic>& pts, bool ccw) {
  Ring ring;
  for (const Geodetic& g : pts) ring.push_back(frame.to_enu(g).head<2>());
  orient(ring, ccw);
  return ring;
}

}  // namespace

Arena parse_arena_geojson(const std::string& text, const std::string& source) {
  Reader rd{source};
  json doc;
  try {
    doc = json::parse(text);
  } catch (const json::exception& e) {  // a syntax error, or a number out of range (406)
    rd.fail("", std::string("not valid JSON: ") + e.what());
  }
  if (!doc.is_object() || string_at(doc, "type") != "FeatureCollection" ||
      !doc.contains("features") || !doc["features"].is_array()) {
    rd.fail("", "expected a GeoJSON FeatureCollection with a \"features\" array");
  }

  struct RawPolygon {
    std::string where;
    std::vector<std::vector<Geodetic>> rings;
  };
  std::optional<RawPolygon> arena;
  std::vector<std::pair<std::string, RawPolygon>> keepouts;
  std::optional<Geodetic> dropbox;
  std::map<int, Geodetic> launches;

  const json& features = doc["features"];
  for (std::size_t i = 0; i < features.size(); ++i) {
    const json& f = features[i];
    const json props = f.is_object() ? f.value("properties", json::object()) : json();
    const std::string where = describe(i, props);
    if (!f.is_object() || string_at(f, "type") != "Feature" || !f.contains("geometry") ||
        !f["geometry"].is_object()) {
      rd.fail(where, "expected a Feature with a geometry");
    }
    if (!props.is_object() || !props.contains("role") || !props["role"].is_string()) {
      rd.fail(where, "properties.role is missing (arena, keepout, dropbox or launch)");
    }
    const std::string role = props["role"];
    const json& geom = f["geometry"];
    const std::string type = string_at(geom, "type");
    if (!geom.contains("coordinates")) rd.fail(where, "geometry has no coordinates");
    const json& coords = geom["coordinates"];
    if (role == "arena" || role == "keepout") {
      if (type != "Polygon") rd.fail(where, "a " + role + " must be a Polygon, not '" + type + "'");
      if (!coords.is_array() || coords.empty()) rd.fail(where, "a Polygon needs an outer ring");
      RawPolygon poly{where, {}};
      for (std::size_t r = 0; r < coords.size(); ++r) {
        poly.rings.push_back(rd.ring(coords[r], where + ", ring " + std::to_string(r)));
      }
      if (role == "arena") {
        if (arena) rd.fail(where, "a second arena polygon (the first is " + arena->where + ")");
        arena = std::move(poly);
      } else {
        if (poly.rings.size() > 1) rd.fail(where, "a keep-out polygon may not have holes");
        const std::string name = props.contains("name") && props["name"].is_string()
                                     ? props["name"].get<std::string>()
                                     : "keepout " + std::to_string(keepouts.size() + 1);
        keepouts.emplace_back(name, std::move(poly));
      }
    } else if (role == "dropbox" || role == "launch") {
      if (type != "Point") rd.fail(where, "a " + role + " must be a Point, not '" + type + "'");
      const Geodetic g = rd.position(coords, where);
      if (role == "dropbox") {
        if (dropbox) rd.fail(where, "a second drop box");
        dropbox = g;
      } else {
        if (!props.contains("agent") || !props["agent"].is_number_integer() ||
            props["agent"].get<long long>() < 1 ||
            props["agent"].get<long long>() > std::numeric_limits<int>::max()) {
          rd.fail(where, "a launch point needs a positive integer properties.agent");
        }
        const int agent = props["agent"].get<int>();
        if (!launches.emplace(agent, g).second) {
          rd.fail(where, "a second launch point for agent " + std::to_string(agent));
        }
      }
    } else {
      rd.fail(where, "unknown role '" + role + "' (arena, keepout, dropbox or launch)");
    }
  }
  if (!arena) rd.fail("", "no Polygon feature with \"role\": \"arena\"");

  double lon_min = 180, lon_max = -180, lat_min = 90, lat_max = -90;
  for (const Geodetic& g : arena->rings.front()) {
    lon_min = std::min(lon_min, g.longitude_deg);
    lon_max = std::max(lon_max, g.longitude_deg);
    lat_min = std::min(lat_min, g.latitude_deg);
    lat_max = std::max(lat_max, g.latitude_deg);
  }
  Arena out;
  out.origin = Geodetic{(lat_min + lat_max) / 2, (lon_min + lon_max) / 2, 0.0};
  const LocalFrame frame(out.origin);

  // Degenerate rings are found in longitude/latitude, where collinear input stays exactly
  // collinear (in enu the earth's curvature gives it a sliver of area).
  auto check_ring = [&](const std::vector<Geodetic>& pts, const std::string& where) {
    if (pts.size() > kMaxArenaVertices) {
      rd.fail(where, "the ring has " + std::to_string(pts.size()) + " vertices; at most " +
                         std::to_string(kMaxArenaVertices) + " are taken");
    }
    Ring deg;
    double extent = 0;
    for (const Geodetic& g : pts) {
      deg.emplace_back(g.longitude_deg - pts.front().longitude_deg,
                       g.latitude_deg - pts.front().latitude_deg);
      extent = std::max(extent, deg.back().norm());
    }
    if (!is_simple(deg)) rd.fail(where, "the ring intersects itself");
    if (std::abs(signed_area(deg)) <= 1e-9 * extent * extent) {
      rd.fail(where, "the ring encloses no area");
    }
  };
  check_ring(arena->rings.front(), arena->where + ", ring 0");
  for (std::size_t r = 1; r < arena->rings.size(); ++r) {
    check_ring(arena->rings[r], arena->where + ", ring " + std::to_string(r));
  }
  for (const auto& [name, poly] : keepouts) check_ring(poly.rings.front(), poly.where);
  out.boundary.outer = to_enu(frame, arena->rings.front(), true);
  for (std::size_t r = 1; r < arena->rings.size(); ++r) {
    out.boundary.holes.push_back(to_enu(frame, arena->rings[r], false));
  }
  for (const auto& [name, poly] : keepouts) {
    out.keepouts.push_back(Keepout{name, to_enu(frame, poly.rings.front(), true)});
  }
  if (dropbox) out.dropbox = frame.to_enu(*dropbox).head<2>();
  for (const auto& [agent, g] : launches) out.launches[agent] = frame.to_enu(g).head<2>();
  return out;
}

Arena snapped(const Arena& arena, double grid) {
  auto snap = [grid](Eigen::Vector2d& p) {
    p.x() = std::round(p.x() / grid) * grid;
    p.y() = std::round(p.y() / grid) * grid;
  };
  auto snap_ring = [&](Ring& r) {
    for (auto& p : r) snap(p);
    r.erase(std::unique(r.begin(), r.end()), r.end());
    while (r.size() > 1 && r.front() == r.back()) r.pop_back();
  };
  Arena out = arena;
  snap_ring(out.boundary.outer);
  for (Ring& h : out.boundary.holes) snap_ring(h);
  for (Keepout& k : out.keepouts) snap_ring(k.ring);
  if (out.dropbox) snap(*out.dropbox);
  for (auto& [id, p] : out.launches) snap(p);
  return out;
}

Arena load_arena_geojson(const std::filesystem::path& file) {
  std::string text;
  try {
    text = read_file_at_most(file, kMaxArenaFileBytes);
  } catch (const FileReadError& e) {
    throw ArenaError(e.what());
  }
  return parse_arena_geojson(text, file.string());
}

namespace {

// Points of `cfg` (a map holding "enu" or "wgs84"): WGS84 ones are kept as geodetic until the
// origin is known.
struct YamlPoints {
  bool wgs84 = false;
  std::vector<Eigen::Vector2d> xy;  // enu metres, or (longitude, latitude)
};

YamlPoints yaml_points(const Config& cfg, bool ring) {
  const bool enu = cfg.has("enu"), wgs = cfg.has("wgs84");
  if (enu == wgs) throw cfg.error("", "give exactly one of 'enu' or 'wgs84'");
  const char* key = enu ? "enu" : "wgs84";
  YamlPoints out;
  out.wgs84 = wgs;
  std::vector<std::vector<double>> pts;
  if (ring) {
    pts = cfg.get<std::vector<std::vector<double>>>(key);
    if (pts.size() > kMaxArenaVertices) {
      throw cfg.error(key, "the ring has " + std::to_string(pts.size()) + " vertices; at most " +
                               std::to_string(kMaxArenaVertices) + " are taken");
    }
  } else {
    pts.push_back(cfg.get<std::vector<double>>(key));
  }
  for (const auto& p : pts) {
    if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1])) {
      throw cfg.error(key, "every point is [x, y] (enu metres) or [longitude, latitude]");
    }
    out.xy.emplace_back(p[0], p[1]);
  }
  if (ring) {
    if (out.xy.size() > 1 && out.xy.front() == out.xy.back()) out.xy.pop_back();
    if (out.xy.size() < 3) throw cfg.error(key, "a ring needs at least 3 points");
  }
  return out;
}

// The arena of an arena YAML document given by its parts (no "geojson" key); `source` names it
// in errors.
Arena arena_from_yaml(const Config& cfg, const std::string& source) {
  const Config arena_cfg = cfg.child("arena");
  struct Named {
    std::string name;
    YamlPoints pts;
  };
  const YamlPoints outer = yaml_points(arena_cfg, true);
  std::vector<YamlPoints> holes;
  if (arena_cfg.has("holes")) {
    for (const Config& h : arena_cfg.children("holes")) holes.push_back(yaml_points(h, true));
  }
  std::vector<Named> keepouts;
  if (cfg.has("keepouts")) {
    for (const Config& k : cfg.children("keepouts")) {
      keepouts.push_back(
          {k.get_or<std::string>("name", "keepout " + std::to_string(keepouts.size() + 1)),
           yaml_points(k, true)});
    }
  }
  std::optional<YamlPoints> dropbox;
  if (auto d = cfg.child_if("dropbox")) dropbox = yaml_points(*d, false);
  std::map<int, YamlPoints> launches;
  if (cfg.has("launches")) {
    for (const Config& l : cfg.children("launches")) {
      const int agent = l.get<int>("agent");
      if (agent < 1) throw l.error("agent", "agent ids start at 1");
      if (!launches.emplace(agent, yaml_points(l, false)).second) {
        throw l.error("agent", "a second launch point for agent " + std::to_string(agent));
      }
    }
  }
  Arena out;
  if (auto o = cfg.child_if("origin")) {
    out.origin = Geodetic{o->get<double>("latitude"), o->get<double>("longitude"),
                          o->get_or<double>("height", 0.0)};
    if (!(std::abs(out.origin.latitude_deg) <= 90 && std::abs(out.origin.longitude_deg) <= 180)) {
      throw o->error("", "latitude must be in -90..90 and longitude in -180..180");
    }
  } else {
    if (!outer.wgs84) throw cfg.error("", "an arena given in enu needs an 'origin'");
    double lo0 = 180, lo1 = -180, la0 = 90, la1 = -90;
    for (const auto& p : outer.xy) {
      lo0 = std::min(lo0, p.x());
      lo1 = std::max(lo1, p.x());
      la0 = std::min(la0, p.y());
      la1 = std::max(la1, p.y());
    }
    out.origin = Geodetic{(la0 + la1) / 2, (lo0 + lo1) / 2, 0};
  }
  cfg.reject_unknown();
  const LocalFrame frame(out.origin);
  auto to_xy = [&](const YamlPoints& y) {
    Ring r;
    for (const auto& p : y.xy) {
      if (!y.wgs84) {
        r.push_back(p);
        continue;
      }
      if (!(std::abs(p.y()) <= 90 && std::abs(p.x()) <= 180)) {
        throw ArenaError(source + ": WGS84 point [" + std::to_string(p.x()) + ", " +
                         std::to_string(p.y()) + "] is out of range ([longitude, latitude])");
      }
      r.push_back(frame.to_enu(Geodetic{p.y(), p.x(), 0}).head<2>());
    }
    return r;
  };
  out.boundary.outer = to_xy(outer);
  orient(out.boundary.outer, true);
  for (const auto& h : holes) {
    out.boundary.holes.push_back(to_xy(h));
    orient(out.boundary.holes.back(), false);
  }
  for (const auto& k : keepouts) {
    out.keepouts.push_back(Keepout{k.name, to_xy(k.pts)});
    orient(out.keepouts.back().ring, true);
  }
  if (dropbox) out.dropbox = to_xy(*dropbox).front();
  for (const auto& [agent, p] : launches) out.launches[agent] = to_xy(p).front();
  return out;
}

}  // namespace

Arena load_arena_yaml(const std::filesystem::path& file) {
  const Config cfg = Config::load(file);
  if (cfg.has("geojson")) {
    std::filesystem::path g = cfg.get<std::string>("geojson");
    if (g.is_relative()) g = file.parent_path() / g;
    cfg.reject_unknown();
    return load_arena_geojson(g);
  }
  return arena_from_yaml(cfg, file.string());
}

Arena parse_arena_yaml(const std::string& text, const std::string& source) {
  const Config cfg = Config::parse(text, source);
  if (cfg.has("geojson")) {
    throw cfg.error("geojson",
                    "an arena given as text cannot name a file; give the GeoJSON itself");
  }
  return arena_from_yaml(cfg, source);
}

Arena load_arena(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".yaml" || ext == ".yml") return load_arena_yaml(file);
  return load_arena_geojson(file);
}

}  // namespace aerie::coverage
