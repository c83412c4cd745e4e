// alpha_mode "blend" (spec, "Additions: transparency"): blended surfaces
// composited per sample back to front by their depth there, whatever the
// triangle order, after the opaque ones, over the background where nothing
// is behind; no depth write, no shadow. The colours are checked against
// C = a C_src + (1 - a) C_behind computed here, where exact rays say which
// surface is in front.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <random>

#include "camera_rays.h"
#include "illum/image.h"
#include "raster/rasterizer.h"
#include "render/frame.h"
#include "test_support.h"

using namespace illum;
using test::camera_ray;
using test::Ray;
using test::steady;
namespace fs = std::filesystem;

namespace {

fs::path output_folder() {
  fs::path dir = test::output_dir() / "transparency";
  fs::create_directories(dir);
  return dir;
}

// The spec's compositing step.
Rgb over(Rgb src, float alpha, Rgb behind) {
  return src * alpha + behind * (1 - alpha);
}

bool near(Rgb a, Rgb b, float eps = 1e-5f) {
  return std::abs(a.x - b.x) <= eps && std::abs(a.y - b.y) <= eps && std::abs(a.z - b.z) <= eps;
}

// Emission-only materials and no light: a surface's colour is its emission.
std::string unlit_scene(const std::string& materials, const std::string& objects,
                        const std::string& image = "") {
  return R"({"image": {"width": 160, "height": 120, "background": [0.2, 0.6, 0.2])" + image +
         R"(},
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y": 40, "near": 1, "far": 20},
    "ambient": [0, 0, 0], "lights": [], "materials": {)" +
         materials + R"(}, "objects": [)" + objects + "]}";
}

const Rgb kBackground{0.2f, 0.6f, 0.2f};

// Two panes of size 2 crossing on the y axis: A turned +35 degrees about y
// (in front where x < 0), B turned -35 degrees (in front where x > 0).
constexpr float kTurn = 35;
const Rgb kColorA{0.9f, 0.2f, 0.1f}, kColorB{0.1f, 0.3f, 0.8f};
constexpr float kAlphaA = 0.5f, kAlphaB = 0.7f;

std::string crossing_panes(const std::string& image = "") {
  return unlit_scene(
      R"("a": {"model": "lambert", "kd": [0, 0, 0], "emission": [0.9, 0.2, 0.1], "double_sided": true,
               "alpha_mode": "blend", "opacity": 0.5},
         "b": {"model": "lambert", "kd": [0, 0, 0], "emission": [0.1, 0.3, 0.8], "double_sided": true,
               "alpha_mode": "blend", "opacity": 0.7})",
      R"({"primitive": "plane", "size": 2, "material": "a", "transform": {"rotate": [90, 35, 0]}},
         {"primitive": "plane", "size": 2, "material": "b", "transform": {"rotate": [90, -35, 0]}})",
      image);
}

// Which panes the ray meets, and which is nearer: 0 neither, 1 A alone,
// 2 B alone, 3 A before B, 4 B before A.
int panes_met(const Ray& r) {
  auto hit = [&](float degrees) -> std::optional<float> {
    const float t = degrees * 3.14159265f / 180;
    const Vec3 n{std::sin(t), 0, std::cos(t)}, across{std::cos(t), 0, -std::sin(t)};
    const float d = dot(r.dir, n);
    if (std::abs(d) < 1e-6f) return std::nullopt;
    const float along = -dot(r.origin, n) / d;
    const Vec3 p = r.origin + r.dir * along;
    if (std::abs(dot(p, across)) >= 1 || std::abs(p.y) >= 1) return std::nullopt;
    return along;
  };
  const std::optional<float> a = hit(kTurn), b = hit(-kTurn);
  if (a && b) return *a < *b ? 3 : 4;
  return a ? 1 : (b ? 2 : 0);
}

Rgb expected_panes(int met) {
  switch (met) {
    case 1:
      return over(kColorA, kAlphaA, kBackground);
    case 2:
      return over(kColorB, kAlphaB, kBackground);
    case 3:
      return over(kColorA, kAlphaA, over(kColorB, kAlphaB, kBackground));
    case 4:
      return over(kColorB, kAlphaB, over(kColorA, kAlphaA, kBackground));
    default:
      return kBackground;
  }
}

}  // namespace

