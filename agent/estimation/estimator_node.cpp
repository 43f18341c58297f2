#include "agent/estimation/estimator_node.hpp"

namespace aerie::estimation {

EstimatorNode::EstimatorNode(hal::Hal& hal, Executor& ex, LocalFrame frame, EskfConfig config)
    : hal_(hal), ex_(ex), frame_(std::move(frame)), eskf_(std::move(config)) {
  hal_.on_imu([this](const hal::ImuSample& s) {
    if (auto e = eskf_.add_imu(s)) {
      latest_ = *e;
      if (on_estimate) on_estimate(*e);
    }
    if (on_imu) on_imu(s);
  });
  hal_.on_odometry([this](const hal::VioOdometry& o) {
    eskf_.add_vio(o);
    if (on_odometry) on_odometry(o);
  });
  hal_.on_gnss([this](const hal::GnssFix& g) {
    fix_ = g.fix;
    Eigen::Vector3d enu = Eigen::Vector3d::Zero();
    if (g.fix != hal::FixType::kNone)
      enu = frame_.to_enu({g.latitude_deg, g.longitude_deg, g.height_m});
    eskf_.add_rtk(g.stamp, enu, g.fix);
    if (on_gnss) on_gnss(g);
  });
}

EstimatorNode::~EstimatorNode() {
  hal_.on_imu({});
  hal_.on_odometry({});
  hal_.on_gnss({});
}

PreflightResult EstimatorNode::preflight(const PreflightConfig& c) const {
  return eskf_.preflight(ex_.now(), c);
}

}  // namespace aerie::estimation
