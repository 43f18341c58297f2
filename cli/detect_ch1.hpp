// `aerie detect --ch1`: the Challenge 1 platform detectors and their outlier rejection on saved
// camera frames, as on board but without a track prior: a nadir camera `altitude` metres over
// the deck plane. Writes {"images": [{"path", "detections": [{"u", "v", "detector", "score"}]}]}
// (u, v: the deck centre's pixel in the input image; detector "quad" or "cross"), to --json or
// standard output, and with --draw an annotated copy of each image.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace aerie::cli {

struct DetectCh1Options {
  std::filesystem::path camera;  // YAML: the keys of a scenario's `camera` map (or that map)
  double altitude_m = 0;         // [m] camera over the deck plane
  std::vector<std::filesystem::path> images;
  std::filesystem::path json;    // empty: standard output
  std::filesystem::path draw;    // empty: no drawings
  std::filesystem::path params;  // aerie-agent parameter file (platform.detector.*)
};

// Runs it: 0 on success; 2 with a message on stderr naming the file for a bad camera file,
// parameter file or image (nothing is written then).
int detect_ch1(const DetectCh1Options& o);

}  // namespace aerie::cli
