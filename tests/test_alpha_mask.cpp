// alpha_mode "mask" (spec, "Additions: transparency"): a sample whose alpha
// (opacity times the texture's alpha) is below alpha_cutoff is discarded,
// without colour or depth, in the main pass and in the shadow pass. Checked
// against exact rays: the camera's through each pixel, and from the floor
// to the light, meeting the leaf's plane where the map is known.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cmath>
#include <cstdio>

#include "camera_rays.h"
#include "illum/image.h"
#include "render/frame.h"
#include "test_support.h"

using namespace illum;
using test::camera_ray;
using test::Ray;
using test::steady;
namespace fs = std::filesystem;

namespace {

// The leaf's map: 4 x 4 cells, alpha 0.8 where (i + j) is even and 0.3
// where odd (i the column, j the row from the top), white everywhere.
constexpr int kCells = 4;
constexpr unsigned char kSolid = 204, kHole = 77;
float cell_alpha(int i, int j) {
  return float((i + j) % 2 ? kHole : kSolid) / 255;
}

fs::path leaf_folder() {
  fs::path dir = test::output_dir() / "alpha_mask";
  fs::create_directories(dir);
  std::vector<unsigned char> rgba;
  for (int j = 0; j < kCells; ++j)
    for (int i = 0; i < kCells; ++i)
      rgba.insert(rgba.end(), {255, 255, 255, (i + j) % 2 ? kHole : kSolid});
  EXPECT_TRUE(
      stbi_write_png((dir / "leaf.png").c_str(), kCells, kCells, 4, rgba.data(), kCells * 4));
  return dir;
}

// Where a point of a plane primitive of size 2 falls on its map, from its
// local x and z (primitives.cpp: u = x / size + 1/2, v = 1/2 - z / size;
// v = 0 the bottom row of the image): the cell, or -1 off the plane.
int cell_of(float local_x, float local_z) {
  float u = local_x / 2 + 0.5f, v = 0.5f - local_z / 2;
  if (!(u > 0 && u < 1 && v > 0 && v < 1)) return -1;
  int i = int(u * kCells), j = int((1 - v) * kCells);
  return j * kCells + i;
}

// A leaf (a plane of size 2 facing the camera, drawn first) before a red
// wall; both emit their colour and nothing is lit, so every pixel is
// exactly green (the leaf), red (the wall) or blue (the background).
std::string leaf_before_wall(const std::string& leaf, const std::string& image) {
  return R"({"image": {"width": 160, "height": 120, "background": [0, 0, 1])" + image + R"(},
    "camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fov_y": 40, "near": 1, "far": 20},
    "ambient": [0, 0, 0], "lights": [],
    "materials": {
      "leaf": {"model": "lambert", "texture": "leaf.png", "texture_filter": "nearest", "emission": [0, 1, 0])" +
         leaf + R"(},
      "wall": {"model": "lambert", "emission": [1, 0, 0]}},
    "objects": [
      {"primitive": "plane", "size": 2, "material": "leaf", "transform": {"rotate": [90, 0, 0]}},
      {"primitive": "plane", "size": 6, "material": "wall", "transform": {"translate": [0, 0, -1], "rotate": [90, 0, 0]}}]})";
}

struct MaskCase {
  const char* leaf;  // the leaf material's alpha keys
  float opacity, cutoff;
  bool masked;
};

}  // namespace

TEST(AlphaMask, TheWallShowsThroughTheHolesOnly) {
  const fs::path dir = leaf_folder();
  const MaskCase cases[] = {
      {R"(, "alpha_mode": "mask")", 1, 0.5f, true},
      {R"(, "alpha_mode": "mask", "alpha_cutoff": 0.25)", 1, 0.25f, true},
      {R"(, "alpha_mode": "mask", "alpha_cutoff": 0.9)", 1, 0.9f, true},
      {R"(, "alpha_mode": "mask", "opacity": 0.7)", 0.7f, 0.5f, true},
      {R"(, "alpha_mode": "mask", "opacity": 0.5)", 0.5f, 0.5f, true},
      {"", 1, 0.5f, false},  // opaque: alpha ignored
  };
  for (const MaskCase& c : cases)
    for (const char* image : {"", R"(, "samples": 4)"}) {
      Scene scene = parse_scene(leaf_before_wall(c.leaf, image), "leaf.json", dir);
      Image8 img = encode(test::render(scene), Encoding::srgb);
      Frame frame = make_frame(scene, img.width, img.height, 1, ShadingModel::phong);
      Mat4 world_from_clip;
      ASSERT_TRUE(invert(frame.raster.clip_from_world, world_from_clip));
      // The leaf's plane is z = 0; rotated 90 degrees about x, its local
      // (x, z) is the world's (x, -y).
      auto leaf_cell = [&](float px, float py) {
        Ray r = camera_ray(frame, world_from_clip, px, py);
        Vec3 p = r.origin + r.dir * (-r.origin.z / r.dir.z);
        return cell_of(p.x, -p.y);
      };
      int kept = 0, holes = 0, wrong = 0;
      for (int y = 0; y < img.height; ++y)
        for (int x = 0; x < img.width; ++x) {
          std::optional<int> cell = steady(x, y, 0.75f, leaf_cell);
          if (!cell || *cell < 0) continue;
          const bool keep =
              !c.masked || !(c.opacity * cell_alpha(*cell % kCells, *cell / kCells) < c.cutoff);
          const uint8_t* p = img.at(x, y);
          const bool green = p[0] == 0 && p[1] == 255 && p[2] == 0;
          const bool red = p[0] == 255 && p[1] == 0 && p[2] == 0;
          kept += keep;
          holes += !keep;
          wrong += keep ? !green : !red;
        }
      EXPECT_GT(kept + holes, 4000) << c.leaf << image;
      EXPECT_EQ(wrong, 0) << c.leaf << image << ": " << kept << " kept, " << holes << " holes";
      write_png(dir / ("leaf_" + std::to_string(kept) + "_" + std::to_string(holes) +
                       (*image ? "_4x" : "") + ".png"),
                img);
    }
}

