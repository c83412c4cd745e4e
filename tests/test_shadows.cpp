// Shadow buffering against exact shadows (rays traced to the light), and the
// two classic failures of shadow maps: acne on lit surfaces, and shadows
// that float away from their caster's base.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/overloaded.h"
#include "ray_tracer.h"
#include "render/frame.h"
#include "shadow/shadow_map.h"
#include "test_support.h"

using namespace illum;
using test::scene_from;

namespace {

// A ground plane with three casters, lit by `light` alone (no ambient), in
// white Lambert: a pixel is dark exactly where the light does not reach it.
std::string caster_scene(const std::string& light, int width = 320, int height = 240) {
  return R"({"image": {"width": )" + std::to_string(width) + R"(, "height": )" +
         std::to_string(height) + R"(, "encoding": "linear"},
    "camera": {"position": [1, 5, 7], "target": [0, 0, 0], "fov_y": 45, "near": 1, "far": 30},
    "ambient": [0, 0, 0],
    "lights": [)" +
         light + R"(],
    "materials": {"white": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [
      {"primitive": "plane", "size": 8, "material": "white"},
      {"primitive": "sphere", "radius": 0.8, "material": "white", "transform": {"translate": [-1, 1.2, 0]}},
      {"primitive": "cube", "size": 1.1, "material": "white", "transform": {"translate": [1, 0.55, 0.5], "rotate": [0, 30, 0]}},
      {"primitive": "torus", "radius": 0.6, "tube": 0.2, "material": "white", "transform": {"translate": [0, 1.5, -1.2], "rotate": [80, 0, 0]}}]})";
}

struct Agreement {
  int compared = 0, agree = 0, shadowed = 0;
  double fraction() const { return compared ? double(agree) / compared : 0; }
};

// Casts a ray through every pixel centre; where it hits a surface that faces
// the light clearly (so that shading, not shadowing, cannot darken it), the
// exact visibility of the light decides lit or shadowed, and the render must
// say the same.
Agreement compare_with_traced_shadows(const Scene& scene, const LinearImage& img) {
  Frame frame = make_frame(scene, img.width, img.height, 1, ShadingModel::phong);
  Mat4 world_from_clip;
  invert(frame.raster.clip_from_world, world_from_clip);
  test::RayTracer tracer(scene);
  const Light& light = frame.lights[0];
  Agreement a;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      float nx = (x + 0.5f) / img.width * 2 - 1, ny = 1 - (y + 0.5f) / img.height * 2;
      Vec4 p0 = world_from_clip * Vec4{nx, ny, -1, 1}, p1 = world_from_clip * Vec4{nx, ny, 1, 1};
      Vec3 origin = p0.xyz() / p0.w, dir = normalize(p1.xyz() / p1.w - origin);
      test::RayTracer::Hit hit;
      if (!tracer.intersect(origin, dir, 1e30f, &hit)) continue;
      Vec3 n = dot(hit.normal, dir) > 0 ? -hit.normal : hit.normal;
      const Incident in = light.at(hit.point);
      float n_dot_s = dot(n, in.to_light);
      float expected = light.radiance().x * in.falloff * n_dot_s;  // white Lambert, unshadowed
      if (n_dot_s < 0.15f || expected < 0.05f) continue;
      // Where the rays start: a shadow ray stops there.
      const float distance = std::visit(
          Overloaded{[](const ParallelRays&) { return 1e30f; },
                     [&](const ConeOfRays& cone) { return length(cone.apex - hit.point); },
                     [&](const RaysFromPoint& rays) { return length(rays.position - hit.point); }},
          light.shadow_coverage());
      bool lit = !tracer.intersect(hit.point + n * 1e-3f, in.to_light, distance, nullptr);
      bool rendered_lit = img.at(x, y).x > 0.5f * expected;
      ++a.compared;
      a.agree += lit == rendered_lit;
      a.shadowed += !lit;
    }
  return a;
}

// Random depths (every seventh texel uncovered, at 1) and slopes: flat,
// steep, infinite and NaN among them.
void fill_random_texels(ShadowView& view, std::mt19937& random) {
  std::uniform_real_distribution<float> unit(0, 1);
  for (std::size_t t = 0; t < view.depth.size(); ++t) {
    view.depth[t] = t % 7 == 0 ? 1.0f : unit(random);
    const float kind = unit(random);
    view.slope[t] = kind < 0.05f   ? std::numeric_limits<float>::infinity()
                    : kind < 0.08f ? std::numeric_limits<float>::quiet_NaN()
                    : kind < 0.3f  ? 0.0f
                                   : 0.05f * unit(random);
  }
}

}  // namespace

