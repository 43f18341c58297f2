#include "agent/perception/colour_table.hpp"

#include <algorithm>
#include <cctype>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace aerie::perception {
namespace {

// Distance of (l, a, b) to the box centre in units of its half sides (max norm).
double box_distance(const LabBox& box, double l, double a, double b) {
  auto d = [](const Interval& i, double v) {
    const double half = std::max(1e-9, (i.hi - i.lo) / 2);
    return std::abs(v - (i.lo + i.hi) / 2) / half;
  };
  return std::max({d(box.l, l), d(box.a, a), d(box.b, b)});
}

}  // namespace

std::string colour_label(Colour c) {
  std::string s(name_of(c));
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

ColourTable::ColourTable(const PerceptionConfig& config) {
  constexpr int n = 1 << kBits;
  constexpr int bins = n * n * n;
  // Bin centres as float BGR in 0..1 (white balance applied, clipped as a camera would), then
  // one conversion of all of them.
  cv::Mat bgr(bins, 1, CV_32FC3);
  const auto& wb = config.white_balance;
  for (int i = 0; i < bins; ++i) {
    const int q[3] = {i >> (2 * kBits), (i >> kBits) & (n - 1), i & (n - 1)};
    cv::Vec3f& px = bgr.at<cv::Vec3f>(i);
    for (int c = 0; c < 3; ++c) {
      const double level = (q[c] << kShift) + ((1 << kShift) - 1) / 2.0;
      px[c] = static_cast<float>(std::min(255.0, level * wb[static_cast<std::size_t>(c)]) / 255.0);
    }
  }
  cv::Mat lab;
  cv::cvtColor(bgr, lab, cv::COLOR_BGR2Lab);
  const std::array<const LabBox*, kColourCount> boxes{&config.colours.red, &config.colours.green,
                                                      &config.colours.blue, &config.colours.yellow,
                                                      &config.colours.orange};
  for (int i = 0; i < bins; ++i) {
    const cv::Vec3f v = lab.at<cv::Vec3f>(i);
    double best = std::numeric_limits<double>::infinity();
    std::uint8_t cls = 0;
    for (int k = 0; k < kColourCount; ++k) {
      const LabBox& box = *boxes[static_cast<std::size_t>(k)];
      if (!box.l.contains(v[0]) || !box.a.contains(v[1]) || !box.b.contains(v[2])) continue;
      const double d = box_distance(box, v[0], v[1], v[2]);
      if (d < best) {
        best = d;
        cls = static_cast<std::uint8_t>(k + 1);
      }
    }
    table_[static_cast<std::size_t>(i)] = cls;
  }
}

}  // namespace aerie::perception
