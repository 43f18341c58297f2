// Frames rendered without a display (Mesa's EGL surfaceless platform): what ImGui draws lands
// where it was drawn, rows top down, opaque; several renderers live side by side.
#include "console/offscreen_renderer.hpp"

#include <gtest/gtest.h>
#include <imgui.h>

namespace aerie::console {
namespace {

TEST(OffscreenRenderer, DrawsWhereImGuiWasToldTopDown) {
  OffscreenRenderer r(200, 100);
  const Image img = r.render([] {
    ImGui::GetForegroundDrawList()->AddRectFilled({10, 5}, {30, 15}, IM_COL32(255, 0, 0, 255));
    ImGui::GetForegroundDrawList()->AddRectFilled({150, 80}, {190, 95}, IM_COL32(0, 0, 255, 255));
  });
  ASSERT_EQ(img.width, 200);
  ASSERT_EQ(img.height, 100);
  const std::uint8_t* red = img.at(20, 10);
  EXPECT_EQ(red[0], 255);
  EXPECT_EQ(red[1], 0);
  EXPECT_EQ(red[2], 0);
  const std::uint8_t* blue = img.at(170, 90);
  EXPECT_EQ(blue[2], 255);
  EXPECT_EQ(blue[0], 0);
  const std::uint8_t* clear = img.at(100, 50);
  EXPECT_LT(clear[0], 40);
  for (std::size_t i = 3; i < img.rgba.size(); i += 4) ASSERT_EQ(img.rgba[i], 255);
}

TEST(OffscreenRenderer, RendersTextAndTwoRenderersDoNotMix) {
  OffscreenRenderer a(120, 40), b(64, 64);
  const Image text = a.render([] {
    ImGui::GetForegroundDrawList()->AddText({4, 4}, IM_COL32(255, 255, 255, 255), "MAV 1");
  });
  int lit = 0;
  for (int y = 0; y < text.height; ++y)
    for (int x = 0; x < text.width; ++x) lit += text.at(x, y)[0] > 200;
  EXPECT_GT(lit, 20);
  const Image empty = b.render([] {});
  EXPECT_EQ(empty.width, 64);
  for (int y = 0; y < empty.height; ++y)
    for (int x = 0; x < empty.width; ++x) ASSERT_LT(empty.at(x, y)[0], 40);
  EXPECT_THROW(OffscreenRenderer(0, 10), std::runtime_error);
}

}  // namespace
}  // namespace aerie::console
