// aerie: the operator's command line. Plans, launches and inspects; it is not a node on the bus.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>

#include "coverage/arena.hpp"
#include "coverage/polygon.hpp"
#include "protocol/signing.hpp"

namespace {

int show_arena(const std::filesystem::path& file) {
  using namespace aerie::coverage;
  const Arena arena = load_arena_geojson(file);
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

  CLI11_PARSE(app, argc, argv);
  try {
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
