// `aerie detect` (the real binary) on saved frames gives the same detections as the agent's
// library calls on the same frames (Detector::detect, locate() with the nadir normal), at full
// and quarter resolution; it draws; it refuses bad input with exit code 2 and writes nothing.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "agent/hal/sim/camera_renderer.hpp"
#include "agent/perception/detector.hpp"
#include "agent/perception/object_observer.hpp"
#include "tests/agent/perception/rendered_scenes.hpp"

namespace aerie {
namespace {

namespace fs = std::filesystem;

const std::string kAerie = std::string(AERIE_BIN_DIR) + "/aerie";

struct Dir {
  fs::path path;
  explicit Dir(const std::string& name) : path(fs::temp_directory_path() / name) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
};

int run(const std::string& args, const fs::path& log) {
  const int rc = std::system((kAerie + " detect " + args + " > " + log.string() + " 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// Camera file of the ch3 preset, written out key by key as an operator would.
void write_camera(const fs::path& file, const hal::CameraIntrinsics& k) {
  std::ofstream(file) << "model: pinhole_radial\nresolution: [" << k.width << ", " << k.height
                      << "]\nintrinsics: {fx: " << k.fx << ", fy: " << k.fy << ", cx: " << k.cx
                      << ", cy: " << k.cy << "}\ndistortion: {k1: " << k.k1 << ", k2: " << k.k2
                      << "}\n";
}

TEST(AerieDetect, SameDetectionsAsTheLibraryOnSavedFrames) {
  Dir dir("aerie_detect_test");
  const hal::CameraConfig config = hal::ch3_camera();
  const hal::CameraRenderer cam(config);
  write_camera(dir.path / "camera.yaml", config.intrinsics);
  const double altitude = 5;
  std::string images;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    perception::testing::SceneSpec spec;
    spec.height_m = altitude;
    spec.max_tilt_rad = 0;
    const auto s = perception::testing::render_scene(cam, spec, seed);
    const fs::path p = dir.path / ("frame" + std::to_string(seed) + ".png");
    ASSERT_TRUE(cv::imwrite(p.string(), s.bgr));
    images += ' ';
    images += p.string();
  }
  fs::create_directories(dir.path / "drawn");
  for (const bool quarter : {false, true}) {
    const fs::path json = dir.path / "out.json";
    ASSERT_EQ(run("--camera " + (dir.path / "camera.yaml").string() + " --altitude 5 --json " +
                      json.string() + " --draw " + (dir.path / "drawn").string() +
                      (quarter ? " --quarter" : "") + images,
                  dir.path / "log.txt"),
              0)
        << read(dir.path / "log.txt");
    const auto doc = nlohmann::json::parse(read(json));
    const perception::Detector detector({}, config.intrinsics);
    ASSERT_EQ(doc["images"].size(), 3U);
    int objects = 0;
    for (const auto& img : doc["images"]) {
      const cv::Mat frame = cv::imread(img["path"].get<std::string>(), cv::IMREAD_COLOR);
      const auto expected =
          perception::locate(detector.detect(frame, altitude,
                                             quarter ? perception::Resolution::kQuarter
                                                     : perception::Resolution::kFull),
                             {0, 0, -1});
      ASSERT_EQ(img["detections"].size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        const auto& d = img["detections"][i];
        const auto& e = expected[i];
        EXPECT_DOUBLE_EQ(d["u"].get<double>(), e.detection.centre_px.x());
        EXPECT_DOUBLE_EQ(d["v"].get<double>(), e.detection.centre_px.y());
        EXPECT_EQ(d["colour"], perception::colour_label(e.detection.colour));
        EXPECT_EQ(d["class"],
                  e.detection.object_class == perception::ObjectClass::kSmall ? "small" : "large");
        EXPECT_DOUBLE_EQ(d["x_m"].get<double>(), e.camera_m.x());
        EXPECT_DOUBLE_EQ(d["y_m"].get<double>(), e.camera_m.y());
        ++objects;
      }
    }
    EXPECT_GE(objects, 15);
    for (int seed = 1; seed <= 3; ++seed)
      EXPECT_TRUE(fs::exists(dir.path / "drawn" / ("frame" + std::to_string(seed) + ".png")));
    EXPECT_NE(read(dir.path / "log.txt").find("small"), std::string::npos);
  }
}

TEST(AerieDetect, RefusesBadInputAndWritesNothing) {
  Dir dir("aerie_detect_bad");
  const hal::CameraConfig config = hal::ch3_camera();
  const fs::path camera = dir.path / "camera.yaml", json = dir.path / "out.json";
  write_camera(camera, config.intrinsics);
  const fs::path small = dir.path / "small.png";
  ASSERT_TRUE(cv::imwrite(small.string(), cv::Mat(100, 120, CV_8UC3, cv::Scalar(90, 120, 100))));
  const fs::path log = dir.path / "log.txt";
  const std::string out = " --json " + json.string();
  EXPECT_EQ(run("--camera " + camera.string() + " --altitude 5" + out + " " + small.string(), log),
            2);
  EXPECT_NE(read(log).find("120 x 100 pixels, the camera's are 2048 x 1536"), std::string::npos)
      << read(log);
  EXPECT_EQ(run("--camera " + camera.string() + " --altitude 5" + out + " /no/such.png", log), 2);
  EXPECT_NE(read(log).find("/no/such.png"), std::string::npos);
  EXPECT_EQ(run("--camera " + camera.string() + out + " " + small.string(), log), 2);
  EXPECT_NE(read(log).find("--altitude"), std::string::npos);
  std::ofstream(dir.path / "bad_camera.yaml") << "model: pinhole_radial\nfocal: 3\n";
  EXPECT_EQ(run("--camera " + (dir.path / "bad_camera.yaml").string() + " --altitude 5" + out +
                    " " + small.string(),
                log),
            2);
  EXPECT_NE(read(log).find("focal"), std::string::npos) << read(log);
  std::ofstream(dir.path / "bad_params.yaml") << "colour:\n  red:\n    a: [80, 20]\n";
  EXPECT_EQ(
      run("--camera " + camera.string() + " --params " + (dir.path / "bad_params.yaml").string() +
              " --altitude 5" + out + " " + small.string(),
          log),
      2);
  EXPECT_NE(read(log).find("bad_params.yaml:3"), std::string::npos) << read(log);
  EXPECT_FALSE(fs::exists(json));
}

}  // namespace
}  // namespace aerie
