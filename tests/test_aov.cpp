// The AOVs (spec, "Additions: outputs"): the equation's terms add up to the
// image under every shading model and reflection model, with shadows,
// textures, emission, the environment, transparency and Gouraud's clamps;
// each term is what its formula says; the surface AOVs are the surface's;
// and asking for them changes nothing in the image.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "illum/aov.h"
#include "illum/render.h"
#include "test_support.h"

using namespace illum;
using illum::test::scene_from;

namespace {

const char* kShadings[] = {"flat", "gouraud", "phong"};
const std::vector<Aov> kTerms = {Aov::ambient, Aov::diffuse, Aov::specular, Aov::emission,
                                 Aov::environment};

const std::string kMaterials[] = {
    R"({"model": "lambert", "kd": [0.7, 0.4, 0.2]})",
    R"({"model": "phong", "kd": [0.5, 0.5, 0.6], "ks": [0.5, 0.5, 0.5], "shininess": 20})",
    R"({"model": "blinn-phong", "kd": [0.3, 0.6, 0.3], "ks": [0.6, 0.6, 0.6], "shininess": 40})",
    R"({"model": "cook-torrance", "base_color": [0.9, 0.6, 0.3], "metallic": 0.5, "roughness": 0.4})",
};

// A sphere and a box on a textured floor: a shadowed spot light, an
// unshadowed point light, ambient light, an environment, an emitting box.
// `extra` adds top-level keys.
std::string scene_json(const std::string& ball, const char* shading, const std::string& extra = "",
                       float intensity = 1) {
  const std::string texture = std::string(ILLUM_CONFORMANCE_SCENES) + "/textures/pattern.png";
  return R"({"image": {"width": 96, "height": 72, "background": [0.1, 0.2, 0.3]},
    "camera": {"position": [0, 2.5, 5], "target": [0, 0.4, 0], "fov_y": 45, "near": 1, "far": 20},
    "shading": ")" +
         std::string(shading) + R"(", "ambient": [0.2, 0.2, 0.25],
    "environment": {"color": [0.3, 0.25, 0.2]},
    "lights": [
      {"type": "spot", "position": [2, 4, 2], "direction": [-2, -4, -2], "cutoff": 40, "exponent": 4,
       "intensity": )" +
         std::to_string(intensity) +
         R"(, "shadow": {"resolution": 256, "filter": "pcf", "kernel": 3}},
      {"type": "point", "position": [-3, 2, 3], "intensity": 0.8, "attenuation": [1, 0, 0.05]}],
    "materials": {"ball": )" +
         ball + R"(,
      "floor": {"model": "phong", "kd": [0.8, 0.8, 0.8], "ks": [0.3, 0.3, 0.3], "shininess": 10,
                "texture": ")" +
         texture + R"("},
      "glow": {"model": "lambert", "kd": [0.2, 0.2, 0.2], "emission": [0.5, 0.1, 0.0]}},
    "objects": [
      {"primitive": "plane", "size": 6, "material": "floor"},
      {"primitive": "sphere", "radius": 0.8, "material": "ball", "transform": {"translate": [-0.5, 0.8, 0]}},
      {"primitive": "cube", "size": 0.6, "material": "glow", "transform": {"translate": [1.2, 0.3, 0.5]}}])" +
         extra + "}";
}

const LinearImage& aov_image(const AovImages& aovs, Aov aov, int light = -1) {
  for (const AovImage& a : aovs.images)
    if (a.aov == aov && a.light == light) return a.image;
  throw std::runtime_error("no such AOV: " + std::string(aov_name(aov)));
}

// The largest difference, over every pixel and channel, between the image
// and the sum of its terms, relative to the value (at least 1).
float worst_sum_error(const LinearImage& image, const AovImages& aovs) {
  float worst = 0;
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    Rgb sum{};
    for (Aov t : kTerms) sum += aov_image(aovs, t).pixels[i];
    const Rgb d = sum - image.pixels[i];
    for (float c : {d.x, d.y, d.z})
      worst = std::max(worst, std::abs(c) / std::max(1.0f, std::abs(image.pixels[i].x)));
  }
  return worst;
}

// Renders with and without the terms: the image must not change.
AovImages render_terms(const Scene& scene, LinearImage& image, RenderOptions options = {}) {
  Renderer renderer(2);
  const LinearImage plain = renderer.render(scene, options);
  options.aovs = kTerms;
  renderer.render(scene, options, image);
  EXPECT_EQ(plain.pixels.size(), image.pixels.size());
  for (std::size_t i = 0; i < plain.pixels.size(); ++i) {
    EXPECT_EQ(plain.pixels[i], image.pixels[i]) << "pixel " << i << ": AOVs changed the image";
    if (plain.pixels[i] != image.pixels[i]) break;
  }
  return renderer.aov_images();
}

