// The lookup table classifies every colour as the L*a*b* boxes do on its bin centre (checked
// against cv::cvtColor for every bin), the renderer's object colours under its lighting range,
// the ground and the drop box as no colour, and follows the white balance parameter.
#include "agent/perception/colour_table.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <opencv2/imgproc.hpp>

#include "agent/hal/sim/camera_renderer.hpp"

namespace aerie::perception {
namespace {

bool in(const LabBox& b, const cv::Vec3f& v) {
  return b.l.contains(v[0]) && b.a.contains(v[1]) && b.b.contains(v[2]);
}

TEST(ColourTable, EveryBinAgreesWithTheBoxes) {
  const PerceptionConfig cfg;
  const ColourTable t(cfg);
  const std::array<const LabBox*, 5> boxes{&cfg.colours.red, &cfg.colours.green, &cfg.colours.blue,
                                           &cfg.colours.yellow, &cfg.colours.orange};
  int coloured = 0, shared = 0;
  for (int b = 0; b < 256; b += 8)
    for (int g = 0; g < 256; g += 8)
      for (int r = 0; r < 256; r += 8) {
        // The bin's centre, converted independently of the table.
        cv::Mat px(1, 1, CV_32FC3, cv::Scalar((b + 3.5) / 255, (g + 3.5) / 255, (r + 3.5) / 255));
        cv::Mat lab;
        cv::cvtColor(px, lab, cv::COLOR_BGR2Lab);
        const cv::Vec3f v = lab.at<cv::Vec3f>(0);
        const Colour c = t.classify(static_cast<std::uint8_t>(b + 7), static_cast<std::uint8_t>(g),
                                    static_cast<std::uint8_t>(r + 5));
        int inside = 0;
        for (const LabBox* box : boxes) inside += in(*box, v) ? 1 : 0;
        if (inside == 0) {
          EXPECT_EQ(c, Colour::kUnknown) << b << " " << g << " " << r;
          continue;
        }
        ++coloured;
        shared += inside > 1 ? 1 : 0;
        ASSERT_NE(c, Colour::kUnknown) << b << " " << g << " " << r;
        EXPECT_TRUE(in(*boxes[static_cast<std::size_t>(c) - 1], v)) << b << " " << g << " " << r;
      }
  EXPECT_GT(coloured, 500);
  std::printf("  %d of 32768 bins coloured, %d inside two boxes\n", coloured, shared);
}

TEST(ColourTable, RendererColoursUnderItsLightingRange) {
  const ColourTable t(PerceptionConfig{});
  for (int c = 1; c <= 5; ++c) {
    const cv::Vec3b base = hal::CameraRenderer::true_color(static_cast<std::int8_t>(c));
    for (double l : {0.8, 1.0, 1.2})
      for (double wb : {0.9, 1.0, 1.1})
        for (double wr : {0.9, 1.0, 1.1}) {
          auto sat = [](double v) { return static_cast<std::uint8_t>(std::min(255.0, v)); };
          EXPECT_EQ(static_cast<int>(
                        t.classify(sat(base[0] * l * wb), sat(base[1] * l), sat(base[2] * l * wr))),
                    c)
              << "colour " << c << " gains " << l << " " << wb << " " << wr;
        }
  }
}

TEST(ColourTable, GroundAndDropBoxAreNoColour) {
  const ColourTable t(PerceptionConfig{});
  for (int v = 40; v <= 200; v += 5)
    for (double k : {0.0, 0.5, 1.0}) {
      const auto b = static_cast<std::uint8_t>(v * (0.70 + 0.05 * k));
      const auto g = static_cast<std::uint8_t>(v * (1.00 - 0.05 * k));
      const auto r = static_cast<std::uint8_t>(std::min(255.0, v * (0.80 + 0.25 * k)));
      EXPECT_EQ(t.classify(b, g, r), Colour::kUnknown) << v << " " << k;
      const auto grey = static_cast<std::uint8_t>(v);
      EXPECT_EQ(t.classify(grey, grey, grey), Colour::kUnknown);
    }
  EXPECT_EQ(t.classify(60, 90, 120), Colour::kUnknown);  // drop box wall
  EXPECT_EQ(t.classify(30, 45, 60), Colour::kUnknown);   // drop box inside
}

TEST(ColourTable, WhiteBalanceGainsApplyBeforeTheBoxes) {
  // Red seen through a strong blue cast is not red until the white balance undoes the cast.
  const cv::Vec3b red = hal::CameraRenderer::true_color(1);
  const auto b = static_cast<std::uint8_t>(std::min(255, red[0] * 3));
  const auto r = static_cast<std::uint8_t>(red[2] * 0.6);
  EXPECT_NE(ColourTable(PerceptionConfig{}).classify(b, red[1], r), Colour::kRed);
  PerceptionConfig tuned;
  tuned.white_balance = {1.0 / 3, 1.0, 1.0 / 0.6};
  EXPECT_EQ(ColourTable(tuned).classify(b, red[1], r), Colour::kRed);
  EXPECT_EQ(colour_label(Colour::kYellow), "yellow");
}

}  // namespace
}  // namespace aerie::perception
