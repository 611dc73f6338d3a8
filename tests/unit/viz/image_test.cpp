#include "hs/common/error.hpp"
#include "hs/viz/image.hpp"

#include <gtest/gtest.h>

namespace hs::viz {
namespace {

TEST(Image, PngRoundTrip) {
  Image img(7, 5, 0x102030ffu);
  img.pixel(3, 2)[0] = 250;
  img.pixel(6, 4)[3] = 17;
  const auto file = std::filesystem::temp_directory_path() / "hs_image_roundtrip.png";
  write_png(file, img);
  const Image back = read_png(file);
  EXPECT_EQ(back.width, 7);
  EXPECT_EQ(back.height, 5);
  EXPECT_EQ(back.rgba, img.rgba);
  std::filesystem::remove(file);
}

TEST(Image, FlipVertical) {
  Image img(2, 3, 0);
  img.pixel(0, 0)[0] = 1;
  img.pixel(1, 2)[1] = 2;
  img.flip_vertical();
  EXPECT_EQ(img.pixel(0, 2)[0], 1);
  EXPECT_EQ(img.pixel(1, 0)[1], 2);
}

TEST(Image, ErrorsNameTheFile) {
  try {
    read_png("/nonexistent/x.png");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.png"), std::string::npos);
  }
  EXPECT_THROW(write_png("/nonexistent/dir/x.png", Image(2, 2)), InputError);
  EXPECT_THROW(write_png("/tmp/x.png", Image()), InputError);
}

}  // namespace
}  // namespace hs::viz