TEST(Transparency, IntersectingPanesCompositeInDepthOrderOnEachSide) {
  for (const char* image : {"", R"(, "samples": 4)"}) {
    Scene scene = test::scene_from(crossing_panes(image));
    RenderStats stats;
    Renderer renderer(2);
    LinearImage img = renderer.render(scene, {}, &stats);
    write_png(output_folder() / (std::string("crossing_panes") + (*image ? "_4x" : "") + ".png"),
              encode(img, Encoding::srgb));
    Frame frame = make_frame(scene, img.width, img.height, 1, ShadingModel::phong);
    Mat4 world_from_clip;
    ASSERT_TRUE(invert(frame.raster.clip_from_world, world_from_clip));
    int counts[5] = {}, wrong = 0, unsteady = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        std::optional<int> met = steady(x, y, 0.75f, [&](float px, float py) {
          return panes_met(camera_ray(frame, world_from_clip, px, py));
        });
        if (!met) {
          ++unsteady;
          continue;
        }
        ++counts[*met];
        const Rgb got = img.pixels[std::size_t(y) * std::size_t(img.width) + std::size_t(x)];
        if (!near(got, expected_panes(*met))) {
          if (wrong++ < 5)
            ADD_FAILURE() << image << " pixel " << x << "," << y << " case " << *met << ": "
                          << got.x << " " << got.y << " " << got.z;
        }
      }
    // Each side of the intersection line seen, each pane alone, and the background.
    for (int c = 0; c < 5; ++c) EXPECT_GT(counts[c], 300) << image << " case " << c;
    EXPECT_GT(unsteady, 100) << image;  // the edges and the crossing line
    EXPECT_EQ(wrong, 0) << image;
    // Every covered sample's fragments, two where the panes overlap.
    const std::size_t k2 = *image ? 4 : 1;
    EXPECT_GE(stats.blended_fragments,
              k2 * std::size_t(counts[1] + counts[2] + 2 * counts[3] + 2 * counts[4]));
    EXPECT_EQ(stats.blended_fragments_dropped, 0u);
  }
}

TEST(Transparency, TheOrderOfTheBlendedPanesInTheFileDoesNotMatter) {
  // The same two panes, B first in the file: the same bytes.
  std::string swapped = crossing_panes();
  const std::string a =
      R"({"primitive": "plane", "size": 2, "material": "a", "transform": {"rotate": [90, 35, 0]}},)";
  const std::size_t at = swapped.find(a);
  ASSERT_NE(at, std::string::npos);
  swapped.erase(at, a.size());
  swapped.insert(swapped.rfind(']'), std::string(",").append(a, 0, a.size() - 1));
  Scene first = test::scene_from(crossing_panes()), second = test::scene_from(swapped);
  ASSERT_EQ(second.instances.size(), 2u);
  ASSERT_NE(first.instances[0].material, second.instances[0].material);
  EXPECT_EQ(encode(test::render(first), Encoding::srgb).rgb,
            encode(test::render(second), Encoding::srgb).rgb);
}

namespace {

// A tangle of 160 large random triangles in one blended mesh, each with its
// own three vertices and face normal, lit by two lights before an opaque
// lit wall: up to dozens of layers at a sample, in every orientation.
Scene tangle_scene(const std::string& options = "") {
  Scene scene = test::scene_from(R"({"image": {"width": 128, "height": 96)" + options + R"(},
    "camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fov_y": 45, "near": 1, "far": 20},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "directional", "direction": [-1, -1, -1]},
               {"type": "point", "position": [2, 1, 3], "color": [1, 0.8, 0.6]}],
    "materials": {
      "glass": {"model": "blinn-phong", "kd": [0.2, 0.5, 0.9], "ks": [0.6, 0.6, 0.6], "shininess": 30,
                "double_sided": true, "alpha_mode": "blend", "opacity": 0.3},
      "wall": {"model": "lambert", "kd": [0.9, 0.7, 0.3]}},
    "objects": [
      {"primitive": "plane", "size": 2, "material": "glass"},
      {"primitive": "plane", "size": 5, "material": "wall", "transform": {"translate": [0.6, 0, -1.6], "rotate": [90, 0, 0]}}]})");
  std::mt19937 rng(19);
  std::uniform_real_distribution<float> coord(-1.4f, 1.4f);
  auto mesh = std::make_shared<Mesh>();
  for (uint32_t t = 0; t < 160; ++t) {
    Vec3 p[3];
    for (Vec3& v : p) v = {coord(rng), coord(rng), coord(rng) * 0.8f};
    Vec3 n = normalize(cross(p[1] - p[0], p[2] - p[0]));
    for (int k = 0; k < 3; ++k) {
      mesh->positions.push_back(p[k]);
      mesh->normals.push_back(n);
      mesh->uvs.push_back({0, 0});
      mesh->indices.push_back(3 * t + uint32_t(k));
    }
  }
  scene.instances[0].mesh = mesh;
  return scene;
}

