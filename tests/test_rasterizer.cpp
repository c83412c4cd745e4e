// The rasterizer's walks (32-bit lanes for small triangles, AVX-512 blocks
// of them where the processor has it, row spans for large ones, four depths
// at a time) against the definitions they compute: coverage is
// SetupTriangle::covers at every sample centre, and depth the plane through
// the snapped vertices.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "raster/rasterizer.h"

using namespace illum;

namespace {

constexpr Viewport kViewport{4 * kTileSize + 17, 3 * kTileSize + 5};  // partial tiles at the edges
const uint32_t kRefs[3] = {0, 1, 2};

// A triangle with its centre in the viewport and each vertex up to `size`
// samples from it, in clip space (w = 1, so depth is affine on screen).
bool random_triangle(std::mt19937& rng, double size, SetupTriangle& t) {
  std::uniform_real_distribution<double> unit(0, 1), offset(-size, size), depth(-0.99, 0.99);
  const double cx = unit(rng) * kViewport.width, cy = unit(rng) * kViewport.height;
  Vec4 clip[3];
  for (Vec4& p : clip) {
    const double x = cx + offset(rng), y = cy + offset(rng);
    p = {float(x / kViewport.width * 2 - 1), float(1 - y / kViewport.height * 2), float(depth(rng)),
         1};
  }
  return setup_triangle(clip, kRefs, /*double_sided=*/true, kViewport, t);
}

// The depth of the plane through t's snapped vertices at sample (x, y), from
// the barycentric weights (edge functions over the area) in double.
double plane_depth(const SetupTriangle& t, int x, int y) {
  const int64_t px = sample_centre(x), py = sample_centre(y);
  double z = 0;
  for (int i = 0; i < 3; ++i) z += double(t.edge(i, px, py)) / double(t.area()) * t.z[i];
  return std::clamp(z, 0.0, 1.0);
}

struct WalkCheck {
  int covered = 0, tiles = 0;
};

// Every walk this processor runs: the baseline's, and AVX-512's where it has it.
std::vector<RasterLanes> every_lanes() {
  std::vector<RasterLanes> lanes = {RasterLanes::baseline};
  if (best_raster_lanes() != RasterLanes::baseline) lanes.push_back(best_raster_lanes());
  return lanes;
}

// Rasterizes t into every tile of the viewport and checks every sample.
void expect_exact_walk(const SetupTriangle& t, RasterLanes lanes, TileBuffer& tile,
                       WalkCheck& check) {
  const TileGrid grid = TileGrid::covering(kViewport);
  for (int ty = 0; ty < grid.tiles_y; ++ty)
    for (int tx = 0; tx < grid.tiles_x; ++tx) {
      tile.reset(tx, ty, kViewport);
      rasterize(t, 7, tile, 0, 0, /*record_slope=*/true, lanes);
      ++check.tiles;
      for (int y = 0; y < tile.height; ++y)
        for (int x = 0; x < tile.width; ++x) {
          const int i = y * kTileSize + x, sx = tile.x0 + x, sy = tile.y0 + y;
          const bool covers = t.covers(sample_centre(sx), sample_centre(sy));
          ASSERT_EQ(tile.triangle[i] == 7, covers) << "sample " << sx << "," << sy;
          if (!covers) {
            ASSERT_EQ(tile.depth[i], 1.0f);
            continue;
          }
          ++check.covered;
          ASSERT_NEAR(tile.depth[i], plane_depth(t, sx, sy), 2e-6) << "sample " << sx << "," << sy;
        }
    }
}

}  // namespace

TEST(Rasterizer, CoversExactlyTheSamplesOfTrianglesOfEverySize) {
  std::mt19937 rng(17);
  auto tile = std::make_unique<TileBuffer>();
  // Smaller than a sample, a few samples, up to a tile (the lanes' walk),
  // and larger than the viewport (the spans, vertices far outside).
  for (double size : {0.7, 3.0, 20.0, 60.0, 200.0, 2000.0}) {
    WalkCheck check;
    for (int n = 0; n < 150; ++n) {
      SetupTriangle t;
      if (!random_triangle(rng, size, t)) continue;
      for (RasterLanes lanes : every_lanes()) {
        SCOPED_TRACE(lanes == RasterLanes::baseline ? "baseline" : "avx512");
        expect_exact_walk(t, lanes, *tile, check);
        if (HasFatalFailure()) return;
      }
    }
    EXPECT_GT(check.covered, size < 1 ? 5 : size < 10 ? 200 : 1000) << "size " << size;
  }
}

