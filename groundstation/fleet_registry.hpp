// Which MAVs the ground station hears, which it lost, and what they said last: the one place
// where the fleet's liveness is decided. The mission manager (mission re-sends, commands,
// re-planning) and the fleet view read it; nothing else follows heartbeats for liveness.
//
// A node on the executor. It follows the signed heartbeat_t (ROLE_AGENT only), agent_status_t and
// odometry_t of every agent of the roster, each verified (protocol/signing.hpp: from the agent it
// names, fresh, not replayed); what fails verification is counted in drops(), never tracked:
//   - a MAV is NEVER_HEARD until its first heartbeat or status, then UP;
//   - an UP MAV with no heartbeat or status for `lost_after` becomes LOST, decided on a timer
//     every `check_period` (so up to one period late); odometry alone does not keep it UP;
//   - a LOST MAV heard again is UP again.
// Link changes, mission-state changes, estimator changes, faults and autonomous fallbacks are
// logged to the EventLog. With a fleet, messages of agent ids outside it are ignored (counted,
// and logged at most once a second): no MAV appears that the fleet file does not name. Without a
// fleet every id 1..MAX_AGENT is tracked, so the registry never holds more than MAX_AGENT MAVs.
// Messages reach the registry only after their content was checked (message_checks.hpp): no
// NaN or absurd position is ever kept.
#pragma once

#include <Eigen/Core>
#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "groundstation/event_log.hpp"
#include "protocol/bus.hpp"
#include "protocol/enum_names.hpp"
#include "protocol/executor.hpp"
#include "protocol/message_io.hpp"

namespace aerie {

AERIE_ENUM(LinkState, std::uint8_t, kNeverHeard, kUp, kLost);

struct FleetRegistryOptions {
  Duration lost_after = std::chrono::seconds(3);           // silence that makes a MAV lost
  Duration check_period = std::chrono::milliseconds(100);  // how often losses are decided
};

// What the registry knows of one MAV.
struct TrackedMav {
  int id = 0;
  bool in_fleet = false;  // named in the fleet the registry was built with
  LinkState link = LinkState::kNeverHeard;
  std::optional<Time> last_heard;                    // newest heartbeat or status (liveness)
  std::optional<Time> last_message;                  // newest heartbeat, status or odometry
  std::optional<aerie_msgs::agent_status_t> status;  // newest
  std::optional<Time> status_at;
  std::optional<Time> odometry_at;
  Eigen::Vector3d position{0, 0, 0};  // [m] [enu] newest odometry
  Eigen::Vector3d velocity{0, 0, 0};  // [m/s] [enu] newest odometry
};

class FleetRegistry {
 public:
  // Called on every link change of a MAV (NEVER_HEARD -> UP, UP -> LOST, LOST -> UP). Losses of
  // one check are all decided (and logged) before the first listener is called. A listener may
  // publish and log; it must not add listeners.
  using LinkListener = std::function<void(int id, LinkState from, LinkState to)>;

  // `fleet`: the MAV ids expected (tracked as NEVER_HEARD from the start); messages of other ids
  // are ignored. Empty: no fleet file, every MAV is welcome.
  // @pre bus, executor, log and verifier outlive the registry.
  FleetRegistry(Bus& bus, Executor& executor, EventLog& log, Verifier& verifier,
                std::vector<int> fleet = {}, FleetRegistryOptions options = {});
  FleetRegistry(const FleetRegistry&) = delete;
  FleetRegistry& operator=(const FleetRegistry&) = delete;

  // Every MAV tracked, by id.
  const std::map<int, TrackedMav>& mavs() const { return mavs_; }
  // The MAV `id`, or nullptr when it was never tracked.
  const TrackedMav* find(int id) const;
  // NEVER_HEARD for a MAV never tracked.
  LinkState link(int id) const;
  // The fleet's ids as given to the constructor.
  const std::vector<int>& fleet() const { return fleet_; }

  // Adds a listener, called in the order added. @pre the listener's captures outlive the registry.
  void on_link_change(LinkListener listener);

  // Heartbeat, status and odometry messages received and decoded.
  std::uint64_t messages() const { return messages_; }
  // Of those, the ones that did not decode or did not pass their content check.
  const DropCounter& drops() const { return drops_; }
  // Messages of agent ids outside the fleet, ignored.
  std::uint64_t ignored() const { return ignored_; }

 private:
  // The MAV `id`, tracked from now on when welcome; nullptr when its messages are ignored.
  TrackedMav* track(int id);
  void heard(TrackedMav& m, Time now);
  void on_status(const aerie_msgs::agent_status_t& s);
  void check();
  void changed(int id, LinkState from, LinkState to);

  Executor& executor_;
  EventLog& log_;
  std::vector<int> fleet_;
  FleetRegistryOptions options_;
  std::map<int, TrackedMav> mavs_;
  std::vector<LinkListener> listeners_;
  DropCounter drops_;
  std::uint64_t messages_ = 0;
  std::uint64_t ignored_ = 0;
  std::uint64_t ignored_unlogged_ = 0;  // since the last warning about ignored ids
  std::optional<Time> ignored_logged_at_;
  Subscription heartbeat_sub_, status_sub_, odometry_sub_;
  TimerHandle check_timer_;
};

}  // namespace aerie
