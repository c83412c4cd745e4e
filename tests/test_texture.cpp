// Texture sampling against OpenGL's definitions, image loading of every
// pixel format, and the grazing-angle checkerboard against a 16 x 16
// supersampled reference (issue 5, proof 1).
#include <gtest/gtest.h>
#include <png.h>
#include <stb_image_write.h>

#include <cmath>
#include <fstream>

#include "illum/error.h"
#include "illum/image.h"
#include "illum/texture.h"
#include "render/frame.h"
#include "test_support.h"
#include "texture/texture_lanes.h"

using namespace illum;
namespace fs = std::filesystem;

namespace {

// A 4 x 1 texture whose texels are 0, 1, 2, 3 (in red).
Texture ramp() {
  return Texture(4, 1, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}});
}

float red_at(const Texture& t, float u, float v, WrapMode wrap, TextureFilter filter,
             float lod = 0) {
  return t.sample({u, v}, lod, {wrap, wrap, filter}).x;
}

}  // namespace

TEST(Texture, NearestTexelAndWrapModes) {
  Texture t = ramp();
  EXPECT_EQ(red_at(t, 0.1f, 0.5f, WrapMode::repeat, TextureFilter::nearest), 0);
  EXPECT_EQ(red_at(t, 0.9f, 0.5f, WrapMode::repeat, TextureFilter::nearest), 3);
  // Below 0: repeat wraps to the last texel, clamp stays on the first, mirror reflects.
  EXPECT_EQ(red_at(t, -0.1f, 0.5f, WrapMode::repeat, TextureFilter::nearest), 3);
  EXPECT_EQ(red_at(t, -0.1f, 0.5f, WrapMode::clamp, TextureFilter::nearest), 0);
  EXPECT_EQ(red_at(t, -0.1f, 0.5f, WrapMode::mirror, TextureFilter::nearest), 0);
  EXPECT_EQ(red_at(t, -0.3f, 0.5f, WrapMode::mirror, TextureFilter::nearest), 1);
  EXPECT_EQ(red_at(t, 1.1f, 0.5f, WrapMode::repeat, TextureFilter::nearest), 0);
  EXPECT_EQ(red_at(t, 1.1f, 0.5f, WrapMode::clamp, TextureFilter::nearest), 3);
  EXPECT_EQ(red_at(t, 1.1f, 0.5f, WrapMode::mirror, TextureFilter::nearest), 3);
}

TEST(Texture, BilinearIsExactAtTexelCentresAndLinearBetween) {
  Texture t = ramp();
  // Texel i's centre is at u = (i + 1/2) / 4.
  EXPECT_FLOAT_EQ(red_at(t, 0.375f, 0.5f, WrapMode::clamp, TextureFilter::bilinear), 1);
  EXPECT_FLOAT_EQ(red_at(t, 0.5f, 0.5f, WrapMode::clamp, TextureFilter::bilinear), 1.5f);
  EXPECT_FLOAT_EQ(red_at(t, 0.4375f, 0.5f, WrapMode::clamp, TextureFilter::bilinear), 1.25f);
  // At u = 0, repeat blends the first texel with the last; clamp does not.
  EXPECT_FLOAT_EQ(red_at(t, 0, 0.5f, WrapMode::repeat, TextureFilter::bilinear), 1.5f);
  EXPECT_FLOAT_EQ(red_at(t, 0, 0.5f, WrapMode::clamp, TextureFilter::bilinear), 0);
}

TEST(Texture, VRunsUpTheImage) {
  // Row 0 (the top of the image) red, row 1 blue: v near 1 is the top (OBJ, OpenGL).
  Texture t(1, 2, {{1, 0, 0}, {0, 0, 1}});
  EXPECT_EQ(t.sample({0.5f, 0.9f}, 0, {WrapMode::clamp, WrapMode::clamp, TextureFilter::nearest}).x,
            1);
  EXPECT_EQ(t.sample({0.5f, 0.1f}, 0, {WrapMode::clamp, WrapMode::clamp, TextureFilter::nearest}).z,
            1);
}

