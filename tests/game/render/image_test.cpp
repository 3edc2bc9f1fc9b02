#include "game/render/image.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>

#if defined(__GNUC__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#pragma GCC diagnostic ignored "-Wdouble-promotion"
#endif
#define STB_IMAGE_IMPLEMENTATION
#define STBI_ONLY_PNG
#include <stb_image.h>
#if defined(__GNUC__)
#pragma GCC diagnostic pop
#endif

#include "game/render/context.h"
#include "game/render/renderer.h"
#include "render_test_support.h"

namespace game::render {
namespace {

using ::testing::HasSubstr;

std::string temp_png(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string("rhp_render_") + name + ".png")).string();
}

TEST(WritePng, WritesAnImageThatReadsBackWithItsSizeAndPixels) {
  Image image{5, 3, std::vector<std::uint8_t>(5 * 3 * 4, 0)};
  for (int i = 0; i < 15; ++i) {
    image.rgba[static_cast<std::size_t>(i) * 4] = static_cast<std::uint8_t>(i * 10);
    image.rgba[static_cast<std::size_t>(i) * 4 + 3] = 255;
  }
  const std::string path = temp_png("small");
  ASSERT_TRUE(write_png(image, path).ok());
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  ASSERT_NE(data, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, 5);
  EXPECT_EQ(h, 3);
  EXPECT_EQ(data[4 * 7], 70);  // pixel (2, 1)
  EXPECT_EQ(data[4 * 7 + 3], 255);
  stbi_image_free(data);
  std::filesystem::remove(path);
}

TEST(WritePng, ARenderedFrameReadsBackWithTheContextSize) {
  rhp::Expected<Context> ctx = Context::create({.width = 400, .height = 240});
  ASSERT_TRUE(ctx.ok()) << ctx.error().message;
  rhp::Expected<Renderer> renderer = Renderer::create();
  ASSERT_TRUE(renderer.ok()) << renderer.error().message;
  test::TestAvatar avatar = test::make_avatar();
  const AvatarDraw draws[] = {avatar.draw(glm::mat4(1.0f), {0.2f, 0.4f, 1.0f}, "Mr. Blue")};
  FrameDesc frame{.scene = SceneKind::stage, .camera = overview(SceneKind::stage, 1), .avatars = draws};
  ASSERT_TRUE(renderer->draw(*ctx, frame).ok());
  const Image image = ctx->read_pixels();
  const std::string path = temp_png("frame");
  ASSERT_TRUE(write_png(image, path).ok());
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 4);
  ASSERT_NE(data, nullptr) << stbi_failure_reason();
  EXPECT_EQ(w, 400);
  EXPECT_EQ(h, 240);
  EXPECT_EQ(channels, 4);
  EXPECT_EQ(0, std::memcmp(data, image.rgba.data(), image.rgba.size()));
  stbi_image_free(data);
  std::filesystem::remove(path);
}

TEST(WritePng, RefusesAnEmptyImage) {
  const rhp::Status s = write_png(Image{}, "/tmp/never.png");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "render: cannot write /tmp/never.png: empty image");
}

TEST(WritePng, RefusesPixelBytesThatDoNotMatchTheSize) {
  const rhp::Status s = write_png(Image{4, 4, std::vector<std::uint8_t>(10)}, "/tmp/never.png");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("pixel bytes do not match 4x4"));
}

TEST(WritePng, SaysSoWhenTheFolderDoesNotExist) {
  const rhp::Status s = write_png(Image{1, 1, std::vector<std::uint8_t>(4)}, "/nonexistent/dir/x.png");
  ASSERT_FALSE(s.ok());
  EXPECT_THAT(s.error().message, HasSubstr("/nonexistent/dir/x.png"));
}

}  // namespace
}  // namespace game::render
