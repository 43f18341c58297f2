#include "groundstation/rtcm_file_transport.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace aerie {

namespace {
std::string errno_text() { return std::strerror(errno); }
}  // namespace

RtcmFileTransport::RtcmFileTransport(RealtimeExecutor& executor, const RtcmSource& source,
                                     Duration tick)
    : executor_(executor),
      path_(source.path),
      rate_bytes_per_s_(source.rate_bytes_per_s),
      loop_(source.loop),
      tick_(tick) {
  if (::access(path_.c_str(), R_OK) != 0) {
    throw std::runtime_error("rtcm source " + source.url() + ": cannot open " + path_ + ": " +
                             errno_text());
  }
}

void RtcmFileTransport::fail(const std::string& reason) {
  const auto failed = handlers_.failed;
  close();
  failed(reason);
}

void RtcmFileTransport::open(RtcmTransportHandlers handlers) {
  handlers_ = std::move(handlers);
  fd_ = ::open(path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd_ < 0) {
    fail("cannot open " + path_ + ": " + errno_text());
    return;
  }
  handlers_.connected();
  if (rate_bytes_per_s_ > 0) {
    timer_ = executor_.every(
        tick_, [this] { tick(); }, Duration::zero());
  } else {
    executor_.post(guard_.wrap([this] { tick(); }));
  }
}

void RtcmFileTransport::tick() {
  if (fd_ < 0) return;
  std::size_t want = buffer_.size();
  if (rate_bytes_per_s_ > 0) {
    const double exact = rate_bytes_per_s_ * to_seconds(tick_) + carry_;
    want = std::min<std::size_t>(static_cast<std::size_t>(exact), buffer_.size());
    carry_ = exact - static_cast<double>(want);
    if (want == 0) return;
  }
  const ssize_t n = ::read(fd_, buffer_.data(), want);
  if (n < 0) {
    fail("read " + path_ + ": " + errno_text());
    return;
  }
  if (n == 0) {
    if (loop_) {
      ::lseek(fd_, 0, SEEK_SET);
      if (rate_bytes_per_s_ <= 0) executor_.post(guard_.wrap([this] { tick(); }));
      return;
    }
    const auto finished = handlers_.finished;
    close();
    finished();
    return;
  }
  handlers_.bytes(std::span(buffer_.data(), static_cast<std::size_t>(n)));
  if (rate_bytes_per_s_ <= 0 && fd_ >= 0) executor_.post(guard_.wrap([this] { tick(); }));
}

void RtcmFileTransport::close() {
  guard_.next();
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
  timer_.reset();
}

}  // namespace aerie
