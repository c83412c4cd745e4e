// The environment light (spec, "Additions: transparency, emission,
// environment light"): white furnaces, a Monte Carlo reference computed
// here, a mirror that shows its map, the background, rotation, intensity,
// the occlusion map, and the scene file's errors.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <random>

#include "environment/lat_long.h"
#include "illum/brdf/cook_torrance.h"
#include "illum/error.h"
#include "illum/image.h"
#include "resolve/exr_file.h"
#include "test_support.h"

using namespace illum;
namespace fs = std::filesystem;

namespace {

const char* kShadings[] = {"flat", "gouraud", "phong"};

// One sphere of radius 1 at the origin seen from (0, 0, 4), filling most of
// a small square image, lit by an environment of `color` alone.
std::string sphere_scene(const std::string& material, const std::string& environment,
                         const char* shading = "phong", int size = 96) {
  const std::string s = std::to_string(size);
  return R"({"image": {"width": )" + s + R"(, "height": )" + s +
         R"(, "background": [0, 0, 1]},
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y": 40, "near": 1, "far": 10},
    "shading": ")" +
         shading + R"(", "ambient": [0, 0, 0], "lights": [],
    "environment": )" +
         environment + R"(,
    "materials": {"m": )" +
         material + R"(},
    "objects": [{"primitive": "sphere", "radius": 1, "segments": 96, "rings": 48, "material": "m"}]})";
}

// The pixels the sphere covers (the background is pure blue, which no
// test environment gives).
template <class F>
int for_sphere_pixels(const LinearImage& img, F&& f) {
  int n = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const Rgb c = img.at(x, y);
      if (c.x == 0 && c.y == 0 && c.z == 1) continue;
      f(x, y, c);
      ++n;
    }
  return n;
}

// The camera ray of pixel (x, y) as the renderer casts it, and where it meets
// the unit sphere: the analytic normal and direction to the eye.
struct SpherePoint {
  bool hit = false;
  Vec3 n, v;
};
SpherePoint sphere_at(int x, int y, int size) {
  const Vec3 eye{0, 0, 4};
  const float t = std::tan(radians(40) / 2);
  const Vec3 d = normalize(Vec3{(2 * (float(x) + 0.5f) / float(size) - 1) * t,
                                (1 - 2 * (float(y) + 0.5f) / float(size)) * t, -1});
  const float b = dot(eye, d), c = dot(eye, eye) - 1, disc = b * b - c;
  if (disc < 0) return {};
  const Vec3 p = eye + d * (-b - std::sqrt(disc));
  return {true, normalize(p), -d};
}

// A smooth sky: blue-white by height, with a broad warm glow; and its value
// looked up in a map the way a map would be (bilinear, here with libm).
Rgb smooth_sky(Vec3 d) {
  const float up = std::max(d.y, 0.0f);
  const Vec3 glow_axis = normalize(Vec3{0.6f, 0.5f, 0.6f});
  const float glow = 3 * std::exp(-8 * (1 - dot(d, glow_axis)));
  return Rgb{0.25f, 0.35f, 0.6f} * (0.3f + up) + Rgb{1, 0.7f, 0.4f} * glow +
         Rgb{0.05f, 0.04f, 0.03f};
}

std::shared_ptr<EnvironmentMap> map_of(int w, int h, Rgb (*radiance)(Vec3)) {
  auto map = std::make_shared<EnvironmentMap>();
  map->width = w;
  map->height = h;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      map->radiance.push_back(
          radiance(lat_long_direction((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h))));
  return map;
}

