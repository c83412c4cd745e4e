// Conformance with an independent implementation: every scene in
// tests/conformance/ is drawn by illum and by Mesa's OpenGL (gl_reference.h),
// in each shading model, and the images must agree over the pixels that are
// not within one pixel of a silhouette. Issue 3 asks for PSNR >= 40 dB and no
// pixel off by more than 8/255; the two agree far better than that (about
// 80 dB, 1/255), and bounds that loose would pass a Blinn-Phong exponent that
// is 15% off (53 dB, 10/255). So the test holds them to 60 dB and 3/255.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gl_reference.h"
#include "render/frame.h"
#include "shadow/shadow_map.h"
#include "test_support.h"

using namespace illum;
namespace fs = std::filesystem;

namespace {

struct Case {
  std::string scene;
  ShadingModel shading;
  test::GlPath path;
};

std::string name_of(const Case& c) {
  static const char* shading[] = {"flat", "gouraud", "phong"};
  std::string n = c.scene + "_" + shading[int(c.shading)] +
                  (c.path == test::GlPath::fixed_function ? "_fixed_function" : "_glsl");
  for (char& ch : n)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return n;
}

// Whether OpenGL's fixed-function lighting computes the spec's equation for
// this scene: Blinn-Phong or Lambert only, Gouraud, GL's limits on exponents,
// and no fog (GL fogs by a per-vertex eye-space depth, the spec by the
// per-pixel Euclidean distance).
bool fixed_function_applies(const Scene& s) {
  if (s.fog.mode != FogMode::none) return false;
  for (const Instance& i : s.instances) {
    const Material& m = s.materials[i.material];
    if (const auto* b = std::get_if<BlinnPhong>(&m.brdf)) {
      if (b->shininess > 128) return false;
    } else if (!std::holds_alternative<Lambert>(m.brdf)) {
      return false;
    }
  }
  if (s.lights)
    for (const Light& l : *s.lights)
      if (std::optional<OpenGlLight> gl = l.opengl(); !gl || gl->spot_exponent > 128) return false;
  return true;
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(ILLUM_CONFORMANCE_SCENES))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  for (const fs::path& f : files) {
    Scene s = load_scene_file(f);
    for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong})
      cases.push_back({f.stem().string(), m, test::GlPath::glsl});
    if (fixed_function_applies(s))
      cases.push_back({f.stem().string(), ShadingModel::gouraud, test::GlPath::fixed_function});
  }
  return cases;
}

// The spec's encoding, written here again: sRGB curve or clamp, then round.
uint8_t encode_channel(float v, Encoding e) {
  v = std::clamp(v, 0.0f, 1.0f);
  if (e == Encoding::srgb)
    v = v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1 / 2.4f) - 0.055f;
  return uint8_t(std::floor(v * 255 + 0.5f));
}

Image8 to_bytes(const LinearImage& img, Encoding e) {
  Image8 out;
  out.width = img.width;
  out.height = img.height;
  for (const Rgb& c : img.pixels)
    for (int ch = 0; ch < 3; ++ch) out.rgb.push_back(encode_channel(c[ch], e));
  return out;
}

// PSNR and the worst difference over the pixels whose 3 x 3 neighbourhood
// sees one object only in the GL render (none of the background either).
struct Agreement {
  double psnr = 0;
  int worst = 0, compared = 0;
};

Agreement compare_inside_objects(const Image8& ours, const Image8& theirs,
                                 const test::GlFrame& gl) {
  const int w = ours.width, h = ours.height;
  double squared = 0;
  Agreement a;
  for (int y = 1; y < h - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      uint32_t id = gl.object[std::size_t(y * w + x)];
      bool edge = id == 0;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx)
          edge |= gl.object[std::size_t((y + dy) * w + x + dx)] != id;
      if (edge) continue;
      ++a.compared;
      for (int ch = 0; ch < 3; ++ch) {
        std::size_t i = std::size_t(y * w + x) * 3 + std::size_t(ch);
        int d = std::abs(int(ours.rgb[i]) - int(theirs.rgb[i]));
        squared += double(d) * d;
        a.worst = std::max(a.worst, d);
      }
    }
  double mse = squared / (3.0 * std::max(a.compared, 1));
  a.psnr = mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
  return a;
}

class Conformance : public testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Conformance, MatchesMesa) {
  const Case& c = GetParam();
  Scene scene = load_scene_file(fs::path(ILLUM_CONFORMANCE_SCENES) / (c.scene + ".json"));
  const int w = scene.image.width, h = scene.image.height;
  RenderOptions options;
  options.shading = c.shading;
  options.samples = 1;
  Image8 ours = to_bytes(test::render(scene, 2, options), scene.image.encoding);
  test::GlFrame gl = test::render_gl(scene, w, h, c.shading, c.path);
  Image8 theirs = to_bytes(gl.color, scene.image.encoding);

