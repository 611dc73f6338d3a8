// GL tests (grouped apart, STYLE.md habit 9): they need OSMesa and skip cleanly without it.
#include "hs/viz/gl_context.hpp"

#include <gtest/gtest.h>

namespace hs::viz {
namespace {

TEST(GlOffscreen, CreatesACoreContextAndClears) {
  std::unique_ptr<OffscreenContext> ctx;
  try {
    ctx = std::make_unique<OffscreenContext>(64, 32);
  } catch (const std::exception& e) {
    GTEST_SKIP() << "no off-screen GL: " << e.what();
  }
  EXPECT_NE(ctx->description().find("OpenGL"), std::string::npos) << ctx->description();
  using ClearColor = void (*)(float, float, float, float);
  using Clear = void (*)(unsigned);
  using Finish = void (*)();
  const auto get = ctx->proc_address();
  const auto clear_color = reinterpret_cast<ClearColor>(get("glClearColor"));
  const auto clear = reinterpret_cast<Clear>(get("glClear"));
  const auto finish = reinterpret_cast<Finish>(get("glFinish"));
  ASSERT_TRUE(clear_color && clear && finish);
  clear_color(1.0f, 0.5f, 0.0f, 1.0f);
  clear(0x00004000 /* GL_COLOR_BUFFER_BIT */);
  finish();
  const Image img = ctx->read();
  ASSERT_EQ(img.width, 64);
  ASSERT_EQ(img.height, 32);
  const auto* p = img.pixel(10, 20);
  EXPECT_EQ(p[0], 255);
  EXPECT_NEAR(p[1], 128, 1);
  EXPECT_EQ(p[2], 0);
  EXPECT_THROW(OffscreenContext(0, 10), std::runtime_error);
}

}  // namespace
}  // namespace hs::viz
