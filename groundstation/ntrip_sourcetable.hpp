// An NTRIP caster's sourcetable (NTRIP 1 and 2): what its mount points carry and where they are;
// fetched with GET / (`aerie rtk sourcetable ntrip://HOST:PORT`).
#pragma once

#include <chrono>
#include <string>
#include <string_view>
#include <vector>

namespace aerie::ntrip {

// One STR line: mountpoint;identifier;format;format-details;carrier;nav-system;network;
// country;latitude;longitude;nmea;solution;generator;compr-encryp;authentication;fee;
// bitrate;misc.
struct SourcetableStream {
  std::string mount, identifier, format, format_details, carrier, nav_system, network, country;
  double latitude_deg = 0, longitude_deg = 0;  // [deg] 0 when the caster gives none
  bool nmea = false;           // the mount point wants the client's position (GGA): VRS
  std::string authentication;  // N none, B Basic, D Digest
};

struct Sourcetable {
  std::vector<SourcetableStream> streams;
  std::vector<std::string> other;  // CAS and NET lines, as they are
};

// Parses the body of a sourcetable answer, up to ENDSOURCETABLE (CR LF or LF line ends).
// @throws std::invalid_argument naming the line number when a STR line has no mount point or
//         its latitude or longitude is not a number.
Sourcetable parse_sourcetable(std::string_view text);

// Asks the caster of `url` (ntrip://[USER[:PASSWORD]@]HOST:PORT[/]) for its sourcetable, with an
// NTRIP 2 request (NTRIP 1 answers are read too), within `timeout`; HOST may be a name.
// @throws std::invalid_argument naming the URL when it is malformed or names a mount point;
//         std::runtime_error naming the caster when it cannot be reached, refuses (401), answers
//         with something else than a sourcetable, or does not finish within `timeout`.
Sourcetable fetch_sourcetable(std::string_view url, std::chrono::milliseconds timeout);

}  // namespace aerie::ntrip
