// aerie-console: the operator's native console on the fleet's bus (console/README.md). With a
// display, a window; with --snapshot, the same frame rendered offscreen after listening a while.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <boost/asio/signal_set.hpp>
#include <filesystem>
#include <fstream>
#include <optional>
#include <regex>

#include "aerie_msgs/header_t.hpp"
#include "console/console_frame.hpp"
#include "console/console_model.hpp"
#include "console/console_window.hpp"
#include "console/controls.hpp"
#include "console/offscreen_renderer.hpp"
#include "console/setup_client.hpp"
#include "console/setup_view.hpp"
#include "protocol/atomic_file.hpp"
#include "protocol/command_line.hpp"
#include "protocol/lcm_bus.hpp"
#include "protocol/node_key.hpp"
#include "protocol/realtime_executor.hpp"
#include "protocol/roster.hpp"
#include "protocol/sim_clock_executor.hpp"

namespace {

struct Options {
  std::string bus = aerie::LcmBus::kDefaultUrl;
  std::filesystem::path fleet_file;
  std::filesystem::path key_file;
  bool sim_clock = false;
  std::filesystem::path snapshot;
  double after_s = 5;
  std::filesystem::path layout;
  std::string size = "1600x900";
  std::string gs_http;
  std::filesystem::path gs_token_file;
  std::filesystem::path setup_arena;
};

std::pair<int, int> parse_size(const std::string& text) {
  static const std::regex kSize("([0-9]{1,4})x([0-9]{1,4})");
  std::smatch m;
  if (!std::regex_match(text, m, kSize))
    throw std::invalid_argument("--size " + text + ": expected WIDTHxHEIGHT, e.g. 1600x900");
  const int w = std::stoi(m[1]), h = std::stoi(m[2]);
  if (w < 320 || h < 240 || w > 8192 || h > 8192)
    throw std::invalid_argument("--size " + text + ": out of 320x240..8192x8192");
  return {w, h};
}

int run(const Options& o) {
  constexpr std::int32_t kOperator = aerie_msgs::header_t::OPERATOR;
  aerie::Roster roster;
  std::optional<aerie::Signer> signer;
  std::pair<int, int> size;
  std::optional<aerie::console::GroundStationApi> api;
  try {
    size = parse_size(o.size);
    if (!o.gs_http.empty()) {
      api = aerie::console::parse_api_url(o.gs_http);
      if (!o.gs_token_file.empty()) {
        std::ifstream in(o.gs_token_file);
        if (!(in >> api->token))
          throw std::invalid_argument("--gs-token-file " + o.gs_token_file.string() +
                                      ": cannot read a token from it");
      }
    }
    roster = aerie::Roster::load(o.fleet_file);
    if (!o.key_file.empty()) {
      aerie::PrivateKey key = aerie::PrivateKey::load(o.key_file);
      roster.check_own_key(kOperator, key.public_key(), o.key_file.string());
      signer.emplace(kOperator, std::move(key));
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie-console: {}\n", e.what());
    return aerie::kExitBadInput;
  }
  if (!o.snapshot.empty() &&
      !std::filesystem::is_directory(o.snapshot.parent_path().empty() ? "."
                                                                      : o.snapshot.parent_path())) {
    fmt::print(stderr, "aerie-console: --snapshot {}: no such folder\n", o.snapshot.string());
    return aerie::kExitBadInput;
  }

  // The window or the offscreen context first: without either there is nothing to listen for.
  std::optional<aerie::console::OffscreenRenderer> offscreen;
  std::optional<aerie::console::ConsoleWindow> window;
  try {
    if (!o.snapshot.empty())
      offscreen.emplace(size.first, size.second);
    else
      window.emplace(size.first, size.second, "aerie-console " + o.bus);
  } catch (const std::exception& e) {
    fmt::print(
        stderr, "aerie-console: {}{}\n", e.what(),
        o.snapshot.empty() ? " (without a display: --snapshot FILE.png --after SECONDS)" : "");
    return aerie::kExitFailure;
  }

  aerie::RealtimeExecutor io;
  aerie::LcmBus bus(o.bus);
  bus.attach(io);
  std::optional<aerie::SimClockExecutor> sim;
  aerie::Executor* fleet_ex = &io;
  if (o.sim_clock) fleet_ex = &sim.emplace(io, bus, roster);
  aerie::console::ConsoleModelOptions mo;
  for (std::int32_t id : roster.agent_ids()) mo.fleet.push_back(id);
  aerie::console::ConsoleModel model(bus, *fleet_ex, roster, mo);
  aerie::console::MissionControls controls(bus, *fleet_ex, roster, std::move(signer), model.log());
  std::optional<aerie::console::SetupClient> setup_client;
  std::optional<aerie::console::SetupPanel> setup;
  if (api) {
    setup_client.emplace(io.io_context(), *api);
    setup.emplace(*setup_client);
    if (!o.setup_arena.empty())
      setup->open(o.setup_arena, true);
    else
      setup_client->refresh();
  }
  aerie::console::ConsoleFrame frame(model, &controls, setup ? &*setup : nullptr);

  bool stop = false;
  boost::asio::signal_set signals(io.io_context(), SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) {
    stop = true;
    io.stop();
  });

  if (offscreen) {
    int code = aerie::kExitOk;
    const auto take = [&] {
      try {
        aerie::console::FrameLayout layout;
        const aerie::console::Image image = offscreen->render([&] { layout = frame.draw(); });
        aerie::console::write_png(o.snapshot, image);
        if (!o.layout.empty())
          aerie::write_file_atomically(o.layout, aerie::console::layout_json(layout).dump(2));
        fmt::print("aerie-console: wrote {} ({}x{}) after {:.1f} s on {}: {} MAV(s), {} heard\n",
                   o.snapshot.string(), image.width, image.height, o.after_s, o.bus,
                   model.fleet()->totals.mavs,
                   model.fleet()->totals.up + model.fleet()->totals.lost);
      } catch (const std::exception& e) {
        fmt::print(stderr, "aerie-console: {}\n", e.what());
        code = aerie::kExitFailure;
      }
      io.stop();
    };
    // After --after, and once no set-up request is in flight (its answer is part of the view),
    // for at most the set-up client's time-out more.
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              aerie::from_seconds(o.after_s + 10));
    aerie::TimerHandle wait;
    aerie::TimerHandle shot = io.after(aerie::from_seconds(o.after_s), [&] {
      if (!setup_client || !setup_client->busy()) return take();
      wait = io.every(std::chrono::milliseconds(50), [&] {
        if (!setup_client->busy() || std::chrono::steady_clock::now() >= deadline) take();
      });
    });
    io.run();
    if (stop && code == aerie::kExitOk) {
      fmt::print(stderr, "aerie-console: interrupted before the snapshot\n");
      return aerie::kExitFailure;
    }
    return code;
  }
  // The bus and the timers run between frames, about 30 per second.
  while (!stop && window->open()) {
    io.run_for(std::chrono::milliseconds(33));
    window->frame([&] { frame.draw(); });
  }
  return aerie::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "aerie-console: the operator's console on the fleet's bus (map, fleet table, RTK, events, "
      "mission control); a window, or with --snapshot a PNG of what it shows after --after "
      "seconds, rendered offscreen"};
  Options o;
  app.add_option("--bus", o.bus, "LCM URL of the fleet bus")->capture_default_str();
  app.add_option("--fleet", o.fleet_file,
                 "fleet YAML: its nodes (public keys and roles) every message is verified "
                 "against; its agents are the table's rows")
      ->required();
  app.add_option("--key", o.key_file,
                 "the operator's private key file (aerie keygen --role operator; mode 0600): "
                 "mission control signs with it (without: the console only watches)");
  app.add_flag("--sim-clock", o.sim_clock,
               "follow the simulator's clock (sim_clock_t), as aerie-gs --sim-clock does, so "
               "the fleet's stamps in a simulated run are fresh");
  app.add_option("--snapshot", o.snapshot,
                 "render offscreen (no display needed) and write what the console shows as this "
                 "PNG file after --after seconds, then exit");
  app.add_option("--after", o.after_s, "listen this long before the snapshot [s]")
      ->check(aerie::kFinitePositive)
      ->capture_default_str();
  app.add_option("--layout", o.layout,
                 "with --snapshot: also write where the table's rows and the map's MAVs were "
                 "drawn (JSON, frame pixels)");
  app.add_option("--size", o.size, "frame or window size, WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--gs-http", o.gs_http,
                 "the ground station's dashboard, http://HOST:PORT (aerie-gs --http): the arena "
                 "set-up with plan preview goes through its API (without: no set-up window)");
  app.add_option("--gs-token-file", o.gs_token_file,
                 "the file holding the dashboard's control token (aerie-gs --http-token-file): "
                 "loading, planning and sending need it");
  app.add_option("--setup-arena", o.setup_arena,
                 "with --gs-http: load this arena file (GeoJSON or arena YAML) into the set-up at "
                 "start and plan it with the ground station's defaults (nothing is sent)");
  if (const auto code = aerie::parse_command_line(app, argc, argv)) return *code;
  if ((!o.gs_token_file.empty() || !o.setup_arena.empty()) && o.gs_http.empty()) {
    fmt::print(stderr, "aerie-console: --gs-token-file and --setup-arena need --gs-http\n");
    return aerie::kExitBadInput;
  }
  if (!o.layout.empty() && o.snapshot.empty()) {
    fmt::print(stderr, "aerie-console: --layout needs --snapshot (see --help)\n");
    return aerie::kExitBadInput;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie-console: {}\n", e.what());
    return aerie::exit_code_of(e);
  }
}