// The scene with the blended mesh's triangles in another order (each
// triangle's own vertex order kept).
Scene shuffled(const Scene& scene, unsigned seed) {
  Scene out = scene;
  auto mesh = std::make_shared<Mesh>(*scene.instances[0].mesh);
  std::vector<std::array<uint32_t, 3>> triangles(mesh->triangle_count());
  for (std::size_t t = 0; t < triangles.size(); ++t)
    triangles[t] = {mesh->indices[3 * t], mesh->indices[3 * t + 1], mesh->indices[3 * t + 2]};
  std::mt19937 rng(seed);
  std::shuffle(triangles.begin(), triangles.end(), rng);
  for (std::size_t t = 0; t < triangles.size(); ++t)
    std::copy(triangles[t].begin(), triangles[t].end(), &mesh->indices[3 * t]);
  out.instances[0].mesh = mesh;
  return out;
}

}  // namespace

TEST(Transparency, AnyTriangleOrderGivesTheSameBytes) {
  for (const char* options : {"", R"(, "samples": 4)"})
    for (ShadingModel shading : {ShadingModel::phong, ShadingModel::gouraud, ShadingModel::flat}) {
      Scene scene = tangle_scene(options);
      RenderOptions render_options;
      render_options.shading = shading;
      RenderStats stats;
      Renderer renderer(2);
      const Image8 reference =
          encode(renderer.render(scene, render_options, &stats), Encoding::srgb);
      if (shading == ShadingModel::phong)
        write_png(output_folder() / (std::string("tangle") + (*options ? "_4x" : "") + ".png"),
                  reference);
      // Deep enough that the layer budget is reached: the kept layers are
      // the nearest ones whatever the order.
      EXPECT_GT(stats.blended_fragments_dropped, 100u);
      EXPECT_GT(stats.blended_fragments, 10000u);
      for (unsigned seed : {1u, 2u, 3u, 4u}) {
        Scene other = shuffled(scene, seed);
        ASSERT_NE(other.instances[0].mesh->indices, scene.instances[0].mesh->indices);
        EXPECT_EQ(encode(renderer.render(other, render_options), Encoding::srgb).rgb, reference.rgb)
            << options << " shading " << int(shading) << " seed " << seed;
      }
      // The tangle is seen: opaque, it is another picture.
      scene.materials[scene.instances[0].material].alpha_mode = AlphaMode::opaque;
      EXPECT_NE(encode(renderer.render(scene, render_options), Encoding::srgb).rgb, reference.rgb);
    }
}

TEST(Transparency, TheImageIsTheSameAtOneAndTwoThreads) {
  for (const char* options : {"", R"(, "samples": 4)"}) {
    Scene scene = tangle_scene(options);
    const LinearImage one = test::render(scene, 1), two = test::render(scene, 2),
                      three = test::render(scene, 3);
    EXPECT_EQ(one.pixels.size(), two.pixels.size());
    EXPECT_TRUE(std::equal(one.pixels.begin(), one.pixels.end(), two.pixels.begin(),
                           [](Rgb a, Rgb b) { return a.x == b.x && a.y == b.y && a.z == b.z; }));
    EXPECT_TRUE(std::equal(one.pixels.begin(), one.pixels.end(), three.pixels.begin(),
                           [](Rgb a, Rgb b) { return a.x == b.x && a.y == b.y && a.z == b.z; }));
  }
}