Rgb lookup(const EnvironmentMap& map, Vec3 d) {
  const float u = std::atan2(d.x, -d.z) / (2 * kPi) + 0.5f;
  const float v = 0.5f - std::asin(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
  const float fx = u * float(map.width) - 0.5f, fy = v * float(map.height) - 0.5f;
  const int x0 = int(std::floor(fx)), y0 = int(std::floor(fy));
  const float tx = fx - float(x0), ty = fy - float(y0);
  auto at = [&](int x, int y) {
    return map.at((x % map.width + map.width) % map.width, std::clamp(y, 0, map.height - 1));
  };
  return lerp(lerp(at(x0, y0), at(x0 + 1, y0), tx), lerp(at(x0, y0 + 1), at(x0 + 1, y0 + 1), tx),
              ty);
}

// The metal's reflection at a point by Monte Carlo: the single-scattering
// integral of L f (n.l) with GGX's half vectors (Walter et al. 2007, eq.
// 35-36; estimator F 4 V (n.l)(v.h) / (n.h)), and the multiple scattering
// the model adds (Fdez-Aguera 2019, eq. 16-18) from E_ss, F_ss E_ss and
// E(n) / pi (cosine-weighted samples) integrated here too.
Rgb ggx_reference(const EnvironmentMap& map, Vec3 n, Vec3 v, Rgb f0, float roughness,
                  std::mt19937& rng) {
  constexpr int kSamples = 2048;
  const float alpha = roughness * roughness, n_dot_v = dot(n, v);
  std::uniform_real_distribution<float> uniform(0, 1);
  const Vec3 t =
      normalize(std::abs(n.y) < 0.9f ? cross(Vec3{0, 1, 0}, n) : cross(Vec3{1, 0, 0}, n));
  const Vec3 b = cross(n, t);
  Rgb single{}, fss_ess{}, irradiance{};
  float ess = 0;
  // Stratified: a (0, 2)-sequence (Sobol's first two dimensions, pbrt 4,
  // 8.7), shifted at random per point (Cranley-Patterson rotation).
  const float shift1 = uniform(rng), shift2 = uniform(rng), shift3 = uniform(rng),
              shift4 = uniform(rng);
  auto stratified = [](uint32_t i, float shift, bool second) {
    uint32_t bits = 0;
    if (!second) {
      for (uint32_t bit = 0, m = i; bit < 32; ++bit, m >>= 1) bits |= (m & 1u) << (31 - bit);
    } else {
      for (uint32_t c = 1u << 31, m = i; m; m >>= 1, c ^= c >> 1)
        if (m & 1u) bits ^= c;
    }
    const float f = float(bits) * 2.3283064365386963e-10f + shift;
    return f >= 1 ? f - 1 : f;
  };
  for (int i = 0; i < kSamples; ++i) {
    const float u1 = stratified(uint32_t(i), shift1, false),
                u2 = stratified(uint32_t(i), shift2, true);
    const float cos2 = (1 - u1) / (1 + (alpha * alpha - 1) * u1);
    const float ch = std::sqrt(cos2), sh = std::sqrt(1 - cos2), phi = 2 * kPi * u2;
    const Vec3 h = t * (sh * std::cos(phi)) + b * (sh * std::sin(phi)) + n * ch;
    const float v_dot_h = dot(v, h);
    const Vec3 l = h * (2 * v_dot_h) - v;
    const float n_dot_l = dot(n, l);
    if (n_dot_l > 0 && v_dot_h > 0) {
      const float g = 4 * microfacet::visibility_smith_ggx_correlated(n_dot_v, n_dot_l, alpha) *
                      n_dot_l * v_dot_h / ch;
      const Rgb f = microfacet::fresnel_schlick(v_dot_h, f0);
      single += lookup(map, l) * f * g;
      fss_ess += f * g;
      ess += g;
    }
    const float r = std::sqrt(stratified(uint32_t(i), shift3, false)),
                a = 2 * kPi * stratified(uint32_t(i), shift4, true);
    irradiance +=
        lookup(map, t * (r * std::cos(a)) + b * (r * std::sin(a)) + n * std::sqrt(1 - r * r));
  }
  const float scale = 1.0f / kSamples;
  single = single * scale;
  fss_ess = fss_ess * scale;
  irradiance = irradiance * scale;
  const float ems = 1 - ess * scale;
  Rgb out;
  for (int k = 0; k < 3; ++k) {
    const float f_avg = (&f0.x)[k] + (1 - (&f0.x)[k]) / 21;
    const float f_ms = (&fss_ess.x)[k] * f_avg / (1 - ems * f_avg);
    (&out.x)[k] = (&single.x)[k] + f_ms * ems * (&irradiance.x)[k];
  }
  return out;
}

Scene with_map(const std::string& json, std::shared_ptr<const EnvironmentMap> map) {
  Scene scene = parse_scene(json, "environment.json", ".");
  scene.environment->map = std::move(map);
  return scene;
}

}  // namespace

TEST(Environment, AWhiteLambertianSphereInAWhiteFurnaceIsWhite) {
  // Spec: "A uniform white environment of radiance 1 on a white Lambertian
  // surface gives exactly k_d", in every shading model.
  for (const char* shading : kShadings) {
    const LinearImage img =
        test::render(parse_scene(sphere_scene(R"({"model": "lambert", "kd": [1, 1, 1]})",
                                              R"({"color": [1, 1, 1], "visible": false})", shading),
                                 "furnace.json", "."));
    float worst = 0;
    const int n = for_sphere_pixels(img, [&](int, int, Rgb c) {
      worst = std::max({worst, std::abs(c.x - 1), std::abs(c.y - 1), std::abs(c.z - 1)});
    });
    EXPECT_GT(n, 3000) << shading;
    EXPECT_LE(worst, 1.0f / 255) << shading;
  }
}