TEST(Texture, MipPyramidAveragesAndLevelOfDetailFollowsTheDerivatives) {
  std::vector<Rgb> checker(8 * 8);
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) checker[std::size_t(j * 8 + i)] = Rgb{1, 1, 1} * float((i + j) % 2);
  Texture t(8, 8, checker);
  ASSERT_EQ(t.levels().size(), 4u);  // 8, 4, 2, 1
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < 4; ++i) EXPECT_FLOAT_EQ(t.at(1, i, j).x, 0.5f);
  EXPECT_EQ(t.levels()[3].width, 1);
  // One texel per pixel: lod 0; four texels per pixel: lod 2 (log2 of the larger).
  EXPECT_FLOAT_EQ(t.lod({1.0f / 8, 0}, {0, 1.0f / 8}), 0);
  EXPECT_FLOAT_EQ(t.lod({4.0f / 8, 0}, {0, 1.0f / 8}), 2);
  // Trilinear at lod 0.5 is halfway between level 0 and level 1 (0.5).
  Sampler tri{WrapMode::repeat, WrapMode::repeat, TextureFilter::trilinear};
  float l0 = t.sample({1.5f / 8, 0.5f / 8}, 0, tri).x;
  EXPECT_FLOAT_EQ(t.sample({1.5f / 8, 0.5f / 8}, 0.5f, tri).x, (l0 + 0.5f) / 2);
  EXPECT_FLOAT_EQ(t.sample({0.3f, 0.6f}, 10, tri).x, 0.5f);  // the 1 x 1 level
}

// The batched lookups (level of detail and footprints in lanes) read
// exactly what the lookups one sample at a time read: with and without a uv
// transform, for the lane loop (repeat, sides of powers of two) and the
// general one (clamp, other sides, nearest), over magnification,
// minification and the degenerate case.
TEST(Texture, BatchedFootprintsEqualOneAtATime) {
  auto image = [](int w, int h) {
    std::vector<Rgb> texels(std::size_t(w * h));
    for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = Rgb{float(i % 7), float(i % 5), 1};
    return std::make_shared<const Texture>(w, h, texels);
  };
  const Sampler trilinear, bilinear{WrapMode::repeat, WrapMode::repeat, TextureFilter::bilinear},
      clamped{WrapMode::clamp, WrapMode::repeat, TextureFilter::trilinear},
      nearest{WrapMode::repeat, WrapMode::repeat, TextureFilter::nearest};
  std::vector<TextureMap> maps;
  for (const Sampler& sampler : {trilinear, bilinear, clamped, nearest})
    for (auto [w, h] : {std::pair{16, 8}, std::pair{12, 8}}) {
      TextureMap map{"", image(w, h), sampler, {}, 0};
      maps.push_back(map);
      map.transform.a[0][0] = 0.5f;
      map.transform.a[0][1] = -2.0f;
      map.transform.a[1][0] = 1.5f;
      map.transform.b = {0.25f, -0.75f};
      maps.push_back(map);
    }
  UvLanes uv;
  uv.count = 37;
  for (int i = 0; i < uv.count; ++i) {
    uv.u[i] = -1.3f + 0.11f * float(i);
    uv.v[i] = 0.7f - 0.05f * float(i);
    uv.du_dx[i] = i == 3 ? 0 : 0.001f * float(i * i);  // lod from below 0 to far above
    uv.dv_dx[i] = i == 3 ? 0 : 0.002f * float(i % 4);
    uv.du_dy[i] = i == 3 ? 0 : 0.0015f * float(i % 9);
    uv.dv_dy[i] = i == 3 ? 0 : 0.03f * float(i % 3);
  }
  auto expect_as_one_at_a_time = [](const TextureMap& map, const UvLanes& run) {
    FootprintLanes batch;
    footprints(map, run, batch);
    for (int i = 0; i < run.count; ++i) {
      TexelFootprint one = map.footprint({run.u[i], run.v[i]}, {run.du_dx[i], run.dv_dx[i]},
                                         {run.du_dy[i], run.dv_dy[i]});
      ASSERT_EQ(batch.taps[i], one.taps) << i;
      for (int k = 0; k < one.taps; ++k) {
        EXPECT_EQ(batch.texel[k][i], one.texel[k]) << i;
        EXPECT_EQ(batch.weight[k][i], one.weight[k]) << i;
      }
      EXPECT_EQ(gather(*map.image, batch, i), map.image->gather(one)) << i;
    }
  };
  for (const TextureMap& map : maps) expect_as_one_at_a_time(map, uv);
  // The sweep covers both magnification (one level) and trilinear blends.
  FootprintLanes batch;
  footprints(maps[0], uv, batch);
  EXPECT_EQ(batch.taps[3], 4);
  EXPECT_EQ(batch.taps[30], 8);
  // Runs whose samples all start on one level (the lanes' own loop): a
  // blend of levels 1 and 2 (lod 1.1 to 1.8 on the 16 x 8 texture), and
  // the top level, which has none above it.
  for (float first_lod : {1.1f, 9.0f}) {
    for (int i = 0; i < uv.count; ++i) {
      uv.du_dx[i] = std::exp2(first_lod + 0.02f * float(i)) / 16;
      uv.dv_dx[i] = uv.du_dy[i] = uv.dv_dy[i] = 0;
    }
    for (const TextureMap& map : maps) expect_as_one_at_a_time(map, uv);
    footprints(maps[0], uv, batch);
    EXPECT_EQ(batch.taps[20], first_lod < 2 ? 8 : 4);
  }
}

