// Whole frames: exact pixel values where the equation can be worked out by
// hand, visibility rules, anti-aliasing, and thread-count determinism.
#include <gtest/gtest.h>

#include <set>

#include "test_support.h"

using namespace illum;
using test::scene_from;

namespace {

// A camera looking down -z at a plane facing it: every pixel sees n = +z.
std::string facing_plane(
    const std::string& extra,
    const std::string& material = R"({"model": "lambert", "kd": [0.5, 0.25, 1]})") {
  return R"({"image": {"width": 40, "height": 30, "background": [0.2, 0.1, 0], "encoding": "linear"},
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "near": 1, "far": 10},
    "materials": {"m": )" +
         material + R"(}, )" + extra + R"(
    "objects": [{"primitive": "plane", "size": 2, "material": "m", "transform": {"rotate": [90, 0, 0]}}]})";
}

}  // namespace

TEST(Render, LambertPlaneHasTheHandComputedColour) {
  // Directional light at 60 degrees from the normal, intensity 2, ambient 0.1:
  // I = 0.1 * kd + 2 * kd * cos 60 = 1.1 kd.
  Scene s = scene_from(facing_plane(R"("ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [0, -0.8660254, -0.5], "intensity": 2}],)"));
  LinearImage img = test::render(s);
  test::expect_near(img.at(20, 15), Rgb{0.5f, 0.25f, 1} * 1.1f);
  test::expect_near(img.at(0, 0), {0.2f, 0.1f, 0});  // the background, exactly
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud}) {
    RenderOptions o;
    o.shading = m;
    // Gouraud clamps per vertex: 1.1 clamps to 1.
    Rgb expected = Rgb{0.5f, 0.25f, 1} * 1.1f;
    if (m == ShadingModel::gouraud) expected = clamp01(expected);
    test::expect_near(test::render(s, 2, o).at(20, 15), expected);
  }
}

TEST(Render, PlaneCoversTheExpectedPixels) {
  // The plane spans [-1, 1]^2 at distance 5 with fov_y 45: half-height in
  // pixels is 15 / (5 tan 22.5) = 7.24, so rows 8 to 21 are covered.
  Scene s = scene_from(facing_plane(R"("lights": [],)"));
  LinearImage img = test::render(s);
  float half = 15 / (5 * std::tan(radians(22.5f)));
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      bool inside = std::abs(x + 0.5f - 20) < half && std::abs(y + 0.5f - 15) < half;
      bool drawn = img.at(x, y).x != 0.2f;
      EXPECT_EQ(drawn, inside) << x << "," << y;
    }
}

TEST(Render, BackFacesAreCulledAndDoubleSidedFacesLitFromTheirSide) {
  std::string away = R"({"image": {"width": 20, "height": 20, "encoding": "linear"},
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0]}, "ambient": [0, 0, 0],
    "lights": [{"type": "directional", "direction": [0, 0, -1]}],
    "materials": {"m": {"model": "lambert", "kd": [1, 1, 1], "double_sided": DS}},
    "objects": [{"primitive": "plane", "size": 4, "material": "m", "transform": {"rotate": [-90, 0, 0]}}]})";
  auto with_flag = [&](const char* flag) {
    std::string t = away;
    t.replace(t.find("DS"), 2, flag);
    return scene_from(t);
  };
  // The plane's front faces -z: the camera sees its back.
  EXPECT_EQ(test::render(with_flag("false")).at(10, 10).x, 0);
  // Double-sided: the normal flips toward the viewer and the light behind the camera lights it.
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong}) {
    RenderOptions o;
    o.shading = m;
    EXPECT_NEAR(test::render(with_flag("true"), 2, o).at(10, 10).x, 1, 1e-5f);
  }
}

TEST(Render, NearerSurfaceWinsAndTiesGoToTheFirstDrawn) {
  std::string base = R"({"image": {"width": 20, "height": 20, "encoding": "linear"},
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0]}, "ambient": [1, 1, 1], "lights": [],
    "materials": {"red": {"kd": [1, 0, 0]}, "blue": {"kd": [0, 0, 1]}},
    "objects": [
      {"primitive": "plane", "size": 4, "material": "red", "transform": {"rotate": [90, 0, 0], "translate": [0, 0, ZR]}},
      {"primitive": "plane", "size": 4, "material": "blue", "transform": {"rotate": [90, 0, 0], "translate": [0, 0, ZB]}}]})";
  auto scene = [&](const char* zr, const char* zb) {
    std::string t = base;
    t.replace(t.find("ZR"), 2, zr);
    t.replace(t.find("ZB"), 2, zb);
    return scene_from(t);
  };
  EXPECT_EQ(test::render(scene("0", "1")).at(10, 10).z, 1);  // blue in front, drawn second
  EXPECT_EQ(test::render(scene("1", "0")).at(10, 10).x, 1);  // red in front, drawn first
  Rgb tie = test::render(scene("0", "0")).at(10, 10);
  EXPECT_EQ(tie.x, 1);  // coplanar: the first drawn wins
  EXPECT_EQ(tie.z, 0);
}