namespace {

// The leaf held 1 above a white floor, in a directional light along
// (-1, -1, 0): its shadow falls 1 to the -x side of it. No ambient, so a
// floor pixel is dark exactly where the leaf stops the light.
std::string leaf_over_floor(const std::string& alpha_mode) {
  return R"({"image": {"width": 320, "height": 240, "encoding": "linear"},
    "camera": {"position": [0, 6, 5], "target": [-1, 0, 0], "fov_y": 40, "near": 1, "far": 30},
    "ambient": [0, 0, 0],
    "lights": [{"type": "directional", "direction": [-1, -1, 0],
                "shadow": {"resolution": 2048, "filter": "none"}}],
    "materials": {
      "leaf": {"model": "lambert", "kd": [1, 1, 1], "texture": "leaf.png", "texture_filter": "nearest",
               "double_sided": true, "alpha_mode": ")" +
         alpha_mode + R"("},
      "floor": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [
      {"primitive": "plane", "size": 2, "material": "leaf", "transform": {"translate": [0, 1, 0]}},
      {"primitive": "plane", "size": 8, "material": "floor"}]})";
}

struct ShadowCount {
  int compared = 0, shadowed = 0, through_holes = 0, wrong = 0;
};

// Every floor pixel the camera sees past the leaf's square, lit or not as
// the exact ray from it to the light says: stopped where it meets the
// leaf's plane in a solid cell (alpha 0.8 >= 0.5), or `holes_stop` in a
// hole. Pixels whose neighbourhood straddles a cell's edge are left out.
ShadowCount compare_floor(const Scene& scene, const LinearImage& img, bool holes_stop) {
  Frame frame = make_frame(scene, img.width, img.height, 1, ShadingModel::phong);
  Mat4 world_from_clip;
  invert(frame.raster.clip_from_world, world_from_clip);
  // -2: the camera's ray crosses the leaf's square (y = 1) before the
  // floor, or misses the floor (of size 8).
  auto shadow_cell = [&](float px, float py) {
    Ray r = camera_ray(frame, world_from_clip, px, py);
    Vec3 at_leaf = r.origin + r.dir * ((1 - r.origin.y) / r.dir.y);
    if (cell_of(at_leaf.x, at_leaf.z) >= 0) return -2;
    Vec3 floor = r.origin + r.dir * (-r.origin.y / r.dir.y);
    if (!(r.dir.y < 0 && std::abs(floor.x) < 4 && std::abs(floor.z) < 4)) return -2;
    // Toward the light, (1, 1, 0): the leaf's plane 1 above, at x + 1.
    return cell_of(floor.x + 1, floor.z);
  };
  const float lit_value = 1 / std::sqrt(2.0f);  // n.s
  ShadowCount n;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      std::optional<int> cell = steady(x, y, 1.0f, shadow_cell);
      if (!cell || *cell == -2) continue;
      const bool solid = *cell >= 0 && cell_alpha(*cell % kCells, *cell / kCells) >= 0.5f;
      const bool hole = *cell >= 0 && !solid;
      const bool lit = !(solid || (hole && holes_stop));
      const bool rendered_lit = img.at(x, y).x > 0.5f * lit_value;
      ++n.compared;
      n.shadowed += !lit;
      n.through_holes += hole && lit;
      n.wrong += lit != rendered_lit;
    }
  return n;
}

}  // namespace

TEST(AlphaMask, AMaskedLeafCastsALeafShapedShadow) {
  const fs::path dir = leaf_folder();
  Scene masked = parse_scene(leaf_over_floor("mask"), "leaf.json", dir);
  LinearImage img = test::render(masked);
  write_png(dir / "leaf_shadow_mask.png", encode(img, Encoding::srgb));
  ShadowCount n = compare_floor(masked, img, false);
  EXPECT_GT(n.compared, 30000);
  EXPECT_GT(n.shadowed, 1000);
  EXPECT_GT(n.through_holes, 1000);
  EXPECT_EQ(n.wrong, 0) << n.compared << " compared, " << n.shadowed << " shadowed, "
                        << n.through_holes << " lit through the holes";
  std::printf("%d floor pixels compared, %d in the leaf's shadow, %d lit through its holes\n",
              n.compared, n.shadowed, n.through_holes);

  // The same leaf opaque: the holes' light is stopped too, and the check
  // above would fail on it (it tells the two apart).
  Scene opaque = parse_scene(leaf_over_floor("opaque"), "leaf.json", dir);
  LinearImage solid = test::render(opaque);
  write_png(dir / "leaf_shadow_opaque.png", encode(solid, Encoding::srgb));
  EXPECT_EQ(compare_floor(opaque, solid, true).wrong, 0);
  EXPECT_GE(compare_floor(opaque, solid, false).wrong, n.through_holes);
}
