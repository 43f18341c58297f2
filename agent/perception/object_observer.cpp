#include "agent/perception/object_observer.hpp"

#include <cmath>
#include <stdexcept>

#include "agent/perception/inverse_projection.hpp"

namespace aerie::perception {
namespace {

bool same(const hal::CameraIntrinsics& a, const hal::CameraIntrinsics& b) {
  return a.model == b.model && a.width == b.width && a.height == b.height && a.fx == b.fx &&
         a.fy == b.fy && a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2;
}

}  // namespace

std::vector<Observation> locate(const std::vector<Detection>& detections,
                                const Eigen::Vector3d& normal_camera) {
  std::vector<Observation> out;
  for (const Detection& d : detections) {
    if (d.object_class == ObjectClass::kOutlier || !d.end1_n || !d.end2_n) continue;
    const auto pair =
        two_point_inverse_projection(*d.end1_n, *d.end2_n, normal_camera, d.known_distance_m);
    if (!pair) continue;
    Observation o;
    o.detection = d;
    o.camera_m = pair->mid();
    out.push_back(std::move(o));
  }
  return out;
}

double distance_along_axis(double camera_height_m, const Eigen::Vector3d& normal_camera) {
  const double c = std::abs(normal_camera.normalized().z());
  return c > 0.2 ? camera_height_m / c : camera_height_m;
}

ObjectObserver::ObjectObserver(PerceptionConfig config) : config_(std::move(config)) {}

std::vector<Observation> ObjectObserver::observe(const hal::CameraFrame& frame,
                                                 const Eigen::Quaterniond& enu_from_body,
                                                 const Eigen::Vector3d& body_in_enu,
                                                 double ground_height_m, Resolution resolution) {
  const auto& k = frame.intrinsics;
  if (!frame.bgr || frame.bgr->size() != static_cast<std::size_t>(k.width) * k.height * 3)
    throw std::invalid_argument("observer: a camera frame without an image of its size");
  if (!detector_ || !same(detector_->intrinsics(), k))
    detector_ = std::make_unique<Detector>(config_, k);
  const Eigen::Vector3d camera_enu = body_in_enu + enu_from_body * frame.camera_in_body;
  const double height = camera_enu.z() - ground_height_m;
  if (!(height > 0)) throw std::invalid_argument("observer: the camera is not above the ground");
  const Eigen::Vector3d normal = ground_normal_in_camera(enu_from_body, frame.body_from_camera);
  // The HAL's image is immutable; the detector only reads it.
  const cv::Mat image(k.height, k.width, CV_8UC3, const_cast<std::uint8_t*>(frame.bgr->data()));
  std::vector<Observation> out =
      locate(detector_->detect(image, distance_along_axis(height, normal), resolution), normal);
  for (Observation& o : out)
    o.enu_m = camera_to_enu(o.camera_m, frame.body_from_camera, frame.camera_in_body, enu_from_body,
                            body_in_enu);
  return out;
}

}  // namespace aerie::perception