TEST(Render, FlatShadingIsConstantPerTriangle) {
  Scene s =
      scene_from(R"({"image": {"width": 64, "height": 64, "encoding": "linear"}, "shading": "flat",
    "lights": [{"type": "point", "position": [1, 2, 3]}],
    "objects": [{"primitive": "sphere", "segments": 6, "rings": 3}]})");
  LinearImage img = test::render(s);
  // With 6 segments and 3 rings there are few distinct colours.
  std::set<std::tuple<float, float, float>> colours;
  for (const Rgb& c : img.pixels) colours.insert({c.x, c.y, c.z});
  EXPECT_LE(colours.size(), 2u * 6 * 2 + 1);
  EXPECT_GE(colours.size(), 4u);
}

TEST(Render, FogBlendsByEyeDistanceButNotTheBackground) {
  Scene s = scene_from(facing_plane(R"("ambient": [1, 1, 1], "lights": [],
    "fog": {"color": [0, 1, 0], "start": 4, "end": 6},)",
                                    R"({"model": "lambert", "kd": [1, 0, 0]})"));
  LinearImage img = test::render(s);
  // At the centre z_eye = 5: halfway between start and end.
  test::expect_near(img.at(20, 15), {0.5f, 0.5f, 0}, 1e-3f);
  test::expect_near(img.at(0, 0), {0.2f, 0.1f, 0});
  // Off centre the eye distance is larger: more fog.
  EXPECT_LT(img.at(14, 9).x, img.at(20, 15).x);
}

TEST(Render, SupersamplingAveragesAnOrderedGrid) {
  // A plane edge at x = 10.25 pixels: with 4 x 4 samples at (i + 0.5) / 4,
  // three of the four sample columns of pixel 10 are inside.
  std::string json = R"({"image": {"width": 20, "height": 20, "encoding": "linear", "samples": 16},
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0]}, "ambient": [1, 1, 1], "lights": [],
    "objects": [{"primitive": "plane", "size": 8, "transform": {"rotate": [90, 0, 0], "translate": [X, 0, 0]}}]})";
  // x_ndc = 10.25 / 10 - 1 = 0.025 at the plane's left edge, at distance 5.
  float left = 0.025f * 5 * std::tan(radians(22.5f));
  json.replace(json.find("X"), 1, std::to_string(left + 4));
  Scene s = scene_from(json);
  LinearImage img = test::render(s);
  // Ambient 1 times ka 0.8 on three quarters of the samples, background 0 on the rest.
  EXPECT_NEAR(img.at(10, 10).x, 0.8f * 0.75f, 1e-5f);
  EXPECT_NEAR(img.at(11, 10).x, 0.8f, 1e-5f);
  EXPECT_EQ(img.at(9, 10).x, 0);
}

TEST(Render, ImageIsIdenticalWhateverTheThreadCount) {
  Scene demo = demo_scene();
  RenderOptions small;
  small.width = 320;
  small.height = 180;
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong}) {
    small.shading = m;
    Image8 one = encode(test::render(demo, 1, small), Encoding::srgb);
    for (int threads : {2, 3, 8}) {
      Image8 many = encode(test::render(demo, threads, small), Encoding::srgb);
      EXPECT_EQ(one.rgb, many.rgb) << threads << " threads";
    }
    if (m == ShadingModel::phong) write_png(test::output_dir() / "demo_small.png", one);
  }
}

TEST(Render, OverridesReplaceTheSceneSettings) {
  Scene s = scene_from(facing_plane(R"("lights": [],)"));
  RenderOptions o;
  o.width = 13;
  o.height = 7;
  LinearImage img = test::render(s, 2, o);
  EXPECT_EQ(img.width, 13);
  EXPECT_EQ(img.height, 7);
  EXPECT_EQ(img.pixels.size(), 91u);
}

TEST(Render, StatsCountTrianglesAndSamples) {
  Scene s = scene_from(facing_plane(R"("lights": [],)"));
  Renderer r(2);
  RenderStats stats;
  r.render(s, {}, &stats);
  EXPECT_EQ(stats.triangles_submitted, 2u);
  EXPECT_EQ(stats.triangles_rasterized, 2u);
  EXPECT_EQ(stats.samples_shaded, 14u * 14u);
  // The stages follow one another within the frame.
  for (double stage : {stats.environment_ms, stats.shadow_pass_ms, stats.vertex_ms, stats.setup_ms,
                       stats.tiles_ms})
    EXPECT_GE(stage, 0.0);
  EXPECT_LE(stats.environment_ms + stats.shadow_pass_ms + stats.vertex_ms + stats.setup_ms +
                stats.tiles_ms,
            stats.frame_ms + 1e-9);  // the same interval, summed in rounded parts
}

