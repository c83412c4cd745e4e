#include <gtest/gtest.h>

#include <fstream>

#include "illum/image.h"
#include "resolve/resolve.h"
#include "test_support.h"

using namespace illum;
namespace fs = std::filesystem;

TEST(Encoding, QuantizationRoundsToNearest) {
  EXPECT_EQ(quantize(0), 0);
  EXPECT_EQ(quantize(1), 255);
  EXPECT_EQ(quantize(2), 255);
  EXPECT_EQ(quantize(-1), 0);
  EXPECT_EQ(quantize(0.5f), 128);         // 127.5 + 0.5 = 128
  EXPECT_EQ(quantize(0.4999f / 255), 0);  // just under half a step
  EXPECT_EQ(quantize(0.5001f / 255), 1);
  EXPECT_EQ(quantize(std::nanf("")), 0);
}

TEST(Encoding, SrgbTransferCurve) {
  EXPECT_FLOAT_EQ(srgb_from_linear(0), 0);
  EXPECT_FLOAT_EQ(srgb_from_linear(1), 1);
  EXPECT_NEAR(srgb_from_linear(0.002f), 12.92f * 0.002f, 1e-7f);  // linear toe
  EXPECT_NEAR(srgb_from_linear(0.5f), 0.735357f, 1e-5f);          // 1.055 * 0.5^(1/2.4) - 0.055
  EXPECT_NEAR(srgb_from_linear(0.18f), 0.461356f, 1e-5f);
  for (float v = 0; v <= 1; v += 0.01f)
    EXPECT_NEAR(linear_from_srgb(srgb_from_linear(v)), v, 1e-5f);
}

TEST(Encoding, LinearAndSrgbImages) {
  LinearImage img;
  img.width = 2;
  img.height = 1;
  img.pixels = {{0.5f, 1.5f, -0.25f}, {0.18f, 0, 1}};
  Image8 lin = encode(img, Encoding::linear);
  EXPECT_EQ(lin.at(0, 0)[0], 128);
  EXPECT_EQ(lin.at(0, 0)[1], 255);  // clamped
  EXPECT_EQ(lin.at(0, 0)[2], 0);
  EXPECT_EQ(lin.at(1, 0)[0], 46);  // 0.18 * 255 = 45.9
  Image8 srgb = encode(img, Encoding::srgb);
  EXPECT_EQ(srgb.at(0, 0)[0], 188);  // 0.7354 * 255 = 187.5 -> 188
  EXPECT_EQ(srgb.at(1, 0)[0], 118);  // 0.4614 * 255 = 117.6
}

// Widths whose rows start at every offset modulo 16 bytes, a tile at the
// right edge narrower than the others, one and four samples a pixel: each
// pixel ends up with its own sample(s), and nothing else is written.
TEST(Resolve, TilesLandOnTheirPixelsAtEveryRowAlignment) {
  for (int k : {1, 2})
    for (int width : {64, 65, 66, 67, 100, 131}) {
      SCOPED_TRACE("width " + std::to_string(width) + ", k " + std::to_string(k));
      const int height = 3;
      LinearImage image;
      image.width = width;
      image.height = height;
      image.pixels.assign(std::size_t(width * height), Rgb{-1, -1, -1});
      static Rgb colors[kTileSize * kTileSize];
      auto sample = [](int sx, int sy) { return Rgb{float(sx), float(sy), float(sx * sy)}; };
      for (int tile_x = 0; tile_x * kTileSize < width * k; ++tile_x) {
        TileBuffer tile;
        tile.reset(tile_x, 0, {width * k, height * k});
        for (int y = 0; y < tile.height; ++y)
          for (int x = 0; x < tile.width; ++x)
            colors[y * kTileSize + x] = sample(tile.x0 + x, tile.y0 + y);
        resolve_tile(tile, colors, k, image);
      }
      for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
          Rgb expected{};
          for (int j = 0; j < k; ++j)
            for (int i = 0; i < k; ++i) expected += sample(x * k + i, y * k + j);
          expected = expected * (1.0f / float(k * k));
          const Rgb& got = image.pixels[std::size_t(y * width + x)];
          ASSERT_EQ(got.x, expected.x) << x << "," << y;
          ASSERT_EQ(got.y, expected.y) << x << "," << y;
          ASSERT_EQ(got.z, expected.z) << x << "," << y;
        }
    }
}

TEST(Png, RoundTrip) {
  Image8 img;
  img.width = 3;
  img.height = 2;
  for (int i = 0; i < 18; ++i) img.rgb.push_back(uint8_t(i * 14));
  fs::path p = test::output_dir() / "roundtrip.png";
  write_png(p, img);
  Image8 back = read_png(p);
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.rgb, img.rgb);
}

TEST(Png, FailedWriteLeavesTheExistingFileAndNoTemporary) {
  fs::path dir = test::output_dir() / "atomic";
  fs::remove_all(dir);
  fs::create_directories(dir / "target.png");  // a folder where the file should go: rename fails
  Image8 img;
  img.width = img.height = 1;
  img.rgb = {1, 2, 3};
  EXPECT_THROW(write_png(dir / "target.png", img), std::runtime_error);
  EXPECT_TRUE(fs::is_directory(dir / "target.png"));
  // A file replaced whole: the old content is gone only once the new one is complete.
  std::ofstream(dir / "old.png") << "previous";
  write_png(dir / "old.png", img);
  EXPECT_EQ(read_png(dir / "old.png").rgb, img.rgb);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) {
    (void)e;
    ++entries;
  }
  EXPECT_EQ(entries, 2);  // target.png/ and old.png: no temporary left behind
  EXPECT_THROW(write_png(dir / "no-such-folder" / "x.png", img), std::runtime_error);
}