// Texture coordinates far beyond the texture, infinite or not a number (a
// model's data, or a transform's) still find texels of the texture with
// finite weights, in the lanes as one at a time. (They used to reach a
// float-to-int conversion out of its range, and weights of inf and NaN.)
TEST(Texture, FarAwayAndNotANumberCoordinatesFindSomeTexel) {
  const float far[] = {1e10f, -1e10f, 3e38f, -3e38f, INFINITY, -INFINITY, NAN};
  for (auto [w, h] : {std::pair{16, 8}, std::pair{12, 8}})
    for (WrapMode wrap : {WrapMode::repeat, WrapMode::clamp, WrapMode::mirror})
      for (TextureFilter filter :
           {TextureFilter::nearest, TextureFilter::bilinear, TextureFilter::trilinear}) {
        std::vector<Rgb> texels(std::size_t(w * h));
        for (std::size_t i = 0; i < texels.size(); ++i) texels[i] = Rgb{float(i % 7), 1, 2};
        const TextureMap map{
            "", std::make_shared<const Texture>(w, h, texels), Sampler{wrap, wrap, filter}, {}, 0};
        UvLanes uv;
        uv.count = 0;
        for (float u : far)
          for (float v : {0.5f, far[0], far[6]}) {
            uv.u[uv.count] = u;
            uv.v[uv.count] = v;
            uv.du_dx[uv.count] = uv.dv_dx[uv.count] = uv.du_dy[uv.count] = uv.dv_dy[uv.count] = 0;
            ++uv.count;
          }
        FootprintLanes batch;
        footprints(map, uv, batch);
        const std::size_t texel_count = map.image->texel_count();
        for (int i = 0; i < uv.count; ++i) {
          SCOPED_TRACE(std::to_string(uv.u[i]) + ", " + std::to_string(uv.v[i]));
          const TexelFootprint one = map.footprint({uv.u[i], uv.v[i]}, {}, {});
          ASSERT_EQ(batch.taps[i], one.taps);
          for (int k = 0; k < one.taps; ++k) {
            ASSERT_LT(one.texel[k], texel_count);
            ASSERT_EQ(batch.texel[k][i], one.texel[k]);
          }
          const Rgb colour = map.image->gather(one);
          EXPECT_GE(colour.x, 0);
          EXPECT_LE(colour.x, 6);
          EXPECT_FLOAT_EQ(colour.y, 1);
        }
      }
}

