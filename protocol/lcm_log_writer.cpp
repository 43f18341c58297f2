#include "protocol/lcm_log_writer.hpp"

#include <lcm/lcm-cpp.hpp>

#include <stdexcept>
#include <utility>

#include "protocol/atomic_file.hpp"

namespace aerie {

LcmLogWriter::LcmLogWriter(Bus& bus, const std::filesystem::path& file, std::function<Time()> clock,
                           std::string pattern)
    : target_(file), clock_(std::move(clock)), file_(std::make_unique<AtomicFile>(file)) {
  log_ = std::make_unique<lcm::LogFile>(file_->temp_path().string(), "w");
  if (!log_->good()) throw std::runtime_error("cannot write the LCM log '" + file.string() + "'");
  sub_ = bus.subscribe(std::move(pattern), [this](const BusMessage& m) {
    if (failed_) return;
    lcm::LogEvent ev;
    ev.eventnum = static_cast<std::int64_t>(messages_);
    ev.timestamp = to_utime(clock_());
    ev.channel = std::string(m.channel);
    ev.datalen = static_cast<std::int32_t>(m.data.size());
    ev.data = const_cast<std::uint8_t*>(m.data.data());
    if (log_->writeEvent(&ev) != 0) {
      failed_ = true;
      return;
    }
    ++messages_;
    ++channels_[ev.channel];
  });
}

LcmLogWriter::~LcmLogWriter() = default;

std::uint64_t LcmLogWriter::commit() {
  if (!log_) throw std::runtime_error("the LCM log '" + target_.string() + "' is already closed");
  sub_.reset();
  log_.reset();  // closes the file
  if (failed_) throw std::runtime_error("cannot write the LCM log '" + target_.string() + "'");
  file_->commit();
  return messages_;
}

}  // namespace aerie
