// How far the processes that follow the simulated clock (agents, the ground station) lag it, for
// the simulator's back-pressure (PacedLockstep::hold_while, sim/main.cpp).
//
// A follower stamps what it sends with its own simulated time (its SimClockExecutor's now(),
// which follows the stamps it has processed). From a stream the follower sends every `period`
// of simulated time, the simulator at `sim_now` knows the follower's clock is at least at the
// newest stamp, so it lags by at most sim_now - stamp and by at least that minus the period:
// lag() is the latter, so a follower that keeps up is never taken for a lagging one. Two streams
// serve: an agent's flight commands (period ~0 while flying) bound its lag finely, heartbeats
// (1 s) cover agents on the ground and the ground station.
//
// A stream whose stamp has not moved for `silence` of wall time no longer counts (a dead or
// frozen process must not stop the world); a stream silenced while it lagged past the bound is
// counted in silences().
#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "protocol/time.hpp"

namespace aerie::sim {

class FollowerLag {
 public:
  using Wall = std::chrono::steady_clock::time_point;
  struct Options {
    Duration max_lag = std::chrono::milliseconds(100);                      // [sim]
    std::chrono::steady_clock::duration silence = std::chrono::seconds(3);  // [wall]
  };

  // @throws std::invalid_argument for a non-positive max_lag or silence.
  explicit FollowerLag(Options options);
  FollowerLag() : FollowerLag(Options{}) {}

  // The newest stamp of stream `name` (e.g. "agent 2 commands") at wall time `wall_now`, sent
  // every `period` [sim] (nullopt: the stream is off, e.g. commands of a MAV on the ground).
  void observe(const std::string& name, std::optional<Time> newest, Duration period, Wall wall_now);
  // The largest lag [sim] among the live streams at simulated time `sim_now` (zero when there is
  // none); records max_lag() and counts silences.
  Duration update(Time sim_now, Wall wall_now);
  // update() > options.max_lag.
  bool behind(Time sim_now, Wall wall_now) { return update(sim_now, wall_now) > options_.max_lag; }

  const Options& options() const { return options_; }
  // The largest lag update() has returned, and its stream ("" before any).
  Duration max_lag() const { return max_lag_; }
  const std::string& max_lag_stream() const { return max_lag_stream_; }
  // The stream of the largest lag at the last update() ("" when none lagged).
  const std::string& lagging_stream() const { return lagging_stream_; }
  std::uint64_t silences() const { return silences_; }

 private:
  struct Stream {
    std::optional<Time> stamp;
    Duration period{};
    Wall moved{};
    bool silent = false;
  };
  Options options_;
  std::map<std::string, Stream> streams_;
  Duration max_lag_{};
  std::string max_lag_stream_, lagging_stream_;
  std::uint64_t silences_ = 0;
};

}  // namespace aerie::sim