// Packed texels against the float pyramid of the same image: level 0
// decodes to the same floats exactly, and each mip is the float mip
// rounded to the format's nearest value (half an sRGB step in encoded
// terms for srgb8, half of 1/255 or 1/65535 for unorm8 and unorm16). The
// gathers of the lanes are those of one lookup at a time, bit for bit.
TEST(Texture, PackedTexelsAreTheFloatPyramidRounded) {
  const int w = 64, h = 24;  // 24: an odd height (3) on the way down
  std::vector<uint8_t> bytes(std::size_t(w * h * 3));
  std::vector<uint16_t> words(bytes.size());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    bytes[i] = uint8_t((i * 97 + i / 7) % 256);
    words[i] = uint16_t((i * 40503) % 65536);
  }
  struct Case {
    TexelFormat format;
    const void* level0;
    float (*decode)(unsigned);
    float (*encode)(float);  // where the rounding is uniform
    float step;
  };
  const Case cases[] = {
      {TexelFormat::srgb8, bytes.data(),
       [](unsigned v) { return linear_from_srgb(float(v) / 255); }, srgb_from_linear, 1.0f / 255},
      {TexelFormat::unorm8, bytes.data(), [](unsigned v) { return float(v) / 255; },
       [](float v) { return v; }, 1.0f / 255},
      {TexelFormat::unorm16, words.data(), [](unsigned v) { return float(v) / 65535; },
       [](float v) { return v; }, 1.0f / 65535},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(int(c.format));
    std::vector<Rgb> floats(std::size_t(w * h));
    for (std::size_t i = 0; i < floats.size(); ++i)
      for (int k = 0; k < 3; ++k)
        floats[i][k] = c.decode(c.format == TexelFormat::unorm16 ? words[3 * i + std::size_t(k)]
                                                                 : bytes[3 * i + std::size_t(k)]);
    const Texture packed(w, h, c.format, c.level0), reference(w, h, floats);
    ASSERT_EQ(packed.texel_count(), reference.texel_count());
    EXPECT_EQ(packed.byte_size(), Texture::storage_bytes(w, h, c.format));
    for (std::size_t l = 0; l < packed.levels().size(); ++l)
      for (int j = 0; j < packed.levels()[l].height; ++j)
        for (int i = 0; i < packed.levels()[l].width; ++i)
          for (int k = 0; k < 3; ++k) {
            const float got = packed.at(int(l), i, j)[k], want = reference.at(int(l), i, j)[k];
            if (l == 0)
              ASSERT_EQ(got, want) << i << ", " << j;
            else
              ASSERT_LE(std::abs(c.encode(got) - c.encode(want)), c.step * 0.5001f)
                  << l << ": " << i << ", " << j;
          }
    const TextureMap map{"", std::make_shared<const Texture>(w, h, c.format, c.level0), {}, {}, 0};
    UvLanes uv;
    uv.count = 40;
    for (int i = 0; i < uv.count; ++i) {
      uv.u[i] = 0.013f * float(i * i);
      uv.v[i] = 0.9f - 0.031f * float(i);
      uv.du_dx[i] = 0.0007f * float(i * i);
      uv.dv_dx[i] = uv.du_dy[i] = 0;
      uv.dv_dy[i] = 0.002f * float(i % 5);
    }
    FootprintLanes batch;
    footprints(map, uv, batch);
    Rgb lanes[UvLanes::kCapacity];
    gather(*map.image, batch, uv.count, lanes);
    for (int i = 0; i < uv.count; ++i) {
      const TexelFootprint one =
          map.footprint({uv.u[i], uv.v[i]}, {uv.du_dx[i], uv.dv_dx[i]}, {uv.du_dy[i], uv.dv_dy[i]});
      EXPECT_EQ(lanes[i], map.image->gather(one)) << i;
    }
  }
}

TEST(Texture, LoadsEveryPixelFormatAndDecodesSrgb) {
  fs::path dir = test::output_dir() / "textures";
  fs::create_directories(dir);
  const unsigned char grey[2] = {128, 255};
  ASSERT_TRUE(stbi_write_png((dir / "grey.png").c_str(), 2, 1, 1, grey, 2));
  const unsigned char grey_alpha[4] = {128, 0, 255, 10};
  ASSERT_TRUE(stbi_write_png((dir / "ga.png").c_str(), 2, 1, 2, grey_alpha, 4));
  const unsigned char rgba[8] = {255, 0, 0, 0, 0, 128, 0, 255};
  ASSERT_TRUE(stbi_write_png((dir / "rgba.png").c_str(), 2, 1, 4, rgba, 8));
  const unsigned char rgb[6] = {255, 255, 255, 0, 0, 0};
  ASSERT_TRUE(stbi_write_jpg((dir / "rgb.jpg").c_str(), 2, 1, 3, rgb, 100));
  // A 16-bit PNG through libpng's simplified API.
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = 2;
  image.height = 1;
  image.format = PNG_FORMAT_LINEAR_RGB;  // 16-bit channels
  const png_uint_16 deep[6] = {65535, 32768, 0, 0, 0, 65535};
  ASSERT_TRUE(png_image_write_to_file(&image, (dir / "deep.png").c_str(), 0, deep, 0, nullptr));

  const float mid = linear_from_srgb(128.0f / 255);
  EXPECT_NEAR(mid, 0.2158605f, 1e-6f);
  auto texel = [](const std::shared_ptr<const Texture>& t, int i) { return t->at(0, i, 0); };
  auto g = load_texture(dir / "grey.png", true);
  EXPECT_EQ(g->format(), TexelFormat::srgb8);
  EXPECT_EQ(load_texture(dir / "grey.png", false)->format(), TexelFormat::unorm8);
  EXPECT_FLOAT_EQ(texel(g, 0).x, mid);  // grey replicated to RGB
  EXPECT_FLOAT_EQ(texel(g, 0).z, mid);
  EXPECT_FLOAT_EQ(texel(g, 1).y, 1);
  EXPECT_FLOAT_EQ(texel(load_texture(dir / "ga.png", true), 0).y, mid);  // alpha ignored
  auto c = load_texture(dir / "rgba.png", true);
  EXPECT_FLOAT_EQ(texel(c, 0).x, 1);
  EXPECT_FLOAT_EQ(texel(c, 1).y, mid);
  // Data maps are not decoded.
  EXPECT_FLOAT_EQ(texel(load_texture(dir / "grey.png", false), 0).x, 128.0f / 255);
  auto j = load_texture(dir / "rgb.jpg", true);
  EXPECT_GT(texel(j, 0).x, 0.9f);
  EXPECT_LT(texel(j, 1).x, 0.1f);
  auto d = load_texture(dir / "deep.png", false);
  EXPECT_EQ(d->format(), TexelFormat::unorm16);
  EXPECT_FLOAT_EQ(texel(d, 0).x, 1);
  EXPECT_NEAR(texel(d, 0).y, 32768.0f / 65535, 1e-6f);
  EXPECT_FLOAT_EQ(texel(d, 1).z, 1);
  EXPECT_THROW(load_texture(dir / "missing.png", true), InputError);
  std::ofstream(dir / "garbage.png") << "not an image at all";
  EXPECT_THROW(load_texture(dir / "garbage.png", true), InputError);
}

