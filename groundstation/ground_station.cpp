#include "groundstation/ground_station.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <stdexcept>

#include "aerie_msgs/header_t.hpp"
#include "aerie_msgs/heartbeat_t.hpp"

namespace aerie {

namespace {

constexpr std::int32_t kGroundStation = aerie_msgs::header_t::GROUND_STATION;

const GroundStationOptions& check(const GroundStationOptions& o, const RealtimeExecutor* io) {
  if (!o.key) throw std::invalid_argument("ground station: no private key");
  const RosterNode* self = o.roster.find(kGroundStation);
  if (self == nullptr || self->role != Role::kGroundStation)
    throw std::invalid_argument("ground station: the roster has no ground_station node");
  if (!(self->key == o.key->public_key()))
    throw std::invalid_argument(
        "ground station: its private key is not the ground_station's key in the roster");
  if (o.arena.has_value() != o.fleet.has_value())
    throw std::invalid_argument("ground station: an arena and a fleet go together");
  if (o.fleet) {
    for (const FleetAgent& a : o.fleet->agents) {
      const RosterNode* n = o.roster.find(a.id);
      if (n == nullptr || n->role != Role::kAgent)
        throw std::invalid_argument("ground station: agent " + std::to_string(a.id) +
                                    " of the fleet has no agent entry in the roster (nodes)");
    }
  }
  if (o.rtcm_source && o.rtcm_feed)
    throw std::invalid_argument("ground station: one RTCM input, a source or a feed");
  if (o.rtcm_source && io == nullptr)
    throw std::invalid_argument("ground station: an RTCM source needs a real-time executor");
  return o;
}

}  // namespace

GroundStation::GroundStation(Bus& bus, Executor& executor, RealtimeExecutor* io,
                             GroundStationOptions options)
    : options_(std::move(options)),
      signer_(kGroundStation, *check(options_, io).key),
      verifier_(options_.roster) {
  if (!options_.record.database.empty())
    recorder_ = std::make_unique<Recorder>(bus, executor, options_.record);
  // Every event reaches the flight log when there is one, and the caller's hook.
  events_.on_event = [this](const Event& e) {
    if (recorder_) recorder_->record_event(e.agent, name_of(e.level), e.text);
    if (options_.on_event) options_.on_event(e);
  };
  if (options_.arena) {
    missions_ = std::make_unique<MissionManager>(
        bus, executor, signer_, verifier_, std::move(*options_.arena), std::move(*options_.fleet),
        events_, options_.missions);
  }
  heartbeat_.emplace(bus, executor, signer_, aerie_msgs::heartbeat_t::ROLE_GROUND_STATION);
  if (options_.rtcm_source) {
    rtcm_relay_ = std::make_unique<RtcmRelay>(bus, *io, signer_, *options_.rtcm_source, &executor);
    rtcm_health_ = std::make_unique<RtcmHealthPublisher>(
        bus, executor, [relay = rtcm_relay_.get()] { return relay->health(); });
  } else if (options_.rtcm_feed) {
    rtcm_core_ = std::make_unique<RtcmRelayCore>(bus, executor, signer_, options_.rtcm_feed->core,
                                                 std::move(options_.rtcm_feed->second_link));
    rtcm_health_ = std::make_unique<RtcmHealthPublisher>(
        bus, executor, [core = rtcm_core_.get()] { return core->health(); });
  }
  if (options_.semaphore) lease_.emplace(bus, executor, signer_, verifier_, *options_.semaphore);
  TrialScoreOptions so;
  if (missions_) so.points = missions_->fleet().points;
  so.box_sensing = options_.box_sensing;
  score_ = std::make_unique<TrialScore>(bus, executor, verifier_, events_, std::move(so));
  FleetView::RtkHealthFn rtk;
  if (rtcm_relay_ || rtcm_core_) rtk = [this] { return *rtcm_health(); };
  view_ = std::make_unique<FleetView>(bus, executor, events_, verifier_, missions_.get(),
                                      lease_ ? &*lease_ : nullptr, score_.get(), std::move(rtk),
                                      options_.view);
  if (options_.status_period > Duration::zero()) {
    status_log_ = executor.every(options_.status_period, [view = view_.get()] {
      spdlog::info("{}", view->snapshot()->summary());
    });
  }
  if (missions_) missions_->start();
}

GroundStation::~GroundStation() = default;

void GroundStation::feed_rtcm(std::span<const std::uint8_t> bytes) {
  if (!rtcm_core_) throw std::logic_error("ground station: no in-process RTCM feed");
  rtcm_core_->feed(bytes);
}

std::optional<RtcmRelayHealth> GroundStation::rtcm_health() const {
  if (rtcm_relay_) return rtcm_relay_->health();
  if (rtcm_core_) return rtcm_core_->health();
  return std::nullopt;
}

}  // namespace aerie