TEST(Aov, TheTermsAddUpToTheImageInEveryShadingAndReflectionModel) {
  for (const char* shading : kShadings)
    for (const std::string& ball : kMaterials) {
      SCOPED_TRACE(std::string(shading) + " " + ball);
      LinearImage image;
      AovImages aovs = render_terms(scene_from(scene_json(ball, shading)), image);
      EXPECT_LT(worst_sum_error(image, aovs), 2e-6f);
      // Every term is there somewhere: the test would pass on zeros else.
      for (Aov t : kTerms) {
        float most = 0;
        for (const Rgb& p : aov_image(aovs, t).pixels) most = std::max(most, p.x + p.y + p.z);
        EXPECT_GT(most,
                  t == Aov::specular && ball.find("lambert") != std::string::npos ? -1 : 0.01f)
            << aov_name(t);
      }
    }
}

TEST(Aov, TheTermsAddUpWhereGouraudsClampsBindAndWithMultisampling) {
  // A light bright enough that vertex colours and pixels clamp: the terms
  // are scaled as the colour was.
  for (const char* shading : kShadings) {
    SCOPED_TRACE(shading);
    LinearImage image;
    RenderOptions options;
    options.samples = 4;
    AovImages aovs =
        render_terms(scene_from(scene_json(kMaterials[1], shading, "", 6)), image, options);
    EXPECT_LT(worst_sum_error(image, aovs), 2e-6f);
    float brightest = 0;
    for (const Rgb& p : aov_image(aovs, Aov::diffuse).pixels) brightest = std::max(brightest, p.x);
    EXPECT_GT(brightest, 0.9f);
  }
}

TEST(Aov, TheTermsAddUpThroughBlendedSurfaces) {
  std::string json = scene_json(kMaterials[2], "phong");
  // A half-transparent pane in front of everything.
  json.replace(
      json.find(R"("glow": )"), 0,
      R"("pane": {"model": "lambert", "kd": [0.2, 0.5, 0.9], "opacity": 0.4, "alpha_mode": "blend", "double_sided": true}, )");
  json.replace(
      json.rfind("]"), 0,
      R"(, {"primitive": "plane", "size": 2, "material": "pane", "transform": {"translate": [0, 0.8, 1.5], "rotate": [80, 0, 0]}})");
  LinearImage image;
  AovImages aovs = render_terms(scene_from(json), image);
  EXPECT_LT(worst_sum_error(image, aovs), 2e-6f);
}