TEST(Texture, GrazingCheckerboardMatchesASupersampledReference) {
  // A checkerboard of 64 x 64 squares on a 40 x 40 floor, seen at a grazing
  // angle: trilinear filtering at one sample per pixel against 16 x 16
  // samples per pixel of the full-resolution image, box filtered.
  fs::path dir = test::output_dir() / "textures";
  fs::create_directories(dir);
  const int n = 1024, square = 16;
  std::vector<unsigned char> checker(std::size_t(n) * n * 3);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      std::fill_n(&checker[(std::size_t(j) * n + i) * 3], 3,
                  ((i / square + j / square) % 2) ? 230 : 25);
  ASSERT_TRUE(stbi_write_png((dir / "checker.png").c_str(), n, n, 3, checker.data(), n * 3));
  // A 200 x 200 floor with the checker repeated 50 times across: squares of
  // 200 / (50 * 64) = 1/16 world units.
  std::ofstream(dir / "floor.obj") << "v -100 0 100\nv 100 0 100\nv 100 0 -100\nv -100 0 -100\n"
                                      "vt 0 0\nvt 50 0\nvt 50 50\nvt 0 50\nf 1/1 2/2 3/3 4/4\n";
  const float square_size = 200.0f / (50 * 64);
  const int w = 256, h = 192, k = 16;
  std::string json = R"({"image": {"width": 256, "height": 192, "background": [0.3, 0.5, 0.8]},
    "camera": {"position": [0, 1.2, 0], "target": [0, 0.4, -10], "fov_y": 40, "near": 0.5, "far": 300},
    "ambient": [1, 1, 1], "lights": [],
    "materials": {"board": {"model": "lambert", "kd": [1, 1, 1], "texture": "checker.png", "texture_filter": "FILTER"}},
    "objects": [{"mesh": "floor.obj", "material": "board"}]})";
  auto with_filter = [&](const char* f) {
    std::string t = json;
    t.replace(t.find("FILTER"), 6, f);
    return parse_scene(t, "checker.json", dir);
  };
  Scene trilinear = with_filter("trilinear");
  Image8 ours = encode(test::render(trilinear), Encoding::srgb);
  RenderOptions big;
  big.width = w * k;
  big.height = h * k;
  LinearImage fine = test::render(with_filter("bilinear"), 2, big);
  LinearImage reference;
  reference.width = w;
  reference.height = h;
  reference.pixels.resize(std::size_t(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      Rgb sum{};
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) sum += fine.at(x * k + i, y * k + j);
      reference.pixels[std::size_t(y) * w + x] = sum / float(k * k);
    }
  Image8 truth = encode(reference, Encoding::srgb);
  write_png(dir / "checker_trilinear.png", ours);
  write_png(dir / "checker_reference.png", truth);

  // Where a checker square is smaller than a pixel:
  // the floor distance between neighbouring pixels' view rays exceeds it.
  Frame frame = make_frame(trilinear, w, h, 1, ShadingModel::phong);
  Mat4 world_from_clip;
  ASSERT_TRUE(invert(frame.raster.clip_from_world, world_from_clip));
  auto floor_point = [&](float px, float py, Vec3& p) {
    float nx = px / w * 2 - 1, ny = 1 - py / h * 2;
    Vec4 a = world_from_clip * Vec4{nx, ny, -1, 1}, b = world_from_clip * Vec4{nx, ny, 1, 1};
    Vec3 o = a.xyz() / a.w, d = b.xyz() / b.w - o;
    if (d.y >= 0) return false;
    p = o + d * (-o.y / d.y);
    return std::abs(p.x) < 99.5f && std::abs(p.z) < 99.5f;
  };
  // Mean absolute error against the reference, in bytes, over that region.
  auto distant_error = [&](const Image8& img, int& counted) {
    double error = 0;
    counted = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        Vec3 p, right, down;
        if (!floor_point(x + 0.5f, y + 0.5f, p) || !floor_point(x + 1.5f, y + 0.5f, right) ||
            !floor_point(x + 0.5f, y + 1.5f, down))
          continue;
        // Squares smaller than the pixel both across and along the view.
        if (std::min(length(right - p), length(down - p)) < square_size) continue;
        for (int c = 0; c < 3; ++c)
          error += std::abs(int(img.at(x, y)[c]) - int(truth.at(x, y)[c]));
        ++counted;
      }
    return error / (3.0 * std::max(counted, 1));
  };
  int counted = 0;
  double mae = distant_error(ours, counted);
  ASSERT_GT(counted, 2000);
  std::printf("mean absolute error %.3f / 255 over %d pixels\n", mae, counted);
  EXPECT_LT(mae, 3.0);
  // Without mip-mapping (bilinear at one sample per pixel) the distance aliases.
  double aliased =
      distant_error(encode(test::render(with_filter("bilinear")), Encoding::srgb), counted);
  std::printf("without mip-maps: %.3f / 255\n", aliased);
  EXPECT_GT(aliased, 3 * mae);
}

