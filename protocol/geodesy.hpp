// The shared local frame `enu`: east-north-up metres around a geodetic origin (the arena centre),
// and conversions to and from WGS84, with GeographicLib (exact, not a flat-earth approximation).
#pragma once

#include <Eigen/Core>
#include <memory>

namespace GeographicLib {
class LocalCartesian;
}

namespace aerie {

// A WGS84 position.
struct Geodetic {
  double latitude_deg = 0;   // [deg] -90..90
  double longitude_deg = 0;  // [deg] -180..180
  double height_m = 0;       // [m] above the WGS84 ellipsoid
};

class LocalFrame {
 public:
  // @throws std::invalid_argument when the origin's latitude or longitude is out of range or
  //         any value is not finite.
  explicit LocalFrame(const Geodetic& origin);
  ~LocalFrame();
  LocalFrame(const LocalFrame& other);
  LocalFrame& operator=(const LocalFrame& other);

  const Geodetic& origin() const { return origin_; }

  // [m] [enu] of a WGS84 position. @throws std::invalid_argument as the constructor.
  Eigen::Vector3d to_enu(const Geodetic& p) const;
  // WGS84 position of a point given in [m] [enu]. @throws std::invalid_argument if not finite.
  Geodetic to_geodetic(const Eigen::Vector3d& enu) const;

 private:
  Geodetic origin_;
  std::unique_ptr<GeographicLib::LocalCartesian> proj_;
};

}  // namespace aerie
