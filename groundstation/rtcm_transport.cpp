#include "groundstation/rtcm_transport.hpp"

#include "groundstation/rtcm_file_transport.hpp"
#include "groundstation/rtcm_ntrip_transport.hpp"
#include "groundstation/rtcm_serial_transport.hpp"
#include "groundstation/rtcm_tcp_transport.hpp"
#include "groundstation/rtcm_udp_transport.hpp"

#include <stdexcept>

namespace aerie {

std::unique_ptr<RtcmTransport> make_rtcm_transport(RealtimeExecutor& executor,
                                                   const RtcmSource& source, Duration file_tick) {
  switch (source.kind) {
    case RtcmSource::Kind::kTcpClient:
      return std::make_unique<RtcmTcpTransport>(executor, source);
    case RtcmSource::Kind::kUdpListen:
      return std::make_unique<RtcmUdpTransport>(executor, source);
    case RtcmSource::Kind::kSerial:
      return std::make_unique<RtcmSerialTransport>(executor, source);
    case RtcmSource::Kind::kFile:
      return std::make_unique<RtcmFileTransport>(executor, source, file_tick);
    case RtcmSource::Kind::kNtrip:
      return std::make_unique<RtcmNtripTransport>(executor, source);
  }
  throw std::invalid_argument("rtcm source " + source.url() + ": unknown kind");
}

}  // namespace aerie