namespace {

// Writes a 16-bit grey or RGB PNG (libpng's simplified API): exact values.
void write_png16(const fs::path& path, int w, int h, int channels,
                 const std::vector<png_uint_16>& data) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(w);
  image.height = png_uint_32(h);
  image.format = channels == 1 ? PNG_FORMAT_LINEAR_Y : PNG_FORMAT_LINEAR_RGB;
  ASSERT_TRUE(png_image_write_to_file(&image, path.c_str(), 0, data.data(), 0, nullptr));
}

// A 2 x 2 floor at y = 0 seen from straight above, lit by a directional
// light from (1, 1, 0): white Lambert, no ambient, linear output.
std::string floor_scene(const std::string& maps) {
  return R"({"image": {"width": 200, "height": 200, "encoding": "linear"},
    "camera": {"position": [0, 3, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y": 40},
    "ambient": [0, 0, 0], "lights": [{"type": "directional", "direction": [-1, -1, 0]}],
    "materials": {"m": {"model": "lambert", "kd": [1, 1, 1])" +
         maps + R"(}},
    "objects": [{"primitive": "plane", "size": 2, "material": "m"}]})";
}

// World x of pixel column px on the floor, from the camera's projection.
float floor_x(float px) {
  return (px / 200 * 2 - 1) * 3 * std::tan(radians(20));
}

// The sinusoidal height field H(u) = 1/2 + 1/2 sin(2 pi 4 u) on the floor,
// height 0.05 H, against the displaced surface's exact Lambert shading. With
// `mirrored` the floor is scaled by -1 along x, so that its u runs along -x
// (the texture mirrored on the surface): the bumps must stay bumps.
void check_sinusoidal_bumps(bool mirrored) {
  // A folder per variant: ctest runs the two at once, and each writes its map.
  fs::path dir = test::output_dir() / (mirrored ? "bump_mirrored" : "bump");
  fs::create_directories(dir);
  const int n = 2048;
  std::vector<png_uint_16> heights(std::size_t(n) * 4);
  for (int j = 0; j < 4; ++j)
    for (int i = 0; i < n; ++i)
      heights[std::size_t(j) * n + i] =
          png_uint_16(std::lround((0.5 + 0.5 * std::sin(2 * M_PI * 4 * (i + 0.5) / n)) * 65535));
  write_png16(dir / "sine.png", n, 4, 1, heights);
  std::string scene = floor_scene(R"(, "bump": "sine.png", "bump_scale": 0.05)");
  if (mirrored) {
    const std::string plane = R"("primitive": "plane",)";
    scene.replace(scene.find(plane), plane.size(),
                  plane + R"( "transform": {"scale": [-1, 1, 1]},)");
  }
  LinearImage img = test::render(parse_scene(scene, "b.json", dir));
  write_png(dir / (mirrored ? "bumped_mirrored.png" : "bumped.png"), encode(img, Encoding::srgb));
  const Vec3 s = normalize(Vec3{1, 1, 0});
  const float u_along_x = mirrored ? -1.0f : 1.0f;
  int compared = 0, worst = 0;
  for (int y = 20; y < 180; y += 3)
    for (int x = 0; x < 200; ++x) {
      float wx = floor_x(x + 0.5f);
      float u = u_along_x * wx / 2 + 0.5f;   // the plane's u runs along +-x over its size of 2
      if (u < 0.05f || u > 0.95f) continue;  // away from the map's edges
      // The displaced surface y = 0.05 H(u(x)): dh/dx = 0.05 H'(u) du/dx.
      float dh_dx = u_along_x * 0.05f * 0.5f * 2 * kPi * 4 * std::cos(2 * kPi * 4 * u) / 2;
      Vec3 normal = normalize(Vec3{-dh_dx, 1, 0});
      float expected = std::max(dot(normal, s), 0.0f);
      int diff = std::abs(int(quantize(img.at(x, y).x)) - int(quantize(expected)));
      worst = std::max(worst, diff);
      ++compared;
    }
  EXPECT_GT(compared, 5000);
  EXPECT_LE(worst, 2) << "off by " << worst << "/255";
  // The bumps are really there: the flat floor's shading is far from it.
  LinearImage flat = test::render(parse_scene(floor_scene(""), "f.json", dir));
  float spread = 0;
  for (int x = 20; x < 180; ++x)
    spread = std::max(spread, std::abs(img.at(x, 100).x - flat.at(x, 100).x));
  EXPECT_GT(spread, 0.2f);
}

}  // namespace

