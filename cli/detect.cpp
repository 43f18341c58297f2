#include "cli/detect.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "agent/hal/sim/camera_params.hpp"
#include "agent/perception/detector.hpp"
#include "agent/perception/object_observer.hpp"
#include "agent/perception/perception_params.hpp"
#include "protocol/atomic_file.hpp"
#include "protocol/config.hpp"

namespace aerie::cli {
namespace {

using perception::Detection;
using perception::ObjectClass;

// Input the user can fix: reported with exit code 2.
struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

hal::CameraIntrinsics load_camera(const std::filesystem::path& file) {
  const Config c = Config::load(file);
  const hal::CameraParams p = hal::CameraParams::from_config(c, hal::CameraParams::ch3());
  c.reject_unknown();
  return p.intrinsics;
}

cv::Scalar draw_colour(perception::Colour c) {
  switch (c) {
    case perception::Colour::kRed:
      return {0, 0, 255};
    case perception::Colour::kGreen:
      return {0, 255, 0};
    case perception::Colour::kBlue:
      return {255, 0, 0};
    case perception::Colour::kYellow:
      return {0, 255, 255};
    case perception::Colour::kOrange:
      return {0, 140, 255};
    default:
      return {255, 255, 255};
  }
}

std::string class_label(ObjectClass c) { return c == ObjectClass::kSmall ? "small" : "large"; }

struct ImageResult {
  std::filesystem::path path;
  std::vector<perception::Observation> objects;
  std::vector<Detection> outliers;
};

void draw(const cv::Mat& image, const ImageResult& r, const std::filesystem::path& file) {
  cv::Mat out = image.clone();
  for (const Detection& d : r.outliers)
    cv::polylines(out, d.contour, true, cv::Scalar(128, 128, 128), 1);
  for (const auto& o : r.objects) {
    const Detection& d = o.detection;
    const cv::Scalar c = draw_colour(d.colour);
    cv::polylines(out, d.contour, true, c, 2);
    const cv::Point centre(static_cast<int>(std::lround(d.centre_px.x())),
                           static_cast<int>(std::lround(d.centre_px.y())));
    cv::drawMarker(out, centre, c, cv::MARKER_CROSS, 12, 2);
    cv::putText(out,
                fmt::format("{} {} ({:.2f}, {:.2f}) m", perception::colour_label(d.colour),
                            class_label(d.object_class), o.camera_m.x(), o.camera_m.y()),
                centre + cv::Point(14, -14), cv::FONT_HERSHEY_SIMPLEX, 0.6, c, 2);
  }
  std::vector<std::uint8_t> png;
  if (!cv::imencode(".png", out, png)) throw std::runtime_error("cannot encode " + file.string());
  write_file_atomically(file,
                        std::string_view(reinterpret_cast<const char*>(png.data()), png.size()));
}

}  // namespace

CLI::App* add_detect_command(CLI::App& app, DetectOptions& o) {
  auto* cmd = app.add_subcommand(
      "detect", "run the on-board object detector on saved frames (tuning, camera checks)");
  cmd->add_option("images", o.images, "images to detect in (PNG, JPEG, ...)");
  cmd->add_option("--camera", o.camera, "camera file: a scenario's camera keys");
  cmd->add_option("--altitude", o.altitude_m, "camera height over the ground [m], nadir assumed");
  cmd->add_option("--json", o.json, "write the detections of every image as JSON");
  cmd->add_option("--draw", o.draw, "write each image with its detections drawn into DIR");
  cmd->add_option("--params", o.params, "perception parameter file (deploy/agent/perception.yaml)");
  cmd->add_flag("--quarter", o.quarter, "detect at quarter resolution (as while servoing)");
  cmd->add_flag("--ch1", o.ch1,
                "Challenge 1: the landing platform's quad and cross detectors (--params: the "
                "aerie-agent parameter file, platform.detector.*)");
  cmd->add_flag("--print-params", o.print_params, "print the perception parameter table");
  cmd->add_flag("--print-params-yaml", o.print_params_yaml,
                "print a perception parameter file with every default");
  return cmd;
}

int run_detect(const DetectOptions& o) {
  const auto& table = perception::perception_params();
  if (o.print_params) {
    params::print_table(std::cout, table.specs());
    return 0;
  }
  if (o.print_params_yaml) {
    std::cout << table.yaml();
    return 0;
  }
  std::vector<ImageResult> results;
  std::vector<cv::Mat> images;
  try {
    if (o.camera.empty()) throw BadInput("--camera CAMERA.yaml is required");
    if (!(o.altitude_m > 0)) throw BadInput("--altitude METRES (> 0) is required");
    if (o.images.empty()) throw BadInput("no images given");
    const hal::CameraIntrinsics k = load_camera(o.camera);
    const perception::PerceptionConfig config = o.params.empty()
                                                    ? perception::PerceptionConfig{}
                                                    : perception::load_perception_params(o.params);
    if (!o.draw.empty() && !std::filesystem::is_directory(o.draw))
      throw BadInput(o.draw.string() + ": not a directory");
    const perception::Detector detector(config, k);
    const Eigen::Vector3d nadir(0, 0, -1);  // the ground's normal in a nadir camera's frame
    for (const auto& path : o.images) {
      cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
      if (image.empty()) throw BadInput(path.string() + ": cannot read the image");
      if (image.cols != k.width || image.rows != k.height)
        throw BadInput(fmt::format("{}: {} x {} pixels, the camera's are {} x {}", path.string(),
                                   image.cols, image.rows, k.width, k.height));
      const auto dets = detector.detect(
          image, o.altitude_m,
          o.quarter ? perception::Resolution::kQuarter : perception::Resolution::kFull);
      ImageResult r;
      r.path = path;
      r.objects = perception::locate(dets, nadir);
      for (const Detection& d : dets)
        if (d.object_class == ObjectClass::kOutlier) r.outliers.push_back(d);
      results.push_back(std::move(r));
      images.push_back(std::move(image));
    }
  } catch (const BadInput& e) {
    fmt::print(stderr, "aerie detect: {}\n", e.what());
    return 2;
  } catch (const ConfigError& e) {
    fmt::print(stderr, "aerie detect: {}\n", e.what());
    return 2;
  }

  nlohmann::json doc;
  doc["images"] = nlohmann::json::array();
  for (const ImageResult& r : results) {
    nlohmann::json dets = nlohmann::json::array();
    fmt::print("{}: {} objects ({} outliers)\n", r.path.string(), r.objects.size(),
               r.outliers.size());
    for (const auto& obj : r.objects) {
      const Detection& d = obj.detection;
      fmt::print("  u {:8.2f}  v {:8.2f}  {:<6}  {:<5}  x {:7.3f} m  y {:7.3f} m\n",
                 d.centre_px.x(), d.centre_px.y(), perception::colour_label(d.colour),
                 class_label(d.object_class), obj.camera_m.x(), obj.camera_m.y());
      dets.push_back({{"u", d.centre_px.x()},
                      {"v", d.centre_px.y()},
                      {"colour", perception::colour_label(d.colour)},
                      {"class", class_label(d.object_class)},
                      {"x_m", obj.camera_m.x()},
                      {"y_m", obj.camera_m.y()}});
    }
    doc["images"].push_back({{"path", r.path.string()}, {"detections", std::move(dets)}});
  }
  try {
    if (!o.json.empty()) write_file_atomically(o.json, doc.dump(2) + "\n");
    for (std::size_t i = 0; i < results.size() && !o.draw.empty(); ++i)
      draw(images[i], results[i], o.draw / (results[i].path.stem().string() + ".png"));
  } catch (const std::exception& e) {
    fmt::print(stderr, "aerie detect: {}\n", e.what());
    return 1;
  }
  return 0;
}

}  // namespace aerie::cli
