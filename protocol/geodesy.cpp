#include "protocol/geodesy.hpp"

#include <GeographicLib/LocalCartesian.hpp>
#include <cmath>
#include <stdexcept>
#include <string>

namespace aerie {
namespace {

void check(const Geodetic& p, const char* what) {
  if (!std::isfinite(p.latitude_deg) || !std::isfinite(p.longitude_deg) ||
      !std::isfinite(p.height_m)) {
    throw std::invalid_argument(std::string(what) + ": not a finite position");
  }
  if (p.latitude_deg < -90 || p.latitude_deg > 90) {
    throw std::invalid_argument(std::string(what) + ": latitude " + std::to_string(p.latitude_deg) +
                                " is outside -90..90 degrees");
  }
  if (p.longitude_deg < -180 || p.longitude_deg > 180) {
    throw std::invalid_argument(std::string(what) + ": longitude " +
                                std::to_string(p.longitude_deg) + " is outside -180..180 degrees");
  }
}

}  // namespace

LocalFrame::LocalFrame(const Geodetic& origin) : origin_(origin) {
  check(origin, "enu origin");
  proj_ = std::make_unique<GeographicLib::LocalCartesian>(origin.latitude_deg, origin.longitude_deg,
                                                          origin.height_m);
}

LocalFrame::~LocalFrame() = default;

LocalFrame::LocalFrame(const LocalFrame& other)
    : origin_(other.origin_),
      proj_(std::make_unique<GeographicLib::LocalCartesian>(*other.proj_)) {}

LocalFrame& LocalFrame::operator=(const LocalFrame& other) {
  if (this != &other) {
    origin_ = other.origin_;
    proj_ = std::make_unique<GeographicLib::LocalCartesian>(*other.proj_);
  }
  return *this;
}

Eigen::Vector3d LocalFrame::to_enu(const Geodetic& p) const {
  check(p, "position");
  Eigen::Vector3d enu;
  proj_->Forward(p.latitude_deg, p.longitude_deg, p.height_m, enu.x(), enu.y(), enu.z());
  return enu;
}

Geodetic LocalFrame::to_geodetic(const Eigen::Vector3d& enu) const {
  if (!enu.allFinite()) throw std::invalid_argument("enu position is not finite");
  Geodetic p;
  proj_->Reverse(enu.x(), enu.y(), enu.z(), p.latitude_deg, p.longitude_deg, p.height_m);
  return p;
}

}  // namespace aerie