TEST(Environment, AWhiteMetalInAWhiteFurnaceLosesAtMostATenth) {
  // Issue 19: a Cook-Torrance sphere of metallic 1 and base colour 1 renders
  // at most 1 and at least 0.9 at every roughness from 0.05 to 1.
  for (float roughness : {0.05f, 0.1f, 0.25f, 0.5f, 0.75f, 1.0f}) {
    const std::string material =
        R"({"model": "cook-torrance", "base_color": [1, 1, 1], "metallic": 1, "roughness": )" +
        std::to_string(roughness) + "}";
    const LinearImage img = test::render(parse_scene(
        sphere_scene(material, R"({"color": [1, 1, 1], "visible": false})"), "furnace.json", "."));
    float lo = 2, hi = 0;
    for_sphere_pixels(img, [&](int, int, Rgb c) {
      lo = std::min({lo, c.x, c.y, c.z});
      hi = std::max({hi, c.x, c.y, c.z});
    });
    EXPECT_LE(hi, 1.0f + 1e-4f) << "roughness " << roughness;
    EXPECT_GE(lo, 0.9f) << "roughness " << roughness;
  }
}

namespace {

// A rough metal sphere rendered in `map` against the GGX lobe's
// reflection of the map integrated here by importance sampling at every
// pixel of the analytic sphere: the mean difference of the sRGB bytes over
// the pixels facing the camera (n.v >= 0.3) and over those toward the
// silhouette (0.1 to 0.3), where the split sum's lobe about one direction
// differs most from the stretched lobe of grazing views (Karis 2013).
struct ReferenceDifference {
  double facing = 0, grazing = 0, overall = 0;
};
ReferenceDifference against_reference(std::shared_ptr<const EnvironmentMap> map, float roughness,
                                      const std::string& name) {
  constexpr int kSize = 96;
  const Rgb base{0.95f, 0.7f, 0.4f};
  const LinearImage img = test::render(with_map(
      sphere_scene(R"({"model": "cook-torrance", "base_color": [0.95, 0.7, 0.4], "metallic": 1,
                     "roughness": )" +
                       std::to_string(roughness) + "}",
                   R"({"color": [1, 1, 1], "visible": false})", "phong", kSize),
      map));
  std::mt19937 rng(7);
  double difference[2] = {};
  int pixels[2] = {};
  LinearImage reference = img;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const SpherePoint s = sphere_at(x, y, kSize);
      if (!s.hit || dot(s.n, s.v) < 0.1f) continue;
      const Rgb expected = ggx_reference(*map, s.n, s.v, base, roughness, rng);
      reference.pixels[std::size_t(y * kSize + x)] = expected;
      const Rgb got = img.at(x, y);
      const int band = dot(s.n, s.v) >= 0.3f ? 0 : 1;
      for (int k = 0; k < 3; ++k)
        difference[band] += std::abs(int(quantize(srgb_from_linear((&got.x)[k]))) -
                                     int(quantize(srgb_from_linear((&expected.x)[k]))));
      ++pixels[band];
    }
  write_png(test::output_dir() / (name + ".png"), encode(img, Encoding::srgb));
  write_png(test::output_dir() / (name + "_reference.png"), encode(reference, Encoding::srgb));
  EXPECT_GT(pixels[0], 3000);
  EXPECT_GT(pixels[1], 300);
  const ReferenceDifference d{difference[0] / (3.0 * pixels[0]), difference[1] / (3.0 * pixels[1])};
  std::printf(
      "%s: mean difference %.2f/255 where n.v >= 0.3, %.2f/255 toward the silhouette, "
      "%.2f/255 overall\n",
      name.c_str(), d.facing, d.grazing,
      (difference[0] + difference[1]) / (3.0 * (pixels[0] + pixels[1])));
  return d;
}

// The smooth sky with its glow elsewhere: a second map, that the lean of
// the dominant direction was not fitted on.
Rgb other_sky(Vec3 d) {
  const float up = std::max(d.y, 0.0f);
  const Vec3 glow_axis = normalize(Vec3{-0.3f, 0.2f, 0.8f});
  const float glow = 3 * std::exp(-8 * (1 - dot(d, glow_axis)));
  return Rgb{0.3f, 0.3f, 0.5f} * (0.3f + up) + Rgb{0.9f, 0.8f, 0.5f} * glow +
         Rgb{0.05f, 0.04f, 0.03f};
}

}  // namespace