TEST(Shadows, AgreeWithTracedShadowRays) {
  const char* lights[] = {
      R"({"type": "directional", "direction": [-1, -0.8, -0.6], "shadow": {"resolution": 2048, "filter": "none"}})",
      R"({"type": "spot", "position": [2.5, 3, 2], "direction": [-0.6, -1, -0.5], "cutoff": 60, "intensity": 3,
          "shadow": {"resolution": 2048, "filter": "none"}})",
      R"({"type": "point", "position": [0.3, 2.5, 1.2], "intensity": 4, "attenuation": [1, 0, 0.1],
          "shadow": {"resolution": 2048, "filter": "none"}})"};
  for (const char* light : lights) {
    Scene scene = scene_from(caster_scene(light));
    LinearImage img = test::render(scene);
    Agreement a = compare_with_traced_shadows(scene, img);
    EXPECT_GT(a.compared, 20000) << light;
    EXPECT_GE(a.fraction(), 0.995) << light << ": " << a.agree << " of " << a.compared;
    // Measured against the shadows alone, too: they are a tenth of the image.
    EXPECT_GT(a.shadowed, 2000) << light;
    EXPECT_LT(a.compared - a.agree, a.shadowed / 20) << light;
    std::printf("%d of %d pixels agree (%.3f%%), %d in traced shadow\n", a.agree, a.compared,
                100 * a.fraction(), a.shadowed);
    write_png(test::output_dir() / ("shadow_traced_" + std::to_string(a.compared) + ".png"),
              encode(img, Encoding::srgb));
  }
}

TEST(Shadows, WithoutShadowMapsTheComparisonFails) {
  // The same check on a render without shadows: the casters' shadows are
  // missing, so agreement drops well below the bar. (Keeps the test above honest.)
  Scene scene =
      scene_from(caster_scene(R"({"type": "directional", "direction": [-1, -0.8, -0.6]})"));
  Agreement a = compare_with_traced_shadows(scene, test::render(scene));
  EXPECT_LT(a.fraction(), 0.97);
}

TEST(Shadows, NoAcneOnAnUnoccludedPlaneAtAnyIncidence) {
  for (int degrees = 0; degrees <= 80; degrees += 10) {
    float a = radians(float(degrees));
    for (const char* kind : {"directional", "spot"}) {
      char light[512];
      if (std::string(kind) == "directional")
        std::snprintf(light, sizeof light,
                      R"({"type": "directional", "direction": [%f, %f, 0], "shadow": {}})",
                      std::sin(a), -std::cos(a));
      else
        std::snprintf(
            light, sizeof light,
            R"({"type": "spot", "position": [%f, %f, 0], "direction": [%f, %f, 0], "cutoff": 60, "shadow": {}})",
            -6 * std::sin(a), 6 * std::cos(a), std::sin(a), -std::cos(a));
      std::string json = R"({"image": {"width": 200, "height": 150, "encoding": "linear"},
        "camera": {"position": [0, 6, 6], "target": [0, 0, 0]}, "ambient": [0, 0, 0], "lights": [)" +
                         std::string(light) + R"(],
        "objects": [{"primitive": "plane", "size": 6, "subdivisions": 4}]})";
      Scene with = scene_from(json);
      std::string plain = json;
      plain.replace(plain.find(", \"shadow\": {}"), 14, "");
      LinearImage shadowed = test::render(with), reference = test::render(scene_from(plain));
      int plane = 0, dark = 0;
      for (std::size_t i = 0; i < reference.pixels.size(); ++i) {
        if (reference.pixels[i].x <= 0.01f) continue;
        ++plane;
        dark += shadowed.pixels[i].x < reference.pixels[i].x * 0.99f;
      }
      ASSERT_GT(plane, 5000) << kind << " " << degrees;
      EXPECT_LT(double(dark) / plane, 0.001)
          << kind << " at " << degrees << " degrees: " << dark << " of " << plane;
    }
  }
}

