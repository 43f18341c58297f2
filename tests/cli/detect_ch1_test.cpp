// `aerie detect --ch1` through the real binary on frames the simulator renders and saves as PNG:
// the deck centre's pixel in the JSON, nothing on empty ground, the drawings, and bad input
// refused with exit code 2, naming the file, and nothing written.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>

#include "aerie_msgs/body_state_t.hpp"
#include "agent/hal/sim/camera_renderer.hpp"

namespace {

namespace fs = std::filesystem;

struct Dir {
  fs::path path;
  Dir() {
    path =
        fs::temp_directory_path() /
        ("aerie_detect_ch1_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Dir() { fs::remove_all(path); }
};

// A frame of the ch1 camera `height` metres over the deck at (0.8, -0.5) (or empty ground);
// returns the deck centre's pixel.
cv::Point2d save_frame(const fs::path& file, double height, bool platform) {
  const aerie::hal::CameraRenderer cam(aerie::hal::ch1_camera());
  aerie::hal::CameraScene scene;
  if (platform)
    scene.bodies.push_back(
        {aerie_msgs::body_state_t::KIND_PLATFORM, 0, {0.8, -0.5, 1.5}, 0.5, 1.5, 0});
  const auto pose =
      aerie::hal::nadir_camera_pose({0, 0, 1.5 + height}, Eigen::Quaterniond::Identity());
  cv::Mat img;
  cam.render(scene, pose, 3.0, img);
  cv::imwrite(file.string(), img);
  cv::Point2d px;
  cam.project(pose.inverse() * Eigen::Vector3d(0.8, -0.5, 1.5), px);
  return px;
}

void write(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

const char* kCamera =
    "model: equidistant\nresolution: [752, 480]\nintrinsics: {fx: 338, fy: 338, cx: 375.5, cy: "
    "239.5}\nmax_view_angle_deg: 71.62\n";

int aerie(const std::string& args, const fs::path& err) {
  const std::string cmd =
      std::string(AERIE_BIN_DIR) + "/aerie detect " + args + " >/dev/null 2>" + err.string();
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& f) {
  std::ifstream in(f);
  return {std::istreambuf_iterator<char>(in), {}};
}

TEST(DetectCh1, WritesTheDeckCentreOfEachImage) {
  Dir d;
  const cv::Point2d truth = save_frame(d.path / "deck.png", 4.0, true);
  save_frame(d.path / "empty.png", 4.0, false);
  write(d.path / "cam.yaml", kCamera);
  const fs::path json = d.path / "out.json";
  ASSERT_EQ(aerie("--ch1 --camera " + (d.path / "cam.yaml").string() + " --altitude 4 " +
                      (d.path / "deck.png").string() + " " + (d.path / "empty.png").string() +
                      " --json " + json.string() + " --draw " + (d.path / "drawn").string(),
                  d.path / "err.txt"),
            0)
      << slurp(d.path / "err.txt");
  const auto j = nlohmann::json::parse(slurp(json));
  ASSERT_EQ(j["images"].size(), 2U);
  const auto& found = j["images"][0]["detections"];
  ASSERT_FALSE(found.empty());
  for (const auto& x : found) {
    EXPECT_NEAR(x["u"].get<double>(), truth.x, 3.0);
    EXPECT_NEAR(x["v"].get<double>(), truth.y, 3.0);
    const auto kind = x["detector"].get<std::string>();
    EXPECT_TRUE(kind == "quad" || kind == "cross") << kind;
    EXPECT_GT(x["score"].get<double>(), 0.0);
  }
  EXPECT_EQ(j["images"][0]["path"], (d.path / "deck.png").string());
  EXPECT_TRUE(j["images"][1]["detections"].empty());
  EXPECT_TRUE(fs::exists(d.path / "drawn" / "deck.png"));
  EXPECT_TRUE(fs::exists(d.path / "drawn" / "empty.png"));
}

TEST(DetectCh1, RefusesBadInputAndWritesNothing) {
  Dir d;
  save_frame(d.path / "deck.png", 4.0, true);
  write(d.path / "cam.yaml", kCamera);
  write(d.path / "typo.yaml", std::string(kCamera) + "max_veiw_angle_deg: 60\n");
  write(d.path / "small.yaml",
        "model: equidistant\nresolution: [376, 240]\nintrinsics: {fx: 169, fy: 169, cx: 187.5, cy: "
        "119.5}\n");
  write(d.path / "not_an_image.png", "hello");
  const fs::path json = d.path / "out.json";
  const std::string tail = " --json " + json.string();
  const fs::path err = d.path / "err.txt";
  const std::string cam = " --camera " + (d.path / "cam.yaml").string();
  const std::string img = " " + (d.path / "deck.png").string();
  // Unknown key in the camera file: file, line and key.
  EXPECT_EQ(
      aerie("--ch1 --camera " + (d.path / "typo.yaml").string() + " --altitude 4" + img + tail,
            err),
      2);
  EXPECT_NE(slurp(err).find("max_veiw_angle_deg"), std::string::npos) << slurp(err);
  // The image is not the camera's size.
  EXPECT_EQ(
      aerie("--ch1 --camera " + (d.path / "small.yaml").string() + " --altitude 4" + img + tail,
            err),
      2);
  EXPECT_NE(slurp(err).find("752 x 480 px"), std::string::npos) << slurp(err);
  // Not an image.
  EXPECT_EQ(
      aerie("--ch1" + cam + " --altitude 4 " + (d.path / "not_an_image.png").string() + tail, err),
      2);
  EXPECT_NE(slurp(err).find("not_an_image.png"), std::string::npos) << slurp(err);
  // No altitude. (Without --ch1 it is the Challenge 3 detector: tests/cli/detect_test.cpp.)
  EXPECT_EQ(aerie("--ch1" + cam + img + tail, err), 2);
  EXPECT_FALSE(fs::exists(json));
}

}  // namespace