TEST(Environment, ARoughMetalMatchesAMonteCarloReference) {
  const ReferenceDifference d =
      against_reference(map_of(256, 128, smooth_sky), 0.5f, "environment_rough_metal");
  EXPECT_LE(d.overall, 2.0);
  EXPECT_LE(d.facing, 2.0);
  EXPECT_LE(d.grazing, 6.0);
  // On a map the dominant direction's lean was not fitted on.
  const ReferenceDifference other =
      against_reference(map_of(256, 128, other_sky), 0.3f, "environment_rough_metal_other");
  EXPECT_LE(other.overall, 2.0);
  EXPECT_LE(other.facing, 2.0);
  EXPECT_LE(other.grazing, 6.0);
}

namespace {

// A checkerboard of 8 x 4 squares over the sphere of directions.
Rgb checker(Vec3 d) {
  const Vec2 uv = lat_long_uv(d);
  const bool odd = (int(uv.x * 8) + int(uv.y * 4)) % 2 == 1;
  return odd ? Rgb{0.9f, 0.9f, 0.9f} : Rgb{0.05f, 0.05f, 0.05f};
}

// A map whose colour says where it looks: (x, y, z) / 2 + 1/2.
Rgb direction_colour(Vec3 d) {
  return d * 0.5f + Rgb{0.5f, 0.5f, 0.5f};
}

// An image of the camera at the origin looking down -z, nothing in view:
// only the background.
std::string empty_view(const std::string& environment) {
  return R"({"image": {"width": 33, "height": 33, "background": [0, 0, 1]},
    "camera": {"position": [0, 0, 0], "target": [0, 0, -1], "fov_y": 60},
    "environment": )" +
         environment + R"(,
    "objects": [{"primitive": "sphere", "radius": 0.1, "transform": {"translate": [0, 0, 50]}}]})";
}

fs::path environment_dir() {
  fs::path d = test::output_dir() / "environment";
  fs::create_directories(d);
  return d;
}

}  // namespace

TEST(Environment, AMirrorLikeMetalShowsTheMapsFeatures) {
  // Roughness 0.05: the reflection of a checkerboard is a checkerboard. At
  // each pixel facing the camera, the rendered value is on the side of
  // mid-grey that the square seen along the mirror direction is.
  constexpr int kSize = 96;
  auto map = map_of(512, 256, checker);
  const LinearImage img = test::render(
      with_map(sphere_scene(R"({"model": "cook-torrance", "base_color": [1, 1, 1], "metallic": 1,
                     "roughness": 0.05})",
                            R"({"color": [1, 1, 1], "visible": false})", "phong", kSize),
               map));
  int agree = 0, total = 0, bright = 0;
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const SpherePoint s = sphere_at(x, y, kSize);
      if (!s.hit || dot(s.n, s.v) < 0.5f) continue;
      const Vec3 r = s.n * (2 * dot(s.n, s.v)) - s.v;
      const bool expect_bright = checker(r).x > 0.5f;
      const bool is_bright = img.at(x, y).x > 0.45f;
      agree += expect_bright == is_bright;
      bright += is_bright;
      ++total;
    }
  write_png(test::output_dir() / "environment_mirror.png", encode(img, Encoding::srgb));
  ASSERT_GT(total, 2000);
  EXPECT_GT(agree, total * 9 / 10) << agree << " of " << total;
  EXPECT_GT(bright, total / 5);
  EXPECT_LT(bright, total * 4 / 5);
}

