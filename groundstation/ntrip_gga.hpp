// What an NTRIP client tells its caster about where it is: the base station's position, taken
// from the stream's own RTCM 1005/1006 (station antenna reference point, ECEF), as an NMEA GGA
// sentence. Virtual-reference-station mount points compute their corrections for that position
// and send nothing before the first GGA.
#pragma once

#include <chrono>
#include <cstdint>
#include <optional>
#include <span>
#include <string>

#include "protocol/geodesy.hpp"

namespace aerie::ntrip {

// The antenna reference point of a 1005 or 1006 frame (a whole frame as the framer emits it),
// converted from ECEF to WGS84; nullopt for any other message type or a frame too short.
std::optional<Geodetic> station_position(std::span<const std::uint8_t> frame);

// "$GPGGA,...*CS\r\n" for `position` at `utc`: fix quality 1, 12 satellites, HDOP 1.0; the
// height above the ellipsoid as the altitude (geoid separation 0).
// @pre position's latitude in -90..90 and longitude in -180..180 [deg], all finite.
std::string gga_sentence(const Geodetic& position, std::chrono::system_clock::time_point utc);

}  // namespace aerie::ntrip
