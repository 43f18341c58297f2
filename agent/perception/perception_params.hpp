// The parameters of the object detector, the ones an operator tunes on the field: the white
// balance, one box in CIE L*a*b* per object colour, the shape thresholds of the classifier and
// the object sizes that gate detections by the altitude. Declared once as a params::Table (YAML
// name, unit, range, a sentence each); deploy/agent/perception.yaml lists every one at its
// default (`aerie detect --print-params-yaml` writes it).
//
// L*a*b* is CIE 1976 under D65 of sRGB-encoded pixels (OpenCV's COLOR_BGR2Lab of float input):
// L* in 0..100, a* and b* roughly -128..127.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

#include "protocol/params.hpp"

namespace aerie::perception {

// A closed interval [lo, hi].
struct Interval {
  double lo = 0, hi = 0;
  bool contains(double v) const { return v >= lo && v <= hi; }
};

// A box in L*a*b*: a pixel (after white balance) is of the colour when all three lie inside.
struct LabBox {
  Interval l, a, b;
};

// The five object colours, in object_color_t order (RED = 1 ... ORANGE = 5).
struct ColourBoxes {
  LabBox red{{12, 75}, {30, 100}, {12, 62}};
  LabBox green{{20, 95}, {-100, -28}, {15, 85}};
  LabBox blue{{5, 65}, {5, 75}, {-115, -30}};
  LabBox yellow{{40, 100}, {-30, 12}, {40, 115}};
  LabBox orange{{30, 92}, {15, 62}, {35, 95}};
};

// Shape thresholds of the classifier (contour features, see agent/perception/shape.hpp).
struct ShapeThresholds {
  // Small disc: round, convex and of the expected diameter.
  double disc_max_ellipse_variance = 0.12;
  double disc_max_eccentricity = 0.80;
  double disc_min_solidity = 0.88;
  double disc_min_convexity = 0.85;
  Interval disc_size_ratio{0.65, 1.5};  // measured / expected diameter
  // Large object: an elongated convex bar of the expected width (it may leave the image).
  double large_min_elongation = 3.0;  // length / width
  double large_min_solidity = 0.80;
  Interval large_width_ratio{0.5, 2.0};  // measured / expected width
  double large_max_length_ratio = 1.4;   // measured / expected length
};

struct PerceptionConfig {
  // Gains on (B, G, R) before the colour boxes: the field white balance.
  std::array<double, 3> white_balance{1, 1, 1};
  ColourBoxes colours;
  ShapeThresholds shape;
  double small_diameter_m = 0.20;  // [m] of the small discs
  double large_length_m = 2.0;     // [m] of the large objects
  double large_width_m = 0.15;     // [m]
  // Coarse search: one sample every `coarse_step_px` pixels (of the resolution detected at) in
  // both directions; a candidate needs `coarse_min_samples` connected samples of one colour.
  int coarse_step_px = 4;
  int coarse_min_samples = 2;
  // Morphological smoothing: open then close with a square of this side at full resolution
  // (scaled down at quarter resolution, at least 3).
  int morphology_px = 3;
};

// The parameter table over PerceptionConfig (built once).
const params::Table<PerceptionConfig>& perception_params();

// The parameters `file` gives, over `base`.
// @throws ConfigError (file:line:col, key) for an unknown key, a value of the wrong type or out
//         of range, an interval whose low end exceeds its high end, or a file that cannot be read.
PerceptionConfig load_perception_params(const std::filesystem::path& file,
                                        PerceptionConfig base = {});

}  // namespace aerie::perception

namespace aerie::params {

// An interval is written as a list of two numbers [lo, hi].
template <>
struct Value<perception::Interval> {
  static std::string type() { return "real[2]"; }
  static perception::Interval read(const Config& c, std::string_view key);
  static std::vector<double> numbers(const perception::Interval& v) { return {v.lo, v.hi}; }
  static std::string show(const perception::Interval& v);
};

// Three gains (B, G, R).
template <>
struct Value<std::array<double, 3>> {
  static std::string type() { return "real[3]"; }
  static std::array<double, 3> read(const Config& c, std::string_view key);
  static std::vector<double> numbers(const std::array<double, 3>& v) { return {v[0], v[1], v[2]}; }
  static std::string show(const std::array<double, 3>& v) { return format_list(v); }
};

}  // namespace aerie::params
