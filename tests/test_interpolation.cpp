// Perspective-correct interpolation against the analytic answer: the
// interpolated world position of a sample must be where the sample's view ray
// meets the plane.
#include <gtest/gtest.h>

#include <bit>
#include <random>
#include <vector>

#include "raster/rasterizer.h"
#include "render/frame.h"
#include "shade/weight_lanes.h"
#include "test_support.h"
#include "vertex/transform_lanes.h"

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

// The fragment stage's weights in lanes (src/shade/weight_lanes.h) are the
// scalar perspective_weights(_and_neighbours), bit for bit: on small
// triangles (the lanes), on triangles with an axis-aligned edge (products of
// zero, whose sign the integers do not have) and on triangles across the
// guard band (products beyond 2^52, which take the scalar path).
TEST(Interpolation, WeightLanesAreTheScalarWeightsBitForBit) {
  std::mt19937 rng(17);
  std::vector<SetupTriangle> triangles(192);
  std::vector<Fragment> fragments;
  for (std::size_t n = 0; n < triangles.size(); ++n) {
    SetupTriangle& t = triangles[n];
    const int sx = int(rng() % 7680), sy = int(rng() % 4320);
    // The last few (a batch of their own): across the guard band.
    const bool huge = n >= triangles.size() - 8;
    const int32_t span = huge ? (1 << 28) - 1 : 256 * 6;
    std::uniform_int_distribution<int32_t> offset(-span, span);
    std::uniform_real_distribution<float> inv_w(0.01f, 10.0f);
    for (int k = 0; k < 3; ++k) {
      t.x[k] = huge ? offset(rng) : int32_t(sample_centre(sx)) + offset(rng);
      t.y[k] = huge ? offset(rng) : int32_t(sample_centre(sy)) + offset(rng);
      t.inv_w[k] = inv_w(rng);
    }
    // An edge through sample centres: both products 0 there.
    if (n % 3 == 1) t.x[0] = t.x[1] = int32_t(sample_centre(sx));
    if (n % 5 == 2) t.y[2] = t.y[1];
    for (int s = 0; s < 3; ++s)
      fragments.push_back({int(fragments.size()), sx + s % 2, sy + s / 2, &t, nullptr});
  }
  auto same = [](float a, float b) {
    return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
  };
  int compared = 0;
  // Batches of 64 and of 13 (a tail beyond the lanes of four).
  for (std::size_t begin = 0, batch = 0; begin < fragments.size(); ++batch) {
    const int count =
        int(std::min<std::size_t>(batch % 2 ? 13 : kBatchSize, fragments.size() - begin));
    const Fragment* f = &fragments[begin];
    WeightLanes here, right, down, alone;
    neighbour_weight_lanes(f, count, here, right, down);
    perspective_weight_lanes(f, count, alone);
    for (int i = 0; i < count; ++i) {
      const NeighbourWeights w =
          perspective_weights_and_neighbours(*f[i].triangle, f[i].sx, f[i].sy);
      for (int k = 0; k < 3; ++k) {
        EXPECT_TRUE(same(alone.b[k][i], w.here.b[k])) << begin + std::size_t(i) << " " << k;
        EXPECT_TRUE(same(here.b[k][i], w.here.b[k])) << begin + std::size_t(i) << " " << k;
        EXPECT_TRUE(same(right.b[k][i], w.right.b[k])) << begin + std::size_t(i) << " " << k;
        EXPECT_TRUE(same(down.b[k][i], w.down.b[k])) << begin + std::size_t(i) << " " << k;
      }
      ++compared;
    }
    begin += std::size_t(count);
  }
  EXPECT_EQ(compared, int(fragments.size()));
}

