#include "agent/perception/perception_params.hpp"

#include <array>

namespace aerie::params {

perception::Interval Value<perception::Interval>::read(const Config& c, std::string_view key) {
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 2) throw c.error(key, "expected 2 numbers [low, high]");
  if (v[0] > v[1]) throw c.error(key, "the low end exceeds the high end");
  return {v[0], v[1]};
}

std::string Value<perception::Interval>::show(const perception::Interval& v) {
  const std::array<double, 2> lh{v.lo, v.hi};
  return format_list(lh);
}

std::array<double, 3> Value<std::array<double, 3>>::read(const Config& c, std::string_view key) {
  const auto v = c.get<std::vector<double>>(key);
  if (v.size() != 3) throw c.error(key, "expected 3 numbers [b, g, r]");
  return {v[0], v[1], v[2]};
}

}  // namespace aerie::params

namespace aerie::perception {
namespace {

using params::Range;
using P = PerceptionConfig;
using S = ShapeThresholds;

void add_box(params::Table<P>& t, const std::string& name, LabBox ColourBoxes::*box) {
  const std::string prefix = "colour." + name + ".";
  t.add(prefix + "l", "-", Range::between(0, 100),
        "L* (lightness) interval of " + name + " after white balance.", &P::colours, box,
        &LabBox::l);
  t.add(prefix + "a", "-", Range::between(-128, 128),
        "a* (green - red) interval of " + name + " after white balance.", &P::colours, box,
        &LabBox::a);
  t.add(prefix + "b", "-", Range::between(-128, 128),
        "b* (blue - yellow) interval of " + name + " after white balance.", &P::colours, box,
        &LabBox::b);
}

params::Table<P> build() {
  params::Table<P> t;
  t.add("white_balance", "-", Range::between(0.2, 5),
        "Gains on the (B, G, R) channels before the colour boxes apply.", &P::white_balance);
  add_box(t, "red", &ColourBoxes::red);
  add_box(t, "green", &ColourBoxes::green);
  add_box(t, "blue", &ColourBoxes::blue);
  add_box(t, "yellow", &ColourBoxes::yellow);
  add_box(t, "orange", &ColourBoxes::orange);

  t.add("shape.disc.max_ellipse_variance", "-", Range::between(0, 1),
        "Largest ellipse variance (spread of the contour's Mahalanobis radius) of a small disc.",
        &P::shape, &S::disc_max_ellipse_variance);
  t.add("shape.disc.max_eccentricity", "-", Range::between(0, 1),
        "Largest eccentricity of the region's inertia ellipse of a small disc.", &P::shape,
        &S::disc_max_eccentricity);
  t.add("shape.disc.min_solidity", "-", Range::between(0, 1),
        "Smallest solidity (area / convex hull area) of a small disc.", &P::shape,
        &S::disc_min_solidity);
  t.add("shape.disc.min_convexity", "-", Range::between(0, 1),
        "Smallest convexity (convex hull perimeter / contour perimeter) of a small disc.",
        &P::shape, &S::disc_min_convexity);
  t.add("shape.disc.size_ratio", "-", Range::between(0, 10),
        "Measured / expected diameter of a small disc (the expected one from the altitude).",
        &P::shape, &S::disc_size_ratio);
  t.add("shape.large.min_elongation", "-", Range::between(1, 100),
        "Smallest length / width of a large object.", &P::shape, &S::large_min_elongation);
  t.add("shape.large.min_solidity", "-", Range::between(0, 1),
        "Smallest solidity of a large object.", &P::shape, &S::large_min_solidity);
  t.add("shape.large.width_ratio", "-", Range::between(0, 10),
        "Measured / expected width of a large object.", &P::shape, &S::large_width_ratio);
  t.add("shape.large.max_length_ratio", "-", Range::between(0, 10),
        "Largest measured / expected length of a large object.", &P::shape,
        &S::large_max_length_ratio);

  t.add("size.small_diameter_m", "m", Range::between(0.01, 10), "Diameter of a small disc.",
        &P::small_diameter_m);
  t.add("size.large_length_m", "m", Range::between(0.01, 20), "Length of a large object.",
        &P::large_length_m);
  t.add("size.large_width_m", "m", Range::between(0.01, 10), "Width of a large object.",
        &P::large_width_m);

  t.add("search.coarse_step_px", "px", Range::between(1, 16),
        "The coarse search samples one pixel in this many, in both directions.",
        &P::coarse_step_px);
  t.add("search.coarse_min_samples", "-", Range::between(1, 100),
        "Connected coarse samples of one colour that make a candidate.", &P::coarse_min_samples);
  t.add("search.morphology_px", "px", Range::between(1, 15),
        "Side of the square of the opening and closing at full resolution.", &P::morphology_px);
  return t;
}

}  // namespace

const params::Table<PerceptionConfig>& perception_params() {
  static const params::Table<PerceptionConfig> table = build();
  return table;
}

PerceptionConfig load_perception_params(const std::filesystem::path& file, PerceptionConfig base) {
  return perception_params().load(file, base);
}

}  // namespace aerie::perception
