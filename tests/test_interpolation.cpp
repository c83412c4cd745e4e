// Perspective-correct interpolation against the analytic answer: the
// interpolated world position of a sample must be where the sample's view ray
// meets the plane.
#include <gtest/gtest.h>

#include "raster/rasterizer.h"
#include "render/frame.h"
#include "test_support.h"

using namespace illum;

TEST(Interpolation, WorldPositionMatchesRayPlaneIntersection) {
  // A large plane seen at a grazing angle, so that perspective matters.
  Scene scene = test::scene_from(R"({
    "image": {"width": 160, "height": 120},
    "camera": {"position": [0, 1, 4], "target": [0, 0, -2], "fov_y": 60, "near": 0.5, "far": 50},
    "objects": [{"primitive": "plane", "size": 20, "subdivisions": 1,
                 "transform": {"rotate": [5, 10, 0]}}]})");
  Frame frame = make_frame(scene, 160, 120, 1, ShadingModel::phong);
  ThreadPool pool(2);
  std::vector<Draw> draws;
  process_vertices(scene, frame.raster.clip_from_world, &frame, nullptr, pool, draws);
  SetupFrame setup;
  setup_frame(draws, frame.raster, pool, setup);

  Mat4 world_from_clip;
  ASSERT_TRUE(invert(frame.raster.clip_from_world, world_from_clip));
  const Transform& plane_from = scene.instances[0].world_from_object;
  Vec3 plane_point = plane_from.point({0, 0, 0});
  Vec3 plane_normal = plane_from.normal({0, 1, 0});

  auto tile = std::make_unique<TileBuffer>();
  double worst = 0, worst_affine = 0;
  int checked = 0;
  for (int ty = 0; ty < setup.grid.tiles_y; ++ty)
    for (int tx = 0; tx < setup.grid.tiles_x; ++tx) {
      rasterize_tile(setup, tx, ty, *tile);
      for (int y = 0; y < tile->height; ++y)
        for (int x = 0; x < tile->width; ++x) {
          uint32_t local = tile->triangle[y * kTileSize + x];
          if (local == kNoTriangle) continue;
          const SetupTriangle& t = *tile->triangles[local].triangle;
          const TriangleVertices vertices{draws[tile->triangles[local].chunk->draw],
                                          *tile->triangles[local].chunk};
          int sx = tile->x0 + x, sy = tile->y0 + y;
          Weights w = perspective_weights(t, sx, sy);
          Vec3 p{};
          for (int k = 0; k < 3; ++k) p += vertices.surface(t.vertex[k]).world_position * w.b[k];
          // The same weights without the 1/w correction: screen-linear.
          Vec3 affine{};
          for (int k = 0; k < 3; ++k) {
            double e = double(t.edge(k, sample_centre(sx), sample_centre(sy))) / double(t.area());
            affine += vertices.surface(t.vertex[k]).world_position * float(e);
          }
          // The view ray through the sample centre.
          float ndc_x = (sx + 0.5f) / 160 * 2 - 1, ndc_y = 1 - (sy + 0.5f) / 120 * 2;
          Vec4 a = world_from_clip * Vec4{ndc_x, ndc_y, -1, 1};
          Vec4 b = world_from_clip * Vec4{ndc_x, ndc_y, 1, 1};
          Vec3 origin = a.xyz() / a.w, dir = normalize(b.xyz() / b.w - origin);
          float s = dot(plane_point - origin, plane_normal) / dot(dir, plane_normal);
          Vec3 exact = origin + dir * s;
          double scale = std::max(1.0f, s);
          worst = std::max(worst, double(length(p - exact)) / scale);
          worst_affine = std::max(worst_affine, double(length(affine - exact)) / scale);
          ++checked;
        }
    }
  EXPECT_GT(checked, 5000);
  // Vertices snap to 1/256 of a sample: the error is that, projected.
  EXPECT_LT(worst, 2e-3);
  // Affine interpolation would be visibly wrong on this plane.
  EXPECT_GT(worst_affine, 0.1);
}