TEST(Aov, EachTermIsItsFormula) {
  // A Phong quad facing the camera, lit head-on by one directional light:
  // ambient I_a k_a, diffuse k_d I, specular k_s I ((r.v)^p = 1 at the
  // centre), emission, the environment's k_d E / pi + k_s of a uniform
  // environment of colour L: k_d L + k_s L.
  const std::string json = R"({"image": {"width": 33, "height": 33, "background": [0, 0, 0]},
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y": 30, "near": 1, "far": 10},
    "shading": "phong", "ambient": [0.5, 0.25, 0.125],
    "environment": {"color": [0.1, 0.2, 0.3], "visible": false},
    "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 0.5}],
    "materials": {"m": {"model": "phong", "ka": [0.2, 0.4, 0.8], "kd": [0.5, 0.5, 0.5],
                        "ks": [0.25, 0.25, 0.25], "shininess": 8, "emission": [0.01, 0.02, 0.03]}},
    "objects": [{"primitive": "plane", "size": 1.5, "material": "m", "transform": {"rotate": [90, 0, 0]}}]})";
  Renderer renderer(1);
  RenderOptions options;
  options.aovs = {Aov::ambient, Aov::diffuse, Aov::specular, Aov::emission,  Aov::environment,
                  Aov::albedo,  Aov::normal,  Aov::depth,    Aov::visibility};
  renderer.render(scene_from(json), options);
  const AovImages& aovs = renderer.aov_images();
  auto centre = [&](Aov a) { return aov_image(aovs, a).at(16, 16); };
  auto near = [](Rgb a, Rgb b) { return length(a - b) < 2e-3f; };
  EXPECT_TRUE(near(centre(Aov::ambient), {0.1f, 0.1f, 0.1f}));
  EXPECT_TRUE(near(centre(Aov::diffuse), {0.25f, 0.25f, 0.25f}));
  EXPECT_TRUE(near(centre(Aov::specular), {0.125f, 0.125f, 0.125f}));
  EXPECT_TRUE(near(centre(Aov::emission), {0.01f, 0.02f, 0.03f}));
  EXPECT_TRUE(near(centre(Aov::environment), Rgb{0.1f, 0.2f, 0.3f} * 0.75f))
      << centre(Aov::environment).x;
  EXPECT_TRUE(near(centre(Aov::albedo), {0.5f, 0.5f, 0.5f}));
  EXPECT_TRUE(near(centre(Aov::normal), {0, 0, 1}));
  EXPECT_NEAR(centre(Aov::depth).x, 4, 1e-4);
  // No light has a shadow map: no visibility image.
  for (const AovImage& a : aovs.images) EXPECT_NE(a.aov, Aov::visibility);
  // The corner sees the background: the environment term holds it, depth
  // is infinite, and the PNG's normal is black there, mid-grey's normal
  // (0, 0, 1) -> (0.5, 0.5, 1) at the centre.
  EXPECT_EQ(aov_image(aovs, Aov::environment).at(0, 0), Rgb{});  // the background is black
  EXPECT_TRUE(std::isinf(aov_image(aovs, Aov::depth).at(0, 0).x));
  for (const AovImage& a : aovs.images)
    if (a.aov == Aov::normal) {
      const LinearImage shown = aov_for_display(a, aovs);
      EXPECT_EQ(shown.at(0, 0), Rgb{});
      EXPECT_TRUE(near(shown.at(16, 16), {0.5f, 0.5f, 1}));
    } else if (a.aov == Aov::depth) {
      const LinearImage shown = aov_for_display(a, aovs);
      EXPECT_NEAR(shown.at(16, 16).x, 3.0f / 9.0f, 1e-4);
      EXPECT_EQ(shown.at(0, 0).x, 1);
    }
}

TEST(Aov, VisibilityIsEachShadowedLightsLitFraction) {
  for (const char* shading : kShadings) {
    SCOPED_TRACE(shading);
    Scene scene = scene_from(scene_json(kMaterials[0], shading));
    Renderer renderer(2);
    RenderOptions options;
    options.aovs = {Aov::visibility, Aov::diffuse};
    renderer.render(scene, options);
    const AovImages& aovs = renderer.aov_images();
    ASSERT_EQ(aovs.images.size(), 2u);  // light 0 only: light 1 has no shadow map
    EXPECT_EQ(aovs.images[0].name(), "visibility.0");
    EXPECT_EQ(aovs.images[1].name(), "diffuse");
    const LinearImage& lit = aovs.images[0].image;
    int shadowed = 0, unshadowed = 0;
    for (const Rgb& p : lit.pixels) {
      EXPECT_GE(p.x, 0);
      EXPECT_LE(p.x, 1);
      shadowed += p.x < 0.01f;
      unshadowed += p.x > 0.99f;
    }
    // The ball's shadow on the floor, and light elsewhere.
    EXPECT_GT(shadowed, 100);
    EXPECT_GT(unshadowed, 2000);
  }
}

TEST(Aov, TheAlbedoTakesTexturesAndNoAovsMeansNoImages) {
  Renderer renderer(2);
  Scene scene = scene_from(scene_json(kMaterials[0], "gouraud"));
  RenderOptions options;
  options.aovs = {Aov::albedo};
  renderer.render(scene, options);
  // The floor's texture shows in its albedo: many distinct values.
  const LinearImage& albedo = renderer.aov_images().images.at(0).image;
  std::vector<float> reds;
  for (int x = 0; x < albedo.width; ++x) reds.push_back(albedo.at(x, albedo.height - 2).x);
  std::sort(reds.begin(), reds.end());
  EXPECT_GT(reds.back() - reds.front(), 0.2f);
  renderer.render(scene, {});
  EXPECT_TRUE(renderer.aov_images().images.empty());
}

TEST(Aov, NamesRoundTrip) {
  for (Aov a : kEveryAov) EXPECT_EQ(aov_from_name(aov_name(a)), a);
  EXPECT_FALSE(aov_from_name("shadowmap"));
  EXPECT_EQ(shadow_map_aov_name("light2"), "shadowmap.2");
  EXPECT_EQ(shadow_map_aov_name("light1_nz"), "shadowmap.1.-z");
}

}  // namespace
