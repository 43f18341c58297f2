#include "groundstation/trial_score.hpp"

#include <fmt/format.h>

#include <string>

#include "aerie_msgs/object_color_t.hpp"
#include "aerie_msgs/sim_event_kind_t.hpp"
#include "protocol/channels.hpp"

namespace aerie {

using R = aerie_msgs::object_report_t;

void DeliveryCount::add(std::int8_t colour, bool box, int pts) {
  ++delivered;
  points += pts;
  (box ? in_box : in_zone) += 1;
  if (colour >= 0 && colour < static_cast<std::int8_t>(by_colour.size()))
    ++by_colour[static_cast<std::size_t>(colour)];
}

TrialScore::TrialScore(Bus& bus, Executor& executor, Verifier& verifier, EventLog& log,
                       TrialScoreOptions options)
    : executor_(executor), log_(log), options_(std::move(options)) {
  reports_sub_ = subscribe_signed<aerie_msgs::object_report_t>(
      bus, std::string(channels::kObjectReport), verifier, executor,
      [this](const aerie_msgs::object_report_t& m, std::string_view) { report(m); });
  if (options_.box_sensing) {
    events_sub_ = subscribe<aerie_msgs::sim_event_t>(
        bus, std::string(channels::kSimEvent),
        [this](const aerie_msgs::sim_event_t& m, std::string_view) { box_event(m); });
  }
}

void TrialScore::report(const aerie_msgs::object_report_t& msg) {
  if (msg.event != R::DELIVERED && msg.event != R::DROPPED_IN_ZONE) return;
  if (!seen_reports_.emplace(msg.agent_id, msg.track_id, msg.event).second) return;
  const bool box = msg.event == R::DELIVERED;
  const int pts = options_.points.points(msg.color.value);
  mavs_[msg.agent_id].reported.add(msg.color.value, box, pts);
  reported_.add(msg.color.value, box, pts);
  announce(msg.agent_id, msg.color.value, box, pts, "reported");
}

void TrialScore::box_event(const aerie_msgs::sim_event_t& msg) {
  if (msg.kind.value != aerie_msgs::sim_event_kind_t::LANDED_OBJECT) return;
  const std::string& d = msg.detail;
  const std::size_t space = d.find(' ');
  const std::string where = d.substr(0, space);
  if (where != "in_box" && where != "dropping_zone") return;
  if (!seen_objects_.insert(msg.other).second) return;
  const bool box = where == "in_box";
  const std::int8_t colour =
      space == std::string::npos
          ? aerie_msgs::object_color_t::UNKNOWN
          : PointsTable::colour(d.substr(space + 1)).value_or(aerie_msgs::object_color_t::UNKNOWN);
  const int pts = options_.points.points(colour);
  if (msg.body > 0) mavs_[msg.body].sensed.add(colour, box, pts);
  sensed_.add(colour, box, pts);
  announce(msg.body, colour, box, pts, "box");
}

void TrialScore::announce(int agent, std::int8_t colour, bool box, int pts, const char* source) {
  const DeliveryCount& t = total();
  log_.add(executor_.now(), EventLevel::kInfo, agent,
           fmt::format("delivered ({}): agent {} put a {} object into the {} ({} point{}); score "
                       "{} points, {} objects",
                       source, agent, PointsTable::key(colour), box ? "drop box" : "dropping zone",
                       pts, pts == 1 ? "" : "s", t.points, t.delivered));
}

}  // namespace aerie