TEST(Rasterizer, TheNearerOfTwoTrianglesWinsAndATieGoesToTheFirstDrawn) {
  auto tile = std::make_unique<TileBuffer>();
  // A large triangle and a small one over the same samples, in both orders
  // and at equal depth: each path's depth test decides.
  const Vec4 large[3] = {{-3, -3, 0.2f, 1}, {3, -3, 0.2f, 1}, {0, 3, 0.2f, 1}};
  const Vec4 small[3] = {{-0.1f, -0.1f, 0.0f, 1}, {0.1f, -0.1f, 0.0f, 1}, {0, 0.1f, 0.0f, 1}};
  const Vec4 small_far[3] = {{-0.1f, -0.1f, 0.4f, 1}, {0.1f, -0.1f, 0.4f, 1}, {0, 0.1f, 0.4f, 1}};
  const Vec4 small_tie[3] = {{-0.1f, -0.1f, 0.2f, 1}, {0.1f, -0.1f, 0.2f, 1}, {0, 0.1f, 0.2f, 1}};
  SetupTriangle l, s, f, e;
  ASSERT_TRUE(setup_triangle(large, kRefs, true, kViewport, l));
  ASSERT_TRUE(setup_triangle(small, kRefs, true, kViewport, s));
  ASSERT_TRUE(setup_triangle(small_far, kRefs, true, kViewport, f));
  ASSERT_TRUE(setup_triangle(small_tie, kRefs, true, kViewport, e));
  const int cx = kViewport.width / 2, cy = kViewport.height / 2;
  tile->reset(cx / kTileSize, cy / kTileSize, kViewport);
  const int centre = (cy - tile->y0) * kTileSize + (cx - tile->x0);
  for (RasterLanes lanes : every_lanes()) {
    auto draw = [&](const SetupTriangle& first, const SetupTriangle& second) {
      tile->reset(cx / kTileSize, cy / kTileSize, kViewport);
      rasterize(first, 1, *tile, 0, 0, false, lanes);
      rasterize(second, 2, *tile, 0, 0, false, lanes);
      return tile->triangle[centre];
    };
    EXPECT_EQ(draw(l, s), 2u);  // the small one is nearer
    EXPECT_EQ(draw(s, l), 1u);
    EXPECT_EQ(draw(l, f), 1u);  // the small one is farther
    EXPECT_EQ(draw(f, l), 2u);
    EXPECT_EQ(draw(l, e), 1u);  // a tie: the first drawn keeps the sample
    EXPECT_EQ(draw(e, l), 1u);
  }
}

TEST(Rasterizer, RecordsTheSlopeAndAddsThePolygonOffsetOnEveryPath) {
  auto tile = std::make_unique<TileBuffer>();
  // A tilted large triangle (spans) and a small one (lanes) in one tile.
  const Vec4 large[3] = {{-3, -3, -0.5f, 1}, {3, -3, 0.5f, 1}, {0, 3, 0.0f, 1}};
  const Vec4 small[3] = {{0.3f, 0.3f, -0.9f, 1}, {0.35f, 0.3f, -0.8f, 1}, {0.3f, 0.36f, -0.9f, 1}};
  for (const auto* clip : {&large, &small}) {
    SetupTriangle t;
    SampleBox box;
    ASSERT_TRUE(setup_triangle(*clip, kRefs, true, kViewport, t, box));
    // The plane's slopes from its depths one sample apart.
    const int x0 = box.min_x, y0 = box.min_y;
    const double dzdx = plane_depth(t, x0 + 1, y0) - plane_depth(t, x0, y0);
    const double dzdy = plane_depth(t, x0, y0 + 1) - plane_depth(t, x0, y0);
    const double slope = std::max(std::abs(dzdx), std::abs(dzdy));
    const float bias = 1e-3f, slope_bias = 2.0f;
    int checked = 0;
    for (int ty = box.min_y / kTileSize; ty <= box.max_y / kTileSize; ++ty)
      for (int tx = box.min_x / kTileSize; tx <= box.max_x / kTileSize; ++tx) {
        tile->reset(tx, ty, kViewport);
        rasterize(t, 3, *tile, bias, slope_bias, /*record_slope=*/true, best_raster_lanes());
        for (int y = 0; y < tile->height; ++y)
          for (int x = 0; x < tile->width; ++x) {
            const int i = y * kTileSize + x, sx = tile->x0 + x, sy = tile->y0 + y;
            if (tile->triangle[i] != 3) continue;
            const double z = plane_depth(t, sx, sy) + bias + slope_bias * slope;
            if (z >= 1) continue;  // clamped
            ASSERT_NEAR(tile->slope[i], slope, 1e-6);
            ASSERT_NEAR(tile->depth[i], z, 1e-5);
            ++checked;
          }
      }
    EXPECT_GT(checked, 3);
  }
}