TEST(Environment, TheBackgroundIsTheEnvironmentSeenThroughTheCamera) {
  auto map = map_of(64, 32, direction_colour);
  // The centre pixel looks down -z: (0.5, 0.5, 0) in the map's colours.
  const LinearImage seen = test::render(with_map(empty_view(R"({"color": [1, 1, 1]})"), map));
  const Rgb centre = seen.at(16, 16);
  EXPECT_NEAR(centre.x, 0.5f, 0.01f);
  EXPECT_NEAR(centre.y, 0.5f, 0.01f);
  EXPECT_NEAR(centre.z, 0.0f, 0.01f);
  // Up the image is up the world, right is +x.
  EXPECT_GT(seen.at(16, 0).y, centre.y + 0.2f);
  EXPECT_GT(seen.at(32, 16).x, centre.x + 0.2f);
  // Turned 90 degrees about +y (counter-clockwise from above), what was at
  // +x is now straight ahead.
  const LinearImage turned =
      test::render(with_map(empty_view(R"({"color": [1, 1, 1], "rotation": 90})"), map));
  EXPECT_NEAR(turned.at(16, 16).x, 1.0f, 0.01f);
  EXPECT_NEAR(turned.at(16, 16).z, 0.5f, 0.01f);
  // Intensity scales it; not visible, the background colour shows.
  const LinearImage doubled =
      test::render(with_map(empty_view(R"({"color": [1, 1, 1], "intensity": 2})"), map));
  EXPECT_NEAR(doubled.at(16, 16).x, 2 * centre.x, 1e-4f);
  const LinearImage hidden =
      test::render(with_map(empty_view(R"({"color": [1, 1, 1], "visible": false})"), map));
  EXPECT_EQ(hidden.at(16, 16), (Rgb{0, 0, 1}));
}

TEST(Environment, IntensityScalesTheLightItGives) {
  for (const char* shading : kShadings) {
    auto render_at = [&](const char* intensity) {
      return test::render(parse_scene(
          sphere_scene(R"({"model": "lambert", "kd": [0.4, 0.4, 0.4]})",
                       std::string(R"({"color": [1, 0.5, 0.25], "visible": false, "intensity": )") +
                           intensity + "}",
                       shading),
          "intensity.json", "."));
    };
    const LinearImage one = render_at("1"), two = render_at("2");
    const Rgb c = one.at(48, 48);
    EXPECT_NEAR(c.x, 0.4f, 1e-3f) << shading;
    EXPECT_NEAR(c.y, 0.2f, 1e-3f) << shading;
    EXPECT_NEAR(two.at(48, 48).z, 2 * c.z, 1e-4f) << shading;
  }
}

TEST(Environment, TheSameImageOnAnyNumberOfThreads) {
  auto map = map_of(128, 64, smooth_sky);
  const Scene scene = with_map(
      sphere_scene(R"({"model": "cook-torrance", "base_color": [0.9, 0.5, 0.3], "roughness": 0.3})",
                   R"({"color": [1, 1, 1]})"),
      map);
  const LinearImage one = test::render(scene, 1), two = test::render(scene, 2);
  ASSERT_EQ(one.pixels.size(), two.pixels.size());
  EXPECT_TRUE(one.pixels == two.pixels);
}

TEST(Environment, AnHdrMapIsReadAsLinearRadiance) {
  // A Radiance file written by stb: 4 x 2 texels, each column its own
  // colour, values above 1 kept.
  const fs::path file = environment_dir() / "columns.hdr";
  float texels[4 * 2 * 3];
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 4; ++x) {
      float* t = &texels[(y * 4 + x) * 3];
      t[0] = 4.0f * float(x == 1);
      t[1] = 0.5f;
      t[2] = 0.25f * float(x);
    }
  ASSERT_NE(stbi_write_hdr(file.c_str(), 4, 2, 3, texels), 0);
  const Scene scene =
      parse_scene(empty_view(R"({"map": "columns.hdr"})"), "hdr.json", environment_dir());
  ASSERT_TRUE(scene.environment && scene.environment->map);
  EXPECT_EQ(scene.environment->map->width, 4);
  EXPECT_NEAR(scene.environment->map->at(1, 0).x, 4.0f, 0.05f);
  EXPECT_NEAR(scene.environment->map->at(3, 1).z, 0.75f, 0.01f);
}

