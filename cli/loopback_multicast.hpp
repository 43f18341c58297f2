// Where `aerie demo` keeps LCM's UDP multicast on this host, as deploy/with-loopback-multicast.sh
// does for any command: as is when the multicast route already goes through loopback; else, as
// root, in a network namespace of its own whose loopback carries multicast (nothing leaves the
// machine). Sockets opened before the move (the dashboard's listener) stay in the host's
// namespace, so the host's browser reaches them; processes started after it inherit the new one.
#pragma once

#include <string>

namespace aerie::cli {

// Returns an empty string when udpm traffic now stays on loopback, else why not and what to do.
std::string keep_multicast_on_loopback();

}  // namespace aerie::cli
