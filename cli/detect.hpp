// `aerie detect`: the on-board object detector on saved frames, for tuning the colour thresholds
// and checking a camera offline.
//
//   aerie detect --camera CAMERA.yaml --altitude METRES IMAGE... [--json FILE] [--draw DIR]
//                [--params FILE] [--quarter]
//   aerie detect --print-params | --print-params-yaml
//   aerie detect --ch1 ...: the Challenge 1 platform detectors instead (cli/detect_ch1.hpp)
//
// CAMERA.yaml holds a scenario's camera keys (`model`, `resolution`, `intrinsics` {fx, fy, cx,
// cy}, `distortion` {k1, k2}, ...; over the ch3 preset); the altitude is the camera's height over
// the ground, nadir assumed. One line per small disc and large object on stdout; --json writes
// {"images": [{"path", "detections": [{"u", "v", "colour", "class", "x_m", "y_m"}]}]} (u, v: the
// object centre's pixel in the distorted input image; x, y [m]: its position on the ground
// relative to the nadir point, camera axes); --draw writes each image with its detections drawn
// (DIR/<name>.png; outliers grey). --params: the perception parameter file
// (deploy/agent/perception.yaml), --quarter: quarter resolution, as while servoing. The
// detections are perception::Detector's and the positions perception::locate()'s, the calls the
// agent makes.
//
// Exit codes: 0 done, 2 bad input (a missing or unreadable file, an image of another size, a bad
// camera or parameter file; nothing written).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace CLI {
class App;
}

namespace aerie::cli {

struct DetectOptions {
  std::filesystem::path camera;
  double altitude_m = 0;
  std::vector<std::filesystem::path> images;
  std::filesystem::path json;
  std::filesystem::path draw;
  std::filesystem::path params;
  bool quarter = false;
  bool ch1 = false;  // Challenge 1: the landing platform's detectors (cli/detect_ch1.hpp)
  bool print_params = false;
  bool print_params_yaml = false;
};

// Declares the subcommand and its options on `app`, bound to `options`.
CLI::App* add_detect_command(CLI::App& app, DetectOptions& options);

int run_detect(const DetectOptions& options);

}  // namespace aerie::cli