TEST(BumpMapping, SinusoidalHeightFieldMatchesTheDisplacedSurfacesShading) {
  check_sinusoidal_bumps(false);
}

// A bump map on a mirrored surface (a new user's report: a cone turned
// into a dent, its lit and dark sides swapped, on a plane with scale
// [-1, 1, 1]); normal maps already took the tangent frame's handedness.
TEST(BumpMapping, MirroredTextureCoordinatesKeepBumpsBumps) {
  check_sinusoidal_bumps(true);
}

TEST(NormalMapping, FlatAndTiltedNormalMaps) {
  fs::path dir = test::output_dir() / "normal_map";
  fs::create_directories(dir);
  // The flat normal (0, 0, 1), exactly: 32768/65535 is 0.5 + 2^-17.
  std::vector<png_uint_16> flat_texels;
  for (int i = 0; i < 16; ++i) flat_texels.insert(flat_texels.end(), {32768, 32768, 65535});
  write_png16(dir / "flat.png", 4, 4, 3, flat_texels);
  // A known tilt: n_t = normalize(0.3, 0, 1) toward +u.
  Vec3 tilt = normalize(Vec3{0.3f, 0, 1});
  std::vector<png_uint_16> tilted;
  for (int i = 0; i < 16; ++i)
    for (int c = 0; c < 3; ++c)
      tilted.push_back(png_uint_16(std::lround((tilt[c] * 0.5 + 0.5) * 65535)));
  write_png16(dir / "tilt.png", 4, 4, 3, tilted);

  LinearImage plain = test::render(parse_scene(floor_scene(""), "p.json", dir));
  LinearImage flat =
      test::render(parse_scene(floor_scene(R"(, "normal_map": "flat.png")"), "n.json", dir));
  LinearImage tilt_img =
      test::render(parse_scene(floor_scene(R"(, "normal_map": "tilt.png")"), "t.json", dir));
  // The tangent frame of the floor: +u along +x, +v along -z, normal +y.
  const Vec3 expected_normal = normalize(Vec3{tilt.x, tilt.z, -tilt.y});
  const float expected = std::max(dot(expected_normal, normalize(Vec3{1, 1, 0})), 0.0f);
  int covered = 0;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      if (plain.at(x, y).x <= 0) continue;  // background
      ++covered;
      ASSERT_LE(std::abs(int(quantize(flat.at(x, y).x)) - int(quantize(plain.at(x, y).x))), 1)
          << x << "," << y;
      ASSERT_LE(std::abs(int(quantize(tilt_img.at(x, y).x)) - int(quantize(expected))), 1)
          << x << "," << y;
    }
  EXPECT_GT(covered, 20000);
  EXPECT_GT(std::abs(expected - plain.at(100, 100).x), 0.1f);  // the tilt shows
}