TEST(Rasterizer, EveryPathGivesTheSameDepthsBitForBit) {
  const std::vector<RasterLanes> lanes = every_lanes();
  if (lanes.size() < 2) GTEST_SKIP() << "this processor runs the baseline's walk only";
  std::mt19937 rng(5);
  auto baseline = std::make_unique<TileBuffer>(), wide = std::make_unique<TileBuffer>();
  int compared = 0;
  for (double size : {0.7, 3.0, 20.0, 60.0}) {
    for (int n = 0; n < 200; ++n) {
      SetupTriangle t;
      if (!random_triangle(rng, size, t)) continue;
      const SampleBox box = t.box();
      const int tx = std::clamp(box.min_x, 0, kViewport.width - 1) / kTileSize;
      const int ty = std::clamp(box.min_y, 0, kViewport.height - 1) / kTileSize;
      baseline->reset(tx, ty, kViewport);
      wide->reset(tx, ty, kViewport);
      // A depth bias and slope factor, as a shadow pass draws.
      rasterize(t, 1, *baseline, 1e-4f, 1.5f, true, lanes[0]);
      rasterize(t, 1, *wide, 1e-4f, 1.5f, true, lanes[1]);
      for (int i = 0; i < kTileSize * kTileSize; ++i) {
        ASSERT_EQ(baseline->triangle[i], wide->triangle[i]);
        if (baseline->triangle[i] == kNoTriangle) continue;
        ASSERT_EQ(std::bit_cast<uint32_t>(baseline->depth[i]),
                  std::bit_cast<uint32_t>(wide->depth[i]))
            << "size " << size << ", sample " << i;
        ASSERT_EQ(std::bit_cast<uint32_t>(baseline->slope[i]),
                  std::bit_cast<uint32_t>(wide->slope[i]));
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 10000);
}

namespace {

// A frame of one chunk holding `triangles`, each binned to the tiles its
// sample box touches (as setup_frame bins them).
SetupFrame frame_of(const std::vector<SetupTriangle>& triangles, bool depth_only) {
  SetupFrame frame;
  frame.viewport = kViewport;
  frame.grid = TileGrid::covering(kViewport);
  frame.record_slopes = depth_only;
  frame.depth_bias = depth_only ? 1e-4f : 0;
  frame.depth_slope_bias = depth_only ? 1.5f : 0;
  SetupChunk& chunk = frame.chunks.emplace_back();
  chunk.triangles = triangles;
  std::vector<std::vector<uint32_t>> lists(std::size_t(frame.grid.count()));
  for (uint32_t id = 0; id < triangles.size(); ++id) {
    const SampleBox box = triangles[id].box();
    for (int ty = std::max(0, box.min_y) / kTileSize;
         ty <= std::min(kViewport.height - 1, box.max_y) / kTileSize; ++ty)
      for (int tx = std::max(0, box.min_x) / kTileSize;
           tx <= std::min(kViewport.width - 1, box.max_x) / kTileSize; ++tx)
        lists[std::size_t(ty * frame.grid.tiles_x + tx)].push_back(id);
  }
  chunk.tile_start.push_back(0);
  for (const std::vector<uint32_t>& list : lists) {
    chunk.tile_triangles.insert(chunk.tile_triangles.end(), list.begin(), list.end());
    chunk.tile_start.push_back(uint32_t(chunk.tile_triangles.size()));
  }
  return frame;
}

}  // namespace

TEST(Rasterizer, SixteenTrianglesAtATimeDrawWhatOneAtATimeDraws) {
  const std::vector<RasterLanes> lanes = every_lanes();
  if (lanes.size() < 2) GTEST_SKIP() << "this processor runs the baseline's walk only";
  std::mt19937 rng(11);
  // Sizes from below a sample to edges longer than the lanes hold (the
  // walk by rows), some drawn twice: a tie goes to the first drawn.
  std::vector<SetupTriangle> triangles;
  for (double size : {0.7, 2.0, 6.0, 20.0, 60.0, 300.0})
    for (int n = 0; n < 150; ++n) {
      SetupTriangle t;
      if (!random_triangle(rng, size, t)) continue;
      triangles.push_back(t);
      if (n % 7 == 0) triangles.push_back(t);
    }
  // Quads with their corners on sample centres, in two halves, in front of
  // the rest: samples on their edges, where the fill rule decides.
  std::uniform_int_distribution<int> corner_x(-4, kViewport.width + 4),
      corner_y(-4, kViewport.height + 4), side(1, 12);
  const auto at_centre = [](int sx, int sy) {
    return Vec4{float((sx + 0.5) / kViewport.width * 2 - 1),
                float(1 - (sy + 0.5) / kViewport.height * 2), -0.999f + 0.001f * float(sx % 7), 1};
  };
  for (int n = 0; n < 300; ++n) {
    const int x = corner_x(rng), y = corner_y(rng), w = side(rng), h = side(rng);
    const Vec4 a = at_centre(x, y), b = at_centre(x + w, y), c = at_centre(x + w, y + h),
               d = at_centre(x, y + h);
    for (const auto& clip : {std::array<Vec4, 3>{a, d, c}, std::array<Vec4, 3>{a, c, b}}) {
      const Vec4 corners[3] = {clip[0], clip[1], clip[2]};
      if (SetupTriangle t; setup_triangle(corners, kRefs, true, kViewport, t))
        triangles.push_back(t);
    }
  }
  std::shuffle(triangles.begin(), triangles.end(), rng);
  auto baseline = std::make_unique<TileBuffer>(), wide = std::make_unique<TileBuffer>();
  int compared = 0;
  for (bool depth_only : {false, true}) {
    const SetupFrame frame = frame_of(triangles, depth_only);
    for (int ty = 0; ty < frame.grid.tiles_y; ++ty)
      for (int tx = 0; tx < frame.grid.tiles_x; ++tx) {
        SCOPED_TRACE(testing::Message()
                     << "tile " << tx << ", " << ty << ", depth only " << depth_only);
        rasterize_tile(frame, tx, ty, *baseline, lanes[0]);
        rasterize_tile(frame, tx, ty, *wide, lanes[1]);
        ASSERT_EQ(baseline->triangles.size(), wide->triangles.size());
        for (std::size_t k = 0; k < baseline->triangles.size(); ++k)
          ASSERT_EQ(baseline->triangles[k].triangle, wide->triangles[k].triangle);
        for (int i = 0; i < kTileSize * kTileSize; ++i) {
          ASSERT_EQ(std::bit_cast<uint32_t>(baseline->depth[i]),
                    std::bit_cast<uint32_t>(wide->depth[i]))
              << "sample " << i;
          if (baseline->depth[i] == 1) continue;
          if (depth_only) {
            ASSERT_EQ(std::bit_cast<uint32_t>(baseline->slope[i]),
                      std::bit_cast<uint32_t>(wide->slope[i]));
          } else {
            ASSERT_EQ(baseline->triangle[i], wide->triangle[i]) << "sample " << i;
          }
          ++compared;
        }
      }
  }
  EXPECT_GT(compared, 50000);
}