TEST(Shadows, NoAcneOnCurvedSurfacesUnderAWideKernel) {
  // Lone convex shapes cannot shadow their own lit side; the outer taps of a
  // wide PCF kernel must not find them in shadow either, across a faceted
  // sphere's edges or a cylinder's rim included.
  for (
      const char* light :
      {R"({"type": "spot", "position": [1.5, 4, 2], "direction": [-0.4, -1, -0.5], "cutoff": 45, "shadow": {"kernel": 5}})",
       R"({"type": "directional", "direction": [-1, -0.5, -0.7], "shadow": {"kernel": 7}})"}) {
    std::string json = R"({"image": {"width": 320, "height": 240, "encoding": "linear"},
      "camera": {"position": [0, 1.5, 3], "target": [0, 0.5, 0]}, "ambient": [0, 0, 0], "lights": [)" +
                       std::string(light) + R"(],
      "objects": [{"primitive": "cylinder", "radius": 0.4, "height": 1.5, "transform": {"translate": [-0.6, 0.75, 0]}},
                  {"primitive": "sphere", "radius": 0.5, "segments": 12, "rings": 8, "transform": {"translate": [0.7, 0.5, 0]}}]})";
    Scene with = scene_from(json);
    std::string plain = json;
    plain.replace(plain.find(", \"shadow\""), std::string(", \"shadow\": {\"kernel\": 5}").size(),
                  "");
    LinearImage shadowed = test::render(with), reference = test::render(scene_from(plain));
    int lit = 0, dark = 0;
    for (std::size_t i = 0; i < reference.pixels.size(); ++i) {
      if (reference.pixels[i].x <= 0.2f) continue;  // well inside the lit side
      ++lit;
      dark += shadowed.pixels[i].x < reference.pixels[i].x * 0.99f;
    }
    ASSERT_GT(lit, 3000) << light;
    EXPECT_LT(double(dark) / lit, 0.001) << light << ": " << dark << " of " << lit;
  }
}

TEST(Shadows, ShadowTouchesTheBaseOfItsCaster) {
  // A red cube on a white floor, lit from -x at 45 degrees: its shadow lies on
  // +x. Seen from above on that side, the floor right of the cube's base must
  // be dark (ambient only) from the first pixel on.
  Scene scene = scene_from(R"({"image": {"width": 400, "height": 400, "encoding": "linear"},
    "camera": {"position": [2.5, 6, 0], "target": [1, 0, 0], "up": [0, 0, -1], "fov_y": 40},
    "ambient": [0.2, 0.2, 0.2],
    "lights": [{"type": "directional", "direction": [1, -1, 0], "shadow": {}}],
    "materials": {"red": {"model": "lambert", "kd": [1, 0, 0]}, "white": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [{"primitive": "plane", "size": 10, "material": "white"},
                {"primitive": "cube", "size": 1, "material": "red", "transform": {"translate": [0, 0.5, 0]}}]})");
  LinearImage img = test::render(scene);
  write_png(test::output_dir() / "shadow_contact.png", encode(img, Encoding::srgb));
  Frame frame = make_frame(scene, 400, 400, 1, ShadingModel::phong);
  for (float z : {-0.3f, 0.0f, 0.3f}) {
    Vec4 c = frame.raster.clip_from_world * Vec4{1, 0, z, 1};
    int row = int((1 - c.y / c.w) / 2 * 400);
    // Walk right from the cube (red: green channel 0) across the floor.
    int x = 0;
    while (x < 400 && !(img.at(x, row).x > 0.1f && img.at(x, row).y == 0)) ++x;
    while (x < 400 && img.at(x, row).y == 0) ++x;
    ASSERT_LT(x, 400) << "no cube in row " << row;
    int gap = 0;
    while (x + gap < 400 && img.at(x + gap, row).y > 0.5f) ++gap;  // lit floor: 0.2 + cos 45
    int shadow = 0;
    while (x + gap + shadow < 400 && std::abs(img.at(x + gap + shadow, row).y - 0.2f) < 0.02f)
      ++shadow;
    EXPECT_LE(gap, 2) << "row " << row;
    EXPECT_GT(shadow, 30) << "row " << row;  // the shadow is about a cube long
  }
}

