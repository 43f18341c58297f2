#include "protocol/geodesy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace aerie {
namespace {

TEST(Geodesy, RoundTripsToMillimetresOver10Km) {
  const LocalFrame frame(Geodetic{24.4672, 54.6031, 5.0});
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> horiz(-10000, 10000), vert(-100, 500);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d p(horiz(rng), horiz(rng), vert(rng));
    const Eigen::Vector3d back = frame.to_enu(frame.to_geodetic(p));
    EXPECT_LT((back - p).norm(), 1e-3) << p.transpose();
  }
}

TEST(Geodesy, MatchesKnownDistances) {
  const LocalFrame frame(Geodetic{0, 0, 0});
  // One degree of longitude on the equator of the WGS84 ellipsoid: a * pi / 180.
  const Eigen::Vector3d e = frame.to_enu(Geodetic{0, 1e-3, 0});
  EXPECT_NEAR(e.x(), 6378137.0 * M_PI / 180 * 1e-3, 1e-3);
  EXPECT_NEAR(e.y(), 0, 1e-6);
  const Eigen::Vector3d up = frame.to_enu(Geodetic{0, 0, 10});
  EXPECT_NEAR(up.z(), 10, 1e-9);
}

TEST(Geodesy, OriginIsZero) {
  const Geodetic o{47.3769, 8.5417, 408};
  const LocalFrame frame(o);
  EXPECT_LT(frame.to_enu(o).norm(), 1e-9);
  const Geodetic g = frame.to_geodetic(Eigen::Vector3d::Zero());
  EXPECT_NEAR(g.latitude_deg, o.latitude_deg, 1e-12);
  EXPECT_NEAR(g.longitude_deg, o.longitude_deg, 1e-12);
  EXPECT_NEAR(g.height_m, o.height_m, 1e-6);
}

TEST(Geodesy, RejectsOutOfRangeInput) {
  EXPECT_THROW(LocalFrame(Geodetic{91, 0, 0}), std::invalid_argument);
  EXPECT_THROW(LocalFrame(Geodetic{0, 181, 0}), std::invalid_argument);
  EXPECT_THROW(LocalFrame(Geodetic{NAN, 0, 0}), std::invalid_argument);
  const LocalFrame frame(Geodetic{0, 0, 0});
  EXPECT_THROW(frame.to_enu(Geodetic{-90.5, 0, 0}), std::invalid_argument);
  EXPECT_THROW(frame.to_geodetic(Eigen::Vector3d(INFINITY, 0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace aerie
