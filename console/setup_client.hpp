// The arena set-up with plan preview, done by the ground station as for the web page: the
// console asks the ground station's dashboard API (`aerie-gs --http`, web/README.md) what the
// page asks — GET /api/setup, POST /api/arena, POST /api/plan, POST /api/missions, with the
// control token — so there is one set-up for every page and console, planned by the ground
// station's planner over its fleet, and nothing reaches the fleet before "send". The client keeps
// what the ground station answered: the arena being set up (as the page's `arena` document),
// its last plan (regions, paths, figures), the planning defaults, and the newest answer or error
// to show beside the buttons.
//
// One request at a time; each is asynchronous on `io` (every call and every answer on the
// thread that runs it) and cut after the time-out.
#pragma once

#include <Eigen/Core>
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "console/console_model.hpp"
#include "protocol/time.hpp"

namespace aerie::console {

// Where the ground station's dashboard API is, and its control token.
struct GroundStationApi {
  std::string host;  // an address or a name
  std::uint16_t port = 0;
  std::string token;  // the control token (aerie-gs prints it; --http-token-file)
};

// "http://HOST:PORT" (the path, if any, must be "/"). @throws std::invalid_argument saying what
// is wrong.
GroundStationApi parse_api_url(std::string_view url);

// The arena being set up, as drawn: its rings and the keep-outs' names.
struct SetupArena {
  ArenaView view;  // no dropping zone (the set-up's arena has its keep-outs only)
  std::vector<std::string> keepout_names;  // of view.keepouts, in order
  std::map<int, Eigen::Vector2d> launches;
};

// One MAV's planned mission in the preview.
struct PlannedMission {
  int id = 0;
  double altitude_m = 0, area_m2 = 0, length_m = 0, time_s = 0;
  std::vector<Ring> regions;
  Ring path;
  Eigen::Vector2d launch{0, 0};
};

// The planner's answer over the arena being set up.
struct SetupPlan {
  double area_m2 = 0, makespan_s = 0, imbalance = 0, total_length_m = 0, planning_ms = 0;
  std::string strategy, decomposition;
  std::vector<std::string> warnings;
  std::vector<PlannedMission> missions;
};

// What a plan is asked with (POST /api/plan).
struct PlanInputs {
  int mavs = 1;
  double altitude_m = 0, altitude_step_m = 0;  // [m] the first MAV's, and between MAVs
  double fov_deg = 0, overlap = 0;
};

// A corner of the arena being set up: of its boundary, or of keep-out `keepout`.
struct Corner {
  bool keepout = false;
  std::size_t keepout_index = 0;
  std::size_t index = 0;
};

class SetupClient {
 public:
  using Then = std::function<void()>;
  struct Answer {
    enum class State { kNone, kWaiting, kAccepted, kRefused } state = State::kNone;
    std::string text;  // what was asked and what came back (or why not)
  };

  // Asks nothing yet. @pre io outlives the client.
  SetupClient(boost::asio::io_context& io, GroundStationApi api,
              Duration timeout = std::chrono::seconds(10));
  ~SetupClient();
  SetupClient(const SetupClient&) = delete;
  SetupClient& operator=(const SetupClient&) = delete;

  // Each request below calls `then`, if given, once it has succeeded (not when refused).

  // GET /api/setup: the arena being set up, its last plan and the defaults.
  void refresh(Then then = {});
  // POST /api/arena with an arena file's text (GeoJSON or arena YAML); `what` names it in the
  // answer. On success the set-up shows it, unplanned.
  void load_arena(std::string text, std::string what, Then then = {});
  // load_arena with the text of `file`; a file that cannot be read is refused here.
  void load_arena_file(const std::filesystem::path& file, Then then = {});
  // Moves one corner of the arena being set up to `enu` [m] and posts the edited arena (its
  // plan is gone until planned again). Nothing happens without an arena or for a corner it does
  // not have.
  void move_corner(const Corner& corner, const Eigen::Vector2d& enu);
  // POST /api/plan: the plan appears as the preview once the ground station has made it.
  void plan(const PlanInputs& inputs, Then then = {});
  // POST /api/missions: the preview's missions go to the fleet; the set-up goes on from them.
  void send(Then then = {});

  // Whether a request is in flight (another is refused until it is answered).
  bool busy() const { return busy_; }
  const std::optional<SetupArena>& arena() const { return arena_; }
  const std::optional<SetupPlan>& preview() const { return plan_; }
  // The ground station's planning defaults (its fleet file), once heard.
  const std::optional<PlanInputs>& defaults() const { return defaults_; }
  // The ground station's MAV ids that a plan may take, in order.
  const std::vector<int>& fleet_ids() const { return fleet_ids_; }
  const Answer& answer() const { return answer_; }
  // Answers received (successful or not) so far.
  std::uint64_t answers() const { return answers_; }

 private:
  using Done = std::function<void(int status, const nlohmann::json& body)>;
  // Starts one exchange unless one is in flight; `done` gets the HTTP status and the JSON body
  // (status 0 and {"error": why} when there was no answer).
  bool start(const char* method, std::string target, std::string body, std::string content_type,
             std::string what, Done done);
  void take_setup(const nlohmann::json& doc);
  void refuse(const std::string& what, int status, const nlohmann::json& body);

  boost::asio::io_context& io_;
  GroundStationApi api_;
  Duration timeout_;
  bool busy_ = false;
  std::uint64_t answers_ = 0;
  Answer answer_;
  nlohmann::json arena_doc_;  // the ground station's `arena` document, edited by move_corner
  std::optional<SetupArena> arena_;
  std::optional<SetupPlan> plan_;
  std::optional<PlanInputs> defaults_;
  std::vector<int> fleet_ids_;
  // Set false when the client goes, so that an answer arriving later touches nothing.
  std::shared_ptr<bool> alive_ = std::make_shared<bool>(true);
};

// The set-up's arena document as POST /api/arena reads it (arena YAML keys; JSON is YAML), from
// the ground station's `arena` document (web/fleet_json.hpp arena_json).
std::string arena_request_body(const nlohmann::json& arena);

// The set-up's drawing from the ground station's documents. @throws nlohmann::json::exception
// for a document without the keys.
SetupArena setup_arena_of(const nlohmann::json& arena);
SetupPlan setup_plan_of(const nlohmann::json& plan);

}  // namespace aerie::console
