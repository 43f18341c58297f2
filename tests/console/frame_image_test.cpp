// PNG files of frames: written whole and read back pixel for pixel; bad files named.
#include "console/frame_image.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace aerie::console {
namespace {

namespace fs = std::filesystem;

TEST(FrameImage, APngRoundTripsPixelForPixel) {
  Image img{5, 3, {}};
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 5; ++x)
      img.rgba.insert(img.rgba.end(), {std::uint8_t(40 * x), std::uint8_t(80 * y), 7, 255});
  const fs::path file = fs::path(testing::TempDir()) / "frame_image_test.png";
  write_png(file, img);
  const Image back = read_png(file);
  EXPECT_EQ(back.width, 5);
  EXPECT_EQ(back.height, 3);
  EXPECT_EQ(back.rgba, img.rgba);
  EXPECT_EQ(back.at(4, 2)[0], 160);
  EXPECT_EQ(back.at(4, 2)[1], 160);
}

TEST(FrameImage, BadImagesAndFilesAreNamed) {
  const fs::path dir = testing::TempDir();
  try {
    write_png(dir / "half.png", Image{4, 4, std::vector<std::uint8_t>(10)});
    FAIL() << "a short image was written";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("half.png"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "half.png"));
  std::ofstream(dir / "not.png") << "not a png";
  try {
    read_png(dir / "not.png");
    FAIL() << "garbage was read as a PNG";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not.png"), std::string::npos) << e.what();
  }
  EXPECT_THROW(write_png(dir / "no-such-folder" / "x.png", Image{1, 1, {1, 2, 3, 4}}),
               std::runtime_error);
}

}  // namespace
}  // namespace aerie::console
