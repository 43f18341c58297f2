// Writes what a bus carries to an LCM log file (LCM's eventlog format, through the lcm library's
// own writer lcm::LogFile), so lcm-logplayer replays it and lcm-spy / the LCM log readers read
// it. Each message is written as the bus delivers it, stamped with `clock` (the executor's time:
// simulated time in a lockstep run, Unix time on a real-time bus), in delivery order.
//
// The file is written beside the target under a temporary name and renamed over it by commit()
// (protocol/atomic_file.hpp): the target is never half-written; a writer destroyed without
// commit() leaves no file.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include "protocol/bus.hpp"
#include "protocol/time.hpp"

namespace lcm {
class LogFile;
}

namespace aerie {

class AtomicFile;

class LcmLogWriter {
 public:
  // Subscribes to `pattern` (a POSIX extended regular expression over channel names) on `bus`.
  // @pre bus outlives the writer; clock is callable on the bus's executor thread.
  // @throws std::runtime_error naming `file` when it cannot be created, std::invalid_argument for
  //         a bad pattern.
  LcmLogWriter(Bus& bus, const std::filesystem::path& file, std::function<Time()> clock,
               std::string pattern = "AERIE_.*");
  ~LcmLogWriter();
  LcmLogWriter(const LcmLogWriter&) = delete;
  LcmLogWriter& operator=(const LcmLogWriter&) = delete;

  // Stops listening, closes the log and renames it over the target. Returns the number of
  // messages written. @throws std::runtime_error naming the file when a write failed (the target
  // is then unchanged) or when called twice.
  std::uint64_t commit();

  std::uint64_t messages() const { return messages_; }
  // Messages written per channel.
  const std::map<std::string, std::uint64_t>& channels() const { return channels_; }

 private:
  std::filesystem::path target_;
  std::function<Time()> clock_;
  std::unique_ptr<AtomicFile> file_;
  std::unique_ptr<lcm::LogFile> log_;
  Subscription sub_;
  std::uint64_t messages_ = 0;
  std::map<std::string, std::uint64_t> channels_;
  bool failed_ = false;
};

}  // namespace aerie