TEST(Environment, TheOcclusionMapDarkensOnlyTheAmbientAndEnvironmentTerms) {
  // A plane facing the camera, its occlusion map black on the left half and
  // white on the right; a light from the camera, I_a and an environment.
  const fs::path map = environment_dir() / "half_occluded.png";
  unsigned char texels[2 * 1 * 3] = {0, 0, 0, 255, 255, 255};
  ASSERT_NE(stbi_write_png(map.c_str(), 2, 1, 3, texels, 6), 0);
  auto render_with = [&](const std::string& occlusion) {
    return test::render(parse_scene(
        R"({"image": {"width": 64, "height": 64, "encoding": "linear"},
          "camera": {"position": [0, 0, 3], "target": [0, 0, 0], "fov_y": 30},
          "ambient": [0.1, 0.1, 0.1],
          "lights": [{"type": "directional", "direction": [0, 0, -1], "intensity": 0.3}],
          "environment": {"color": [0.2, 0.2, 0.2], "visible": false},
          "materials": {"m": {"model": "lambert", "kd": [1, 1, 1], "ka": [1, 1, 1],
                              "texture_filter": "nearest", "texture_wrap": "clamp")" +
            occlusion + R"(}},
          "objects": [{"primitive": "plane", "size": 4, "material": "m",
                       "transform": {"rotate": [90, 0, 0]}}]})",
        "occlusion.json", environment_dir()));
  };
  const LinearImage plain = render_with("");
  const LinearImage full = render_with(R"(, "occlusion_map": "half_occluded.png")");
  const LinearImage half =
      render_with(R"(, "occlusion_map": "half_occluded.png", "occlusion_strength": 0.5)");
  // Unoccluded: light 0.3 + I_a 0.1 + environment 0.2.
  EXPECT_NEAR(plain.at(16, 32).x, 0.6f, 1e-3f);
  EXPECT_NEAR(full.at(48, 32).x, 0.6f, 1e-3f);
  // Occluded: the light alone; at strength 0.5, half the rest.
  EXPECT_NEAR(full.at(16, 32).x, 0.3f, 1e-3f);
  EXPECT_NEAR(half.at(16, 32).x, 0.45f, 1e-3f);
}

TEST(Environment, BadEnvironmentsNameTheirKey) {
  auto message = [](const std::string& environment) {
    try {
      parse_scene(empty_view(environment), "bad.json", environment_dir());
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(R"({"map": "sky.hdr", "color": [1, 1, 1]})").find("environment.color"),
            std::string::npos);
  EXPECT_NE(message(R"({"intensity": 2})").find("\"map\" or \"color\""), std::string::npos);
  const std::string missing = message(R"({"map": "no_such_sky.hdr"})");
  EXPECT_NE(missing.find("environment.map"), std::string::npos) << missing;
  EXPECT_NE(missing.find("no_such_sky.hdr"), std::string::npos) << missing;
  EXPECT_NE(message(R"({"color": [1, 1, 1], "intensity": -1})").find("environment.intensity"),
            std::string::npos);
  EXPECT_NE(message(R"({"color": [1, 1, 1], "brightness": 1})").find("brightness"),
            std::string::npos);
  // A file that is not an image.
  std::ofstream(environment_dir() / "not_an_image.hdr") << "hello";
  EXPECT_NE(message(R"({"map": "not_an_image.hdr"})").find("cannot read environment map"),
            std::string::npos);
}

TEST(Environment, AnExrMapIsReadExactlyAboveOne) {
  // An OpenEXR file as illum writes one: float radiance kept to the bit,
  // a sun of 50 included.
  LinearImage image;
  image.width = 8;
  image.height = 4;
  for (int i = 0; i < 32; ++i) image.pixels.push_back({float(i) * 0.25f, 50, 0.001f * float(i)});
  const std::vector<uint8_t> bytes = exr_bytes(image);
  const fs::path file = environment_dir() / "sky.exr";
  std::ofstream(file, std::ios::binary)
      .write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  const Scene scene =
      parse_scene(empty_view(R"({"map": "sky.exr"})"), "exr.json", environment_dir());
  ASSERT_TRUE(scene.environment && scene.environment->map);
  EXPECT_EQ(scene.environment->map->width, 8);
  EXPECT_TRUE(scene.environment->map->radiance == image.pixels);
}

TEST(Environment, APngChunkLongerThanTheFileIsRefusedBeforeDecoding) {
  // The texture maps' guard (a 34 KiB PNG claiming a 1.5 GB IDAT chunk made
  // stb allocate it) holds for environment maps too.
  const fs::path file = environment_dir() / "long_chunk.png";
  unsigned char texels[16 * 8 * 3] = {};
  ASSERT_NE(stbi_write_png(file.c_str(), 16, 8, 3, texels, 16 * 3), 0);
  std::ifstream in(file, std::ios::binary);
  std::string png((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  in.close();
  const std::size_t idat = png.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  png[idat - 4] = '\x60';  // its length, big-endian: 1610612736 bytes
  png[idat - 3] = png[idat - 2] = png[idat - 1] = '\0';
  std::ofstream(file, std::ios::binary) << png;
  try {
    parse_scene(empty_view(R"({"map": "long_chunk.png"})"), "long.json", environment_dir());
    FAIL() << "loaded";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("environment.map"), std::string::npos) << message;
    EXPECT_NE(message.find("claims 1610612736 bytes"), std::string::npos) << message;
  }
}