// The surface in lanes is Vec3's interpolation and normalize(), bit for bit,
// including a normal that interpolates to zero.
TEST(Interpolation, SurfaceLanesAreTheScalarSurfaceBitForBit) {
  std::mt19937 rng(18);
  std::uniform_real_distribution<float> value(-100.0f, 100.0f), weight(0.0f, 1.0f);
  std::vector<SurfaceVaryings> vertices(3 * kBatchSize);
  for (SurfaceVaryings& v : vertices) {
    v.world_position = {value(rng), value(rng), value(rng)};
    v.world_normal = {value(rng), value(rng), value(rng)};
  }
  vertices[3].world_normal = vertices[4].world_normal = vertices[5].world_normal = {};
  for (int count : {kBatchSize, 13, 3}) {
    const SurfaceVaryings* corners[3][kBatchSize];
    WeightLanes w;
    for (int i = 0; i < count; ++i)
      for (int k = 0; k < 3; ++k) {
        corners[k][i] = &vertices[std::size_t(3 * i + k)];
        w.b[k][i] = weight(rng);
      }
    const Vec3 eye{value(rng), value(rng), value(rng)};
    VectorLanes position, normal, to_viewer;
    interpolate_surface_lanes(corners, w, count, &eye, position, normal, to_viewer);
    auto same = [](float a, float b) {
      return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
    };
    for (int i = 0; i < count; ++i) {
      auto at = [&](Vec3 SurfaceVaryings::*m) {
        return corners[0][i]->*m * w.b[0][i] + corners[1][i]->*m * w.b[1][i] +
               corners[2][i]->*m * w.b[2][i];
      };
      const Vec3 p = at(&SurfaceVaryings::world_position);
      const Vec3 n = normalize(at(&SurfaceVaryings::world_normal));
      const Vec3 v = normalize(eye - p);
      for (int d = 0; d < 3; ++d) {
        EXPECT_TRUE(same(position[i][d], p[d])) << count << " " << i << " " << d;
        EXPECT_TRUE(same(normal[i][d], n[d])) << count << " " << i << " " << d;
        EXPECT_TRUE(same(to_viewer[i][d], v[d])) << count << " " << i << " " << d;
      }
    }
  }
}

// Vertex processing's transforms in lanes (vertex/transform_lanes.h)
// against Transform::point, Transform::normal and Mat4 * Vec4 one vertex
// at a time, bit for bit: under rotations, a non-uniform scale and a
// perspective, for counts that are not a multiple of any vector's lanes,
// with and without uvs and surface varyings, and for a zero normal.
TEST(Interpolation, VertexTransformLanesAreTheScalarTransformsBitForBit) {
  auto same = [](float a, float b) {
    return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
  };
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f);
  const Transform world(translation({0.5f, -2, 3}) * rotation_y(37) * rotation_x(-21) *
                        scaling({1.5f, 0.25f, 3}));
  const Mat4 clip_from_world =
      perspective(50, 1.5f, 0.1f, 40) * look_at({1, 2, 9}, {0, 0, 0}, {0, 1, 0});
  for (const std::size_t count :
       {std::size_t(1), std::size_t(15), std::size_t(64), std::size_t(67)}) {
    std::vector<Vec3> positions(count), normals(count);
    std::vector<Vec2> uvs(count);
    for (std::size_t i = 0; i < count; ++i) {
      positions[i] = {value(rng), value(rng), value(rng)};
      normals[i] = i == 3 ? Vec3{} : Vec3{value(rng), value(rng), value(rng)};
      uvs[i] = {value(rng), value(rng)};
    }
    for (int variant = 0; variant < 3; ++variant) {
      const bool surface = variant > 0, with_uvs = variant == 2;
      std::vector<Vec4> clip(count);
      std::vector<SurfaceVaryings> out(count);
      transform_vertex_lanes({world.matrix(), world.normal_matrix(), clip_from_world},
                             positions.data(), surface ? normals.data() : nullptr,
                             with_uvs ? uvs.data() : nullptr, count, clip.data(),
                             surface ? out.data() : nullptr);
      int wrong = 0;
      for (std::size_t i = 0; i < count; ++i) {
        const Vec3 p = world.point(positions[i]);
        const Vec4 c = clip_from_world * Vec4{p.x, p.y, p.z, 1};
        for (int d = 0; d < 4; ++d) wrong += !same(clip[i][d], c[d]);
        if (!surface) continue;
        const Vec3 n = world.normal(normals[i]);
        const Vec2 uv = with_uvs ? uvs[i] : Vec2{};
        for (int d = 0; d < 3; ++d)
          wrong += !same(out[i].world_position[d], p[d]) + !same(out[i].world_normal[d], n[d]);
        wrong += !same(out[i].uv.x, uv.x) + !same(out[i].uv.y, uv.y);
      }
      EXPECT_EQ(wrong, 0) << count << " vertices, variant " << variant;
    }
  }
}