TEST(Shadows, ShadowedPointsKeepAmbientAndOtherLights) {
  // A floor under a roof, seen from between them; of two lights from above
  // only the first casts shadows.
  Scene scene = scene_from(R"({"image": {"width": 64, "height": 64, "encoding": "linear"},
    "camera": {"position": [0, 0.5, 0], "target": [0, 0, 0], "up": [0, 0, -1]},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [0, -1, 0], "intensity": 0.5, "shadow": {}},
               {"type": "directional", "direction": [0, -1, 0], "intensity": 0.25}],
    "materials": {"floor": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [{"primitive": "plane", "size": 20, "material": "floor"},
                {"primitive": "plane", "size": 20, "transform": {"translate": [0, 1, 0]}}]})");
  for (ShadingModel m : {ShadingModel::flat, ShadingModel::gouraud, ShadingModel::phong}) {
    RenderOptions o;
    o.shading = m;
    LinearImage img = test::render(scene, 2, o);
    // I = 0.1 ambient + 0.25 from the unshadowed light; the shadowed one adds nothing.
    EXPECT_NEAR(img.at(32, 32).x, 0.1f + 0.25f, 1e-4f) << int(m);
  }
}

TEST(Shadows, DepthMapsAreAvailableAsImages) {
  Scene scene = scene_from(caster_scene(
      R"({"type": "point", "position": [0.5, 3, 1], "shadow": {"resolution": 256}})", 64, 48));
  Renderer r(2);
  RenderStats stats;
  r.render(scene, {}, &stats);
  EXPECT_EQ(stats.shadow_views, 6u);  // a cube map
  std::vector<NamedImage> maps = r.shadow_map_images();
  ASSERT_EQ(maps.size(), 6u);
  EXPECT_EQ(maps[3].name, "light0_ny");
  EXPECT_EQ(maps[3].image.width, 256);
  // Looking down from the light, the -y face sees the floor and the casters:
  // not a blank image.
  std::set<uint8_t> levels(maps[3].image.rgb.begin(), maps[3].image.rgb.end());
  EXPECT_GT(levels.size(), 20u);
}

