// Undistortion inverts the camera models; the two-point inverse projection recovers points on a
// tilted plane exactly from their pixels and distance; the extrinsics chain to enu.
#include "agent/perception/inverse_projection.hpp"

#include <gtest/gtest.h>

#include <random>

namespace aerie::perception {
namespace {

hal::CameraIntrinsics ch3() {
  hal::CameraIntrinsics k;
  k.width = 2048;
  k.height = 1536;
  k.fx = k.fy = 1024;
  k.cx = 1023.5;
  k.cy = 767.5;
  k.k1 = -0.08;
  k.k2 = 0.01;
  return k;
}

TEST(InverseProjection, UndistortInvertsBothModels) {
  hal::CameraIntrinsics fisheye = ch3();
  fisheye.model = hal::CameraIntrinsics::Model::kEquidistant;
  fisheye.k1 = fisheye.k2 = 0;
  for (const auto& k : {ch3(), fisheye}) {
    for (double u = 0; u < k.width; u += 97)
      for (double v = 0; v < k.height; v += 89) {
        const auto n = undistort_point(k, u, v);
        ASSERT_TRUE(n);
        const auto px = project_point(k, {n->x(), n->y(), 1});
        ASSERT_TRUE(px);
        EXPECT_NEAR(px->x(), u, 1e-6);
        EXPECT_NEAR(px->y(), v, 1e-6);
      }
  }
  EXPECT_FALSE(project_point(ch3(), {0, 0, -1}));
}

TEST(InverseProjection, TwoPointsOnATiltedPlaneAreRecovered) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d normal = Eigen::Vector3d(0.3 * u(rng), 0.3 * u(rng), -1).normalized();
    // A point on the plane 3-8 m away and another `m` from it within the plane.
    const Eigen::Vector3d p1(2 * u(rng), 2 * u(rng), 5.5 + 2.5 * u(rng));
    Eigen::Vector3d t = normal.cross(Eigen::Vector3d(u(rng), u(rng), u(rng))).normalized();
    const double m = 0.2 + 0.1 * std::abs(u(rng));
    const Eigen::Vector3d p2 = p1 + m * t;
    const auto pair = two_point_inverse_projection(p1.head<2>() / p1.z(), p2.head<2>() / p2.z(),
                                                   -normal * 3.0, m);
    ASSERT_TRUE(pair);
    EXPECT_LT((pair->p1 - p1).norm(), 1e-9);
    EXPECT_LT((pair->p2 - p2).norm(), 1e-9);
  }
  // The same ray twice has no solution.
  EXPECT_FALSE(two_point_inverse_projection({0.1, 0.1}, {0.1, 0.1}, {0, 0, -1}, 0.2));
}

TEST(InverseProjection, NormalAndExtrinsicsChainToEnu) {
  // Nadir mounting (image up = body forward), MAV yawed 90 deg at (1, 2, 5).
  Eigen::Matrix3d bc;
  bc << 0, -1, 0, -1, 0, 0, 0, 0, -1;
  const Eigen::Quaterniond body_from_camera(bc);
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d n = ground_normal_in_camera(yaw, body_from_camera);
  EXPECT_LT((n - Eigen::Vector3d(0, 0, -1)).norm(), 1e-12);
  // A point 5 m ahead on the optical axis is below the camera; 1 m along camera x (image right)
  // is body -y, which after the yaw is enu +x.
  const Eigen::Vector3d offset(0.1, 0, -0.05);
  const Eigen::Vector3d p = camera_to_enu({1, 0, 4.95}, body_from_camera, offset, yaw, {1, 2, 5});
  EXPECT_LT((p - Eigen::Vector3d(2, 2.1, 0)).norm(), 1e-12);
}

}  // namespace
}  // namespace aerie::perception