TEST(Render, TextureMultipliesDiffuseAndAmbientButNotSpecular) {
  // A one-texel map of linear 0.25 (sRGB 137) on a plane facing the camera,
  // a light along the normal at intensity 2: n.s = 1, and S = 1 everywhere
  // (shininess 0), whichever point the model evaluates.
  std::filesystem::path dir = test::output_dir() / "texture_split";
  std::filesystem::create_directories(dir);
  write_png(dir / "quarter.png", Image8{1, 1, {137, 137, 137}});
  const float t = linear_from_srgb(137.0f / 255);
  Scene s = parse_scene(R"({"image": {"width": 16, "height": 16, "encoding": "linear"},
    "camera": {"position": [0, 0, 3], "target": [0, 0, 0]}, "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 2}],
    "materials": {"m": {"kd": [0.6, 0.6, 0.6], "ks": [0.3, 0.3, 0.3], "shininess": 0, "texture": "quarter.png"}},
    "objects": [{"primitive": "plane", "size": 4, "material": "m", "transform": {"rotate": [90, 0, 0]}}]})",
                        "t.json", dir);
  // Phong and flat: T (I_a k_a + 2 k_d) + 2 k_s, unclamped before encoding.
  const float lit = t * (0.1f * 0.6f + 2 * 0.6f) + 2 * 0.3f;
  // Gouraud clamps primary and secondary at the vertices first (spec).
  const float gouraud =
      std::min(1.0f, t * std::min(1.0f, 0.1f * 0.6f + 2 * 0.6f) + std::min(1.0f, 2 * 0.3f));
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong}) {
    RenderOptions o;
    o.shading = m;
    EXPECT_NEAR(test::render(s, 2, o).at(8, 8).x, m == ShadingModel::gouraud ? gouraud : lit, 1e-5f)
        << int(m);
  }
  EXPECT_GT(lit - gouraud, 0.05f);  // the two rules really differ here

  // A specular map multiplies k_s alone (and joins the separate specular colour).
  write_png(dir / "half.png", Image8{1, 1, {188, 188, 188}});
  const float t_s = linear_from_srgb(188.0f / 255);
  Scene spec = parse_scene(R"({"image": {"width": 16, "height": 16, "encoding": "linear"},
    "camera": {"position": [0, 0, 3], "target": [0, 0, 0]}, "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 2}],
    "materials": {"m": {"kd": [0.3, 0.3, 0.3], "ks": [0.3, 0.3, 0.3], "shininess": 0, "specular_map": "half.png"}},
    "objects": [{"primitive": "plane", "size": 4, "material": "m", "transform": {"rotate": [90, 0, 0]}}]})",
                           "s.json", dir);
  const float spec_lit = 0.1f * 0.3f + 2 * 0.3f + t_s * 2 * 0.3f;
  const float spec_gouraud =
      std::min(1.0f, std::min(1.0f, 0.1f * 0.3f + 2 * 0.3f) + t_s * std::min(1.0f, 2 * 0.3f));
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong}) {
    RenderOptions o;
    o.shading = m;
    EXPECT_NEAR(test::render(spec, 2, o).at(8, 8).x,
                m == ShadingModel::gouraud ? spec_gouraud : spec_lit, 1e-5f)
        << int(m);
  }
}

TEST(Render, AFrameDoesNotDependOnTheFramesBefore) {
  // The renderer keeps its buffers (and shadow maps) from frame to frame, as
  // the viewer renders: a frame with shadows after one without must equal
  // the first frame, and a fresh renderer's.
  Scene with = test::scene_from(R"({"image": {"width": 96, "height": 64},
    "camera": {"position": [0, 3, 5], "target": [0, 0.5, 0]},
    "lights": [{"type": "directional", "direction": [-1, -2, -1], "shadow": {"resolution": 256}},
               {"type": "point", "position": [2, 3, 2], "intensity": 0.6,
                "shadow": {"resolution": 128}}],
    "objects": [{"primitive": "plane", "transform": {"scale": 10}},
                {"primitive": "sphere", "transform": {"translate": [0, 1, 0]}}]})");
  Scene without = with;
  for (Light& light : *without.lights) light.shadow.reset();
  Renderer renderer(2);
  LinearImage first = renderer.render(with);
  LinearImage unshadowed = renderer.render(without);
  LinearImage again = renderer.render(with);
  LinearImage fresh = test::render(with);
  std::size_t differ_again = 0, differ_fresh = 0, differ_unshadowed = 0;
  for (std::size_t i = 0; i < first.pixels.size(); ++i) {
    differ_again += first.pixels[i].x != again.pixels[i].x;
    differ_fresh += first.pixels[i].x != fresh.pixels[i].x;
    differ_unshadowed += first.pixels[i].x != unshadowed.pixels[i].x;
  }
  EXPECT_GT(differ_unshadowed, 100u);  // the shadows are there to lose
  EXPECT_EQ(differ_again, 0u);
  EXPECT_EQ(differ_fresh, 0u);
}