TEST(Transparency, ABlendedSurfaceBehindAnOpaqueOneIsHidden) {
  // A red wall of size 2 at z = 1 covering the left half; the blended pane
  // behind it at z = 0. Where the wall is, the image is the wall's exactly.
  const std::string materials =
      R"("wall": {"model": "lambert", "kd": [0, 0, 0], "emission": [1, 0, 0]},
         "pane": {"model": "lambert", "kd": [0, 0, 0], "emission": [0.1, 0.3, 0.9], "alpha_mode": "blend", "opacity": 0.6})";
  const std::string wall =
      R"({"primitive": "plane", "size": 2, "material": "wall", "transform": {"translate": [-1, 0, 1], "rotate": [90, 0, 0]}})";
  const std::string pane =
      R"({"primitive": "plane", "size": 2, "material": "pane", "transform": {"rotate": [90, 0, 0]}})";
  // The pane drawn first and last: it writes no depth, so either way.
  for (const std::string& objects : {pane + "," + wall, wall + "," + pane}) {
    LinearImage with = test::render(test::scene_from(unlit_scene(materials, objects)));
    LinearImage without = test::render(test::scene_from(unlit_scene(materials, wall)));
    write_png(output_folder() / "behind_wall.png", encode(with, Encoding::srgb));
    const Rgb red{1, 0, 0}, composited = over({0.1f, 0.3f, 0.9f}, 0.6f, kBackground);
    int hidden = 0, seen = 0, wrong = 0;
    for (std::size_t i = 0; i < with.pixels.size(); ++i) {
      if (near(without.pixels[i], red, 0)) {
        ++hidden;
        wrong += !near(with.pixels[i], red, 0);
      } else if (near(with.pixels[i], composited)) {
        ++seen;
      } else {
        wrong += !near(with.pixels[i], kBackground, 0);
      }
    }
    EXPECT_GT(hidden, 2000);
    EXPECT_GT(seen, 1000);  // the pane itself, right of the wall, over the background
    EXPECT_EQ(wrong, 0);
  }
}

namespace {

// A white floor in a directional light along (-1, -1, 0), a pane held 1
// above it (its shadow would fall 1 to the -x side), no ambient: a floor
// pixel is lit at n.s = 1/sqrt(2) unless something stops the light.
std::string pane_over_floor(const std::string& alpha_mode) {
  return R"({"image": {"width": 320, "height": 240},
    "camera": {"position": [0, 6, 5], "target": [-1, 0, 0], "fov_y": 40, "near": 1, "far": 30},
    "ambient": [0, 0, 0],
    "lights": [{"type": "directional", "direction": [-1, -1, 0],
                "shadow": {"resolution": 2048, "filter": "none"}}],
    "materials": {
      "pane": {"model": "lambert", "kd": [0.2, 0.4, 1], "double_sided": true, "opacity": 0.5,
               "alpha_mode": ")" +
         alpha_mode + R"("},
      "floor": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [
      {"primitive": "plane", "size": 2, "material": "pane", "transform": {"translate": [0, 1, 0]}},
      {"primitive": "plane", "size": 8, "material": "floor"}]})";
}

struct FloorCount {
  int under_shadow = 0, lit = 0, dark = 0, other = 0;
};

// The floor pixels the camera sees without looking through the pane, in
// the square where the pane's shadow would fall ([-2, 0] x [-1, 1]).
FloorCount count_floor(const Scene& scene, const LinearImage& img) {
  Frame frame = make_frame(scene, img.width, img.height, 1, ShadingModel::phong);
  Mat4 world_from_clip;
  invert(frame.raster.clip_from_world, world_from_clip);
  // 1: in the would-be shadow, 0: elsewhere on the floor, -1: through the
  // pane or off the floor.
  auto where = [&](float px, float py) {
    Ray r = camera_ray(frame, world_from_clip, px, py);
    Vec3 at_pane = r.origin + r.dir * ((1 - r.origin.y) / r.dir.y);
    if (std::abs(at_pane.x) < 1 && std::abs(at_pane.z) < 1) return -1;
    Vec3 floor = r.origin + r.dir * (-r.origin.y / r.dir.y);
    if (!(r.dir.y < 0 && std::abs(floor.x) < 4 && std::abs(floor.z) < 4)) return -1;
    return floor.x > -2 && floor.x < 0 && std::abs(floor.z) < 1 ? 1 : 0;
  };
  const float lit_value = 1 / std::sqrt(2.0f);
  FloorCount n;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::optional<int> at = steady(x, y, 1.0f, where);
      if (!at || *at != 1) continue;
      ++n.under_shadow;
      const Rgb c = img.pixels[std::size_t(y) * std::size_t(img.width) + std::size_t(x)];
      if (near(c, {lit_value, lit_value, lit_value}, 1e-4f))
        ++n.lit;
      else if (near(c, {0, 0, 0}, 0))
        ++n.dark;
      else
        ++n.other;
    }
  return n;
}

}  // namespace