// The shadow pass culls as the main pass does (spec, Conventions; the rule is
// written down in docs/spec-notes.md): a single-sided card casts a shadow
// only with its front toward the light, a double-sided one either way.
TEST(Shadows, OnlyTheSidesAMaterialShowsCastShadows) {
  auto floor_under_card = [](bool front_toward_light, bool double_sided) {
    const std::string card = std::string(R"({"primitive": "plane", "size": 1, "material": "card",
        "transform": {"translate": [0, 1, 0], "rotate": [)") +
                             (front_toward_light ? "0" : "180") + R"(, 0, 0]}})";
    Scene scene =
        scene_from(std::string(R"({"image": {"width": 200, "height": 200, "encoding": "linear"},
      "camera": {"position": [0, 6, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y": 60},
      "ambient": [0, 0, 0],
      "lights": [{"type": "directional", "direction": [1, -1, 0], "shadow": {}}],
      "materials": {"card": {"model": "lambert", "kd": [1, 1, 1], "double_sided": )") +
                   (double_sided ? "true" : "false") + R"(},
                    "floor": {"model": "lambert", "kd": [1, 1, 1]}},
      "objects": [{"primitive": "plane", "size": 6, "material": "floor"}, )" +
                   card + "]}");
    LinearImage img = test::render(scene);
    // The card's shadow falls around (1, 0, 0), beside the card as the
    // camera sees it; (-1.5, 0, 0) is lit floor.
    Frame frame = make_frame(scene, 200, 200, 1, ShadingModel::phong);
    auto at = [&](Vec3 p) {
      Vec4 c = frame.raster.clip_from_world * Vec4{p.x, p.y, p.z, 1};
      return img.at(int((c.x / c.w + 1) / 2 * 200), int((1 - c.y / c.w) / 2 * 200)).x;
    };
    const float lit = at({-1.5f, 0, 0});
    EXPECT_NEAR(lit, std::sqrt(0.5f), 0.01f);
    return at({1, 0, 0}) / lit;
  };
  EXPECT_LT(floor_under_card(true, false), 0.01f);   // front toward the light: a shadow
  EXPECT_GT(floor_under_card(false, false), 0.99f);  // back toward it: culled, no shadow
  EXPECT_LT(floor_under_card(false, true), 0.01f);   // double-sided: a shadow either way
}

// ShadowMap::lit_fraction reads the kernel inside the map without clamps
// (in lanes where it can): the fractions must be the clamped loop's, bit
// for bit, at the edges and inside, with flat, steep, infinite and NaN
// slopes and uncovered texels.
TEST(Shadows, TheKernelInsideTheMapCountsAsTheClampedLoop) {
  const int res = 16;
  ShadowMap map;
  map.resolution = res;
  map.views.resize(1);
  ShadowView& view = map.views[0];
  view.clip_from_world = Mat4::identity();
  view.depth.resize(res * res);
  view.slope.resize(res * res);
  std::mt19937 random(17);
  fill_random_texels(view, random);
  auto clamped = [&](Vec3 p, int radius) {
    // The loop as it was, on the same texel and depth as lit_fraction's.
    const float x = p.x, y = p.y, z = p.z * 0.5f + 0.5f;
    const float u = (x * 0.5f + 0.5f) * float(res), v = (0.5f - y * 0.5f) * float(res);
    const int i = int(u), j = int(v);
    const float receiver = view.slope[std::size_t(j * res + i)];
    int lit = 0;
    for (int dj = -radius; dj <= radius; ++dj)
      for (int di = -radius; di <= radius; ++di) {
        const int ti = std::clamp(i + di, 0, res - 1), tj = std::clamp(j + dj, 0, res - 1);
        const std::size_t texel = std::size_t(tj * res + ti);
        const float reach =
            float(std::abs(di) + std::abs(dj)) * std::max(receiver, view.slope[texel]);
        lit += z <= view.depth[texel] + reach;
      }
    return float(lit) / float((2 * radius + 1) * (2 * radius + 1));
  };
  std::uniform_real_distribution<float> inside(-0.999f, 0.999f);
  for (int kernel : {3, 5}) {
    map.settings.kernel = kernel;
    for (int n = 0; n < 20000; ++n) {
      const Vec3 p{inside(random), inside(random), inside(random)};
      const float got = map.lit_fraction(p, {0, 0, 1});
      const float want = clamped(p, kernel / 2);
      ASSERT_EQ(got, want) << "kernel " << kernel << " at " << p.x << ", " << p.y << ", " << p.z;
    }
  }
}

namespace {

// A map with the given views over random depths and slopes: flat, steep,
// infinite and NaN slopes, and uncovered texels (depth 1).
ShadowMap random_map(const std::vector<Mat4>& projections, bool perspective, int res,
                     std::mt19937& random) {
  std::uniform_real_distribution<float> unit(0, 1);
  ShadowMap map;
  map.resolution = res;
  map.views.resize(projections.size());
  for (std::size_t f = 0; f < projections.size(); ++f) {
    ShadowView& view = map.views[f];
    view.clip_from_world = projections[f];
    view.perspective = perspective;
    view.texel_world_size = 0.01f + 0.1f * unit(random);
    view.depth.resize(std::size_t(res * res));
    view.slope.resize(view.depth.size());
    fill_random_texels(view, random);
  }
  return map;
}

// Points around a map, one per normal: anywhere in a box about the light
// (behind it too), and just inside, on and just outside the edges of its
// views and of their texels, found through each view's inverse (and moved
// back along the normal by the map's normal offset, which brings them
// there again); a few NaN and infinite ones.
std::vector<Vec3> points_about(const ShadowMap& map, const std::vector<Vec3>& normals,
                               std::mt19937& random) {
  const int count = int(normals.size());
  std::uniform_real_distribution<float> wide(-6, 6), unit(0, 1);
  std::uniform_int_distribution<int> texel(0, map.resolution);
  const float inf = std::numeric_limits<float>::infinity();
  std::vector<Vec3> out;
  while (int(out.size()) < count) {
    const float kind = unit(random);
    if (kind < 0.3f) {
      out.push_back(map.light_position + Vec3{wide(random), wide(random), wide(random)});
    } else if (kind < 0.98f) {
      // A texel's edge, nudged by a few ulps either way, at any depth.
      Mat4 world_from_clip;
      const std::size_t f = std::size_t(unit(random) * float(map.views.size())) % map.views.size();
      invert(map.views[f].clip_from_world, world_from_clip);
      auto edge = [&] {
        float s = float(texel(random)) / float(map.resolution) * 2 - 1;
        for (int n = int(unit(random) * 7) - 3; n != 0; n += n > 0 ? -1 : 1)
          s = std::nextafter(s, n > 0 ? inf : -inf);
        return unit(random) < 0.2f ? s * 1.1f : s;
      };
      const float x = edge(), y = edge(), z = unit(random) * 2.2f - 1.1f;
      const Vec4 c = world_from_clip * Vec4{x, y, z, 1};
      const Vec3 q = c.xyz() / c.w;
      const ShadowView& view = map.views[f];
      const float w = (view.clip_from_world * Vec4{q.x, q.y, q.z, 1}).w;
      const float size = view.texel_world_size * (view.perspective ? w : 1.0f);
      out.push_back(q - normals[out.size()] * (map.settings.normal_offset * size));
    } else {
      const float nan = std::numeric_limits<float>::quiet_NaN();
      const float special[] = {nan, inf, -inf, 0.5f};
      out.push_back({special[texel(random) % 4], special[texel(random) % 4], 0.25f});
    }
  }
  return out;
}

}  // namespace

// ShadowMap::lit_fractions projects a batch in lanes: every fraction must be
// lit_fraction's, bit for bit, for each kind of light's map, every filter
// and with a normal offset or without.
TEST(Shadows, ABatchsLookupsAreEachLookupsBitForBit) {
  std::mt19937 random(49);
  const int res = 64;
  const Vec3 light{0.5f, 2, -1};
  std::vector<std::pair<std::string, std::vector<Mat4>>> lights;
  lights.push_back({"directional",
                    {orthographic(-3, 3, -2, 4, 0.5f, 9) * look_at({}, {-1, -1, -1}, {0, 1, 0})}});
  lights.push_back({"spot", {perspective(70, 1, 0.1f, 12) * look_at(light, {0, 0, 0}, {0, 1, 0})}});
  const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const Vec3 ups[6] = {{0, -1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {0, -1, 0}, {0, -1, 0}};
  std::vector<Mat4> cube;
  for (int f = 0; f < 6; ++f)
    cube.push_back(perspective(92, 1, 0.05f, 15) * look_at(light, light + axes[f], ups[f]));
  lights.push_back({"point", cube});
  std::uniform_real_distribution<float> unit(-1, 1);
  for (const auto& [name, projections] : lights) {
    ShadowMap map = random_map(projections, name != "directional", res, random);
    map.light_position = name == "directional" ? Vec3{} : light;
    std::vector<Vec3> normals(4000);
    for (Vec3& n : normals) n = normalize(Vec3{unit(random), unit(random), unit(random)});
    for (auto filter : {ShadowSettings::Filter::none, ShadowSettings::Filter::pcf})
      for (int kernel : {3, 5})
        for (float offset : {0.0f, 1.5f}) {
          map.settings.filter = filter;
          map.settings.kernel = kernel;
          map.settings.normal_offset = offset;
          const std::vector<Vec3> points = points_about(map, normals, random);
          std::vector<float> got(points.size());
          // Batches of every length, across the lanes' chunks of kBatchSize.
          for (std::size_t start = 0, n = 1; start < points.size(); start += n, n = n % 150 + 1) {
            n = std::min(n, points.size() - start);
            for (std::size_t part = start; part < start + n; part += kBatchSize) {
              const int m = int(std::min<std::size_t>(kBatchSize, start + n - part));
              map.lit_fractions(VectorLanes::of(&points[part], m),
                                VectorLanes::of(&normals[part], m), m, &got[part]);
            }
          }
          int lit = 0, shadowed = 0;
          for (std::size_t k = 0; k < points.size(); ++k) {
            const float want = map.lit_fraction(points[k], normals[k]);
            lit += want == 1;
            shadowed += want < 1;
            ASSERT_EQ(std::bit_cast<uint32_t>(got[k]), std::bit_cast<uint32_t>(want))
                << name << ", kernel " << kernel << ", offset " << offset << ", point " << k
                << " at " << points[k].x << ", " << points[k].y << ", " << points[k].z;
          }
          // Both kinds of answer are tried.
          EXPECT_GT(lit, 200) << name;
          EXPECT_GT(shadowed, 200) << name;
        }
  }
}
