#include "sil/bus_scorer.hpp"

#include <string>
#include <string_view>

#include "aerie_msgs/agent_status_t.hpp"
#include "aerie_msgs/object_report_t.hpp"
#include "aerie_msgs/odometry_t.hpp"
#include "aerie_msgs/sim_event_t.hpp"
#include "aerie_msgs/sim_ground_truth_t.hpp"
#include "coverage/free_area.hpp"
#include "protocol/channels.hpp"
#include "protocol/message_io.hpp"

namespace aerie::sil {
namespace {

ScoreOptions options_of(const coverage::PlanParams& params, const PointsTable& points,
                        std::optional<BoxAirspace> dropbox) {
  ScoreOptions o;
  o.dropbox = dropbox;
  o.fov_deg = params.fov_deg;
  o.aspect = params.aspect;
  o.points = points;
  return o;
}

}  // namespace

BusScorer::BusScorer(Bus& bus, const coverage::Arena& arena, const coverage::PlanParams& params,
                     const PointsTable& points, std::optional<BoxAirspace> dropbox)
    : scorer_(coverage::compute_free_area(arena), options_of(params, points, dropbox)) {
  truth_ = subscribe<aerie_msgs::sim_ground_truth_t>(
      bus, std::string(channels::kSimGroundTruth),
      [this](const aerie_msgs::sim_ground_truth_t& m, std::string_view) {
        scorer_.truth(m);
        landing_.truth(m);
      });
  status_ = subscribe<aerie_msgs::agent_status_t>(
      bus, std::string(channels::kAgentStatus),
      [this](const aerie_msgs::agent_status_t& m, std::string_view) { scorer_.status(m); });
  odometry_ = subscribe<aerie_msgs::odometry_t>(
      bus, std::string(channels::kOdometry),
      [this](const aerie_msgs::odometry_t& m, std::string_view) { scorer_.odometry(m); });
  events_ = subscribe<aerie_msgs::sim_event_t>(
      bus, std::string(channels::kSimEvent),
      [this](const aerie_msgs::sim_event_t& m, std::string_view) {
        scorer_.event(m);
        landing_.event(m);
      });
  reports_ = subscribe<aerie_msgs::object_report_t>(
      bus, std::string(channels::kObjectReport),
      [this](const aerie_msgs::object_report_t& m, std::string_view) { scorer_.object_report(m); });
}

}  // namespace aerie::sil