TEST(Transparency, ABlendedSurfaceCastsNoShadow) {
  Scene blended = test::scene_from(pane_over_floor("blend"));
  LinearImage img = test::render(blended);
  write_png(output_folder() / "pane_shadow_blend.png", encode(img, Encoding::srgb));
  FloorCount n = count_floor(blended, img);
  EXPECT_GT(n.under_shadow, 3000);
  EXPECT_EQ(n.lit, n.under_shadow) << n.dark << " dark, " << n.other << " other";
  // The same pane opaque shadows that square: the check above tells them apart.
  Scene opaque = test::scene_from(pane_over_floor("opaque"));
  LinearImage solid = test::render(opaque);
  write_png(output_folder() / "pane_shadow_opaque.png", encode(solid, Encoding::srgb));
  FloorCount m = count_floor(opaque, solid);
  EXPECT_EQ(m.under_shadow, n.under_shadow);
  EXPECT_EQ(m.dark, m.under_shadow);
}

namespace {

// `panes` stacked panes of size 2 facing the camera, pane i at z = -0.05 i
// with emission (i / panes, 1 - i / panes, 0.5) and alpha 0.5, before an
// opaque grey wall at z = -3, drawn farthest first or nearest first.
std::string stacked_panes(int panes, bool farthest_first, const std::string& image = "") {
  std::string materials =
      R"("wall": {"model": "lambert", "kd": [0, 0, 0], "emission": [0.5, 0.5, 0.5]})";
  std::string objects =
      R"({"primitive": "plane", "size": 8, "material": "wall", "transform": {"translate": [0, 0, -3], "rotate": [90, 0, 0]}})";
  for (int k = 0; k < panes; ++k) {
    const int i = farthest_first ? panes - 1 - k : k;
    const std::string name = std::string("p").append(std::to_string(i));
    const float f = float(i) / float(panes);
    materials.append(",\"").append(name).append(
        R"(": {"model": "lambert", "kd": [0, 0, 0], "alpha_mode": "blend", "opacity": 0.5, "emission": [)");
    materials.append(std::to_string(f)).append(",").append(std::to_string(1 - f)).append(",0.5]}");
    objects.append(R"(, {"primitive": "plane", "size": 2, "material": ")").append(name);
    objects.append(R"(", "transform": {"translate": [0, 0, )").append(std::to_string(-0.05 * i));
    objects.append(R"(], "rotate": [90, 0, 0]}})");
  }
  return unlit_scene(materials, objects, image);
}

// The middle pixel as the documented fallback gives it: the nearest
// kMaxLayers panes composited over the wall, the farther ones dropped.
Rgb expected_stack(int panes) {
  Rgb c{0.5f, 0.5f, 0.5f};
  const int kept = std::min(panes, kMaxLayers);
  for (int i = kept - 1; i >= 0; --i) {
    const float f = float(std::stof(std::to_string(float(i) / float(panes))));
    c = over({f, 1 - f, 0.5f}, 0.5f, c);
  }
  return c;
}

}  // namespace

TEST(Transparency, BeyondTheLayerBudgetTheNearestLayersAreKept) {
  for (const char* image : {"", R"(, "samples": 4)"})
    for (int panes : {kMaxLayers - 1, kMaxLayers, 40})
      for (bool farthest_first : {true, false}) {
        Scene scene = test::scene_from(stacked_panes(panes, farthest_first, image));
        RenderStats stats;
        Renderer renderer(2);
        LinearImage img = renderer.render(scene, {}, &stats);
        if (panes == 40 && farthest_first && !*image)
          write_png(output_folder() / "stack_40.png", encode(img, Encoding::srgb));
        // The square every pane covers: the middle of the image.
        const Rgb expected = expected_stack(panes);
        int wrong = 0;
        for (int y = img.height / 2 - 20; y < img.height / 2 + 20; ++y)
          for (int x = img.width / 2 - 20; x < img.width / 2 + 20; ++x)
            wrong += !near(img.pixels[std::size_t(y) * std::size_t(img.width) + std::size_t(x)],
                           expected, 1e-5f);
        EXPECT_EQ(wrong, 0) << panes << " panes " << image;
        // Within the budget nothing is dropped; beyond it, at least the
        // middle square's samples each drop 40 - kMaxLayers, and no sample
        // keeps more than kMaxLayers.
        const std::size_t samples = std::size_t(img.width * img.height) * (*image ? 4 : 1);
        const std::size_t middle = 40 * 40 * (*image ? 4 : 1);
        EXPECT_GE(stats.blended_fragments, middle * std::size_t(std::min(panes, kMaxLayers)));
        EXPECT_LE(stats.blended_fragments, samples * kMaxLayers);
        if (panes <= kMaxLayers)
          EXPECT_EQ(stats.blended_fragments_dropped, 0u);
        else
          EXPECT_GE(stats.blended_fragments_dropped, middle * std::size_t(panes - kMaxLayers));
      }
}

TEST(Transparency, AnOpaqueSceneHasNoBlendedFragments) {
  Scene scene = test::scene_from(stacked_panes(3, false));
  for (Material& m : scene.materials) m.alpha_mode = AlphaMode::opaque;
  RenderStats stats;
  Renderer renderer(1);
  renderer.render(scene, {}, &stats);
  EXPECT_EQ(stats.blended_fragments, 0u);
  EXPECT_GT(stats.samples_shaded, 0u);
}

TEST(Transparency, TheOpacityMapGivesEachTexelItsAlpha) {
  // A 2 x 1 map, alpha 0.8 on the left half and 0.2 on the right, on a
  // green pane before a red wall: each half composites with its alpha.
  const fs::path dir = output_folder();
  const unsigned char rgba[8] = {255, 255, 255, 204, 255, 255, 255, 51};
  ASSERT_TRUE(stbi_write_png((dir / "halves.png").c_str(), 2, 1, 4, rgba, 8));
  Scene scene = parse_scene(
      unlit_scene(
          R"("pane": {"model": "lambert", "kd": [0, 0, 0], "emission": [0, 1, 0], "texture": "halves.png",
                       "texture_filter": "nearest", "alpha_mode": "blend"},
                 "wall": {"model": "lambert", "kd": [0, 0, 0], "emission": [1, 0, 0]})",
          R"({"primitive": "plane", "size": 2, "material": "pane", "transform": {"rotate": [90, 0, 0]}},
         {"primitive": "plane", "size": 8, "material": "wall", "transform": {"translate": [0, 0, -1], "rotate": [90, 0, 0]}})"),
      "halves.json", dir);
  LinearImage img = test::render(scene);
  write_png(dir / "halves_blend.png", encode(img, Encoding::srgb));
  const Rgb green{0, 1, 0}, red{1, 0, 0};
  auto at = [&](int x, int y) {
    return img.pixels[std::size_t(y) * std::size_t(img.width) + std::size_t(x)];
  };
  // The pane covers the middle of the image, +-0.73 of its height.
  int left = 0, right = 0;
  for (int y = 40; y < 80; ++y)
    for (int x = 40; x < 120; ++x) {
      if (x > 75 && x < 85) continue;  // the seam between the texels
      const bool is_left = x < 80;
      const Rgb want = over(green, is_left ? 204.0f / 255 : 51.0f / 255, red);
      (is_left ? left : right) += near(at(x, y), want, 1e-5f);
    }
  EXPECT_EQ(left, 40 * 36);
  EXPECT_EQ(right, 40 * 35);
}
