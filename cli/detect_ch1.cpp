#include "cli/detect_ch1.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "agent/agent_params.hpp"
#include "agent/hal/sim/camera_params.hpp"
#include "agent/landing/deck_plane.hpp"
#include "agent/landing/platform_detector.hpp"
#include "protocol/atomic_file.hpp"
#include "protocol/config.hpp"

namespace aerie::cli {
namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

void draw(cv::Mat& img, const landing::PlatformDetector& det,
          const std::vector<landing::PlatformDetection>& found, const landing::DeckPlane& plane) {
  for (const auto& s : det.trace().segments) {
    const auto a = plane.to_pixel(s.a, 1e4), b = plane.to_pixel(s.b, 1e4);
    if (a && b)
      cv::line(img, cv::Point2d(a->x(), a->y()), cv::Point2d(b->x(), b->y()),
               cv::Scalar(0, 200, 255), 1, cv::LINE_AA);
  }
  for (const auto& d : found) {
    const cv::Scalar c = d.detector == landing::DetectorKind::kQuad ? cv::Scalar(0, 255, 0)
                                                                    : cv::Scalar(255, 0, 255);
    const cv::Point2d p(d.pixel.x(), d.pixel.y());
    cv::drawMarker(img, p, c, cv::MARKER_CROSS, 16, 2);
    cv::putText(img, fmt::format("{} {:.2f}", lower(std::string(name_of(d.detector))), d.score),
                p + cv::Point2d(8, -8), cv::FONT_HERSHEY_SIMPLEX, 0.45, c, 1, cv::LINE_AA);
  }
}

}  // namespace

int detect_ch1(const DetectCh1Options& o) {
  if (o.camera.empty() || o.images.empty() || !(o.altitude_m > 0)) {
    fmt::print(stderr, "aerie detect --ch1: needs --camera FILE, --altitude M > 0 and images\n");
    return 2;
  }
  hal::CameraParams cam;
  AgentConfig agent;
  try {
    const Config file = Config::load(o.camera);
    const auto c = file.child_if("camera");
    cam = hal::CameraParams::from_config(c ? *c : file, hal::CameraParams::ch1());
    if (c) c->reject_unknown();
    file.reject_unknown();
    if (!o.params.empty()) agent = load_agent_params(o.params);
  } catch (const ConfigError& e) {
    fmt::print(stderr, "aerie detect --ch1: {}\n", e.what());
    return 2;
  }
  std::optional<landing::PlatformDetector> det;
  try {
    det.emplace(landing::CameraModel(cam.intrinsics, cam.max_view_angle_rad),
                agent.platform.detector);
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "aerie detect --ch1: {}: {}\n", o.camera.string(), e.what());
    return 2;
  }
  const auto& k = cam.intrinsics;
  const Eigen::Isometry3d pose = landing::nadir_pose(o.altitude_m);
  nlohmann::json images = nlohmann::json::array();
  std::vector<std::pair<std::filesystem::path, cv::Mat>> drawings;
  for (const auto& path : o.images) {
    const cv::Mat img = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (img.empty()) {
      fmt::print(stderr, "aerie detect --ch1: {}: not an image OpenCV can read\n", path.string());
      return 2;
    }
    if (img.cols != k.width || img.rows != k.height) {
      fmt::print(stderr, "aerie detect --ch1: {}: {} x {} px, the camera is {} x {}\n",
                 path.string(), img.cols, img.rows, k.width, k.height);
      return 2;
    }
    const auto found = det->detect(img, pose, 0.0);
    nlohmann::json list = nlohmann::json::array();
    for (const auto& d : found)
      list.push_back({{"u", d.pixel.x()},
                      {"v", d.pixel.y()},
                      {"detector", lower(std::string(name_of(d.detector)))},
                      {"score", d.score}});
    images.push_back({{"path", path.string()}, {"detections", list}});
    if (!o.draw.empty()) {
      cv::Mat out = img.clone();
      draw(out, *det, found, landing::DeckPlane(det->camera(), pose, 0.0));
      drawings.emplace_back(o.draw / (path.stem().string() + ".png"), out);
    }
  }
  const std::string text = nlohmann::json{{"images", images}}.dump(2) + "\n";
  try {
    if (o.json.empty())
      fmt::print("{}", text);
    else
      write_file_atomically(o.json, text);
    if (!o.draw.empty()) {
      std::filesystem::create_directories(o.draw);
      for (const auto& [file, m] : drawings) {
        std::vector<std::uint8_t> png;
        cv::imencode(".png", m, png);
        write_file_atomically(
            file, std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie detect --ch1: {}\n", e.what());
    return 2;
  }
  return 0;
}

}  // namespace aerie::cli