  // Silhouettes: a pixel whose 3 x 3 neighbourhood sees more than one object
  // (or the background) in the GL render; there the two rasterizers may
  // legitimately cover different pixels.
  std::vector<uint8_t> diff(ours.rgb.size(), 0);
  double squared = 0;
  int compared = 0, worst = 0, worst_x = 0, worst_y = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint32_t id = gl.object[std::size_t(y * w + x)];
      bool edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          int nx = std::clamp(x + dx, 0, w - 1), ny = std::clamp(y + dy, 0, h - 1);
          edge |= gl.object[std::size_t(ny * w + nx)] != id;
        }
      if (edge) continue;
      ++compared;
      for (int ch = 0; ch < 3; ++ch) {
        std::size_t i = std::size_t(y * w + x) * 3 + std::size_t(ch);
        int d = std::abs(int(ours.rgb[i]) - int(theirs.rgb[i]));
        diff[i] = uint8_t(std::min(255, d * 16));
        squared += double(d) * d;
        if (d > worst) {
          worst = d;
          worst_x = x;
          worst_y = y;
        }
      }
    }
  double mse = squared / (3.0 * compared);
  double psnr = mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
  fs::path dir = test::output_dir() / "conformance";
  fs::create_directories(dir);
  std::string name = name_of(c);
  write_png(dir / (name + "_illum.png"), ours);
  write_png(dir / (name + "_mesa.png"), theirs);
  write_png(dir / (name + "_diff16x.png"), Image8{w, h, diff});
  RecordProperty("psnr", std::to_string(psnr));
  EXPECT_GT(compared, w * h / 4) << "too few pixels compared";
  EXPECT_GE(psnr, 60.0) << name;
  EXPECT_LE(worst, 3) << name << ": worst pixel at " << worst_x << "," << worst_y;
  std::printf("%-40s PSNR %6.2f dB, worst %d/255, %d pixels compared\n", name.c_str(), psnr, worst,
              compared);
}

// Shadow buffering against OpenGL (issue 4): the maps are drawn by OpenGL
// from the light projections illum fits, with OpenGL's rasterizer and depth,
// and the GLSL does its own compares. Shadow edges may fall on different
// pixels, so the bar is the 30 dB rather than 60.
TEST(ShadowConformance, MatchesMesa) {
  for (const char* name : {"directional", "spot"}) {
    Scene scene = load_scene_file(fs::path(ILLUM_CONFORMANCE_SCENES) / "shadows" /
                                  (std::string(name) + ".json"));
    const int w = scene.image.width, h = scene.image.height;
    RenderOptions options;
    options.shading = ShadingModel::phong;
    Image8 ours = to_bytes(test::render(scene, 2, options), scene.image.encoding);
    Frame frame = make_frame(scene, w, h, 1, ShadingModel::phong);
    std::vector<std::pair<std::size_t, Mat4>> views;
    for (std::size_t l = 0; l < frame.lights.size(); ++l)
      if (frame.lights[l].shadow)
        views.push_back({l, shadow_projections(frame.lights[l], scene, scene.world_bounds(), frame,
                                               nullptr)[0]});
    ASSERT_EQ(views.size(), 1u);
    test::GlFrame gl = test::render_gl(scene, w, h, ShadingModel::phong, test::GlPath::glsl, views);
    Image8 theirs = to_bytes(gl.color, scene.image.encoding);
    Agreement a = compare_inside_objects(ours, theirs, gl);
    fs::path dir = test::output_dir() / "conformance";
    fs::create_directories(dir);
    write_png(dir / (std::string("shadow_") + name + "_illum.png"), ours);
    write_png(dir / (std::string("shadow_") + name + "_mesa.png"), theirs);
    std::printf("shadow %-12s PSNR %6.2f dB over %d pixels\n", name, a.psnr, a.compared);
    EXPECT_GT(a.compared, w * h / 4) << name;
    EXPECT_GE(a.psnr, 30.0) << name;
  }
}

// Texture mapping against OpenGL (issue 5): the same decoded texels, sampled
// by OpenGL's own bilinear filter (no mip-maps) in the GLSL Phong path.
TEST(TextureConformance, MatchesMesa) {
  Scene scene = load_scene_file(fs::path(ILLUM_CONFORMANCE_SCENES) / "textures" / "plane.json");
  const int w = scene.image.width, h = scene.image.height;
  RenderOptions options;
  options.shading = ShadingModel::phong;
  Image8 ours = to_bytes(test::render(scene, 2, options), scene.image.encoding);
  test::GlFrame gl = test::render_gl(scene, w, h, ShadingModel::phong, test::GlPath::glsl);
  Image8 theirs = to_bytes(gl.color, scene.image.encoding);
  Agreement a = compare_inside_objects(ours, theirs, gl);
  fs::path dir = test::output_dir() / "conformance";
  fs::create_directories(dir);
  write_png(dir / "texture_plane_illum.png", ours);
  write_png(dir / "texture_plane_mesa.png", theirs);
  std::printf("textured plane PSNR %6.2f dB, worst %d/255 over %d pixels\n", a.psnr, a.worst,
              a.compared);
  EXPECT_GT(a.compared, w * h / 3);
  EXPECT_GE(a.psnr, 40.0);
}

INSTANTIATE_TEST_SUITE_P(Scenes, Conformance, testing::ValuesIn(all_cases()),
                         [](const testing::TestParamInfo<Case>& p) { return name_of(p.param); });