namespace {

// A PNG of `w` x `h` 8-bit grey texels, all zero, through libpng (zlib at
// its default level): the rows deflate by close to the format's limit of
// 1032:1.
std::vector<unsigned char> black_png(int w, int h) {
  std::vector<unsigned char> rows(std::size_t(w) * std::size_t(h), 0);
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  image.width = png_uint_32(w);
  image.height = png_uint_32(h);
  image.format = PNG_FORMAT_GRAY;
  png_alloc_size_t size = 0;
  EXPECT_TRUE(png_image_write_to_memory(&image, nullptr, &size, 0, rows.data(), 0, nullptr));
  std::vector<unsigned char> png(size);
  EXPECT_TRUE(png_image_write_to_memory(&image, png.data(), &size, 0, rows.data(), 0, nullptr));
  png.resize(size);
  return png;
}

}  // namespace

// Issue 23: a 69-byte PNG claiming 16384 x 16384 texels was decoded (3.1 GB,
// 13 s) before stb found its data short; the file cannot hold the rows it
// claims, whatever the budget.
TEST(Texture, APngClaimingMoreRowsThanItsBytesCanHoldIsRefusedFromItsHeader) {
  std::vector<unsigned char> png = black_png(16, 16);
  // IHDR's width and height (PNG 1.2, 11.2.2), big-endian, then its CRC
  // left stale: stb's header check does not read it.
  for (int at : {16, 20}) {
    png[std::size_t(at)] = 0;
    png[std::size_t(at) + 1] = 0;
    png[std::size_t(at) + 2] = 0x40;  // 16384
    png[std::size_t(at) + 3] = 0;
  }
  try {
    load_texture_from_memory(png.data(), png.size(), "huge.png", true);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("claims 16384 x 16384 texels, which its"),
              std::string::npos)
        << e.what();
  }
}

// fuzz_image: a 34 KiB PNG whose IDAT chunk claimed 1.5 GB made stb_image
// grow its buffer to 2 GiB before it found the data short. A chunk longer
// than the bytes after it is refused before stb sees the file.
TEST(Texture, APngChunkLongerThanTheFileIsRefusedBeforeDecoding) {
  std::vector<unsigned char> png = black_png(16, 16);
  std::size_t at = 8;  // the first chunk, after the signature (PNG 1.2, 5.3)
  while (!std::equal(png.begin() + std::ptrdiff_t(at) + 4, png.begin() + std::ptrdiff_t(at) + 8,
                     "IDAT")) {
    const std::size_t length = std::size_t(png[at]) << 24 | std::size_t(png[at + 1]) << 16 |
                               std::size_t(png[at + 2]) << 8 | png[at + 3];
    at += 12 + length;
    ASSERT_LT(at + 8, png.size());
  }
  png[at] = 0x60;  // 1610612736 bytes, big-endian
  png[at + 1] = png[at + 2] = png[at + 3] = 0;
  try {
    load_texture_from_memory(png.data(), png.size(), "long-chunk.png", true);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("claims 1610612736 bytes"), std::string::npos) << e.what();
  }
}

TEST(Texture, AHighlyCompressedPngStillLoads) {
  // 2048 x 2048 zeros: 4.2 MB of rows in a file of a few KB, within 2x of
  // the limit the check above assumes, and well formed.
  std::vector<unsigned char> png = black_png(2048, 2048);
  ASSERT_LT(png.size(), 2 * (2049u * 2048u / 1032u));
  auto t = load_texture_from_memory(png.data(), png.size(), "black.png", false);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->width(), 2048);
  EXPECT_EQ(t->at(0, 1000, 1000).x, 0.0f);
}
