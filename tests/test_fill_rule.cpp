// Watertight rasterization: the top-left rule with fixed-point edge
// functions covers every sample of a mesh's union exactly once.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "raster/rasterizer.h"

using namespace illum;

namespace {

constexpr Viewport kViewport{kTileSize, kTileSize};

struct ScreenPoint {
  double x, y;  // in samples, y down
};

Vec4 at(ScreenPoint p) {
  return {float(p.x / kViewport.width * 2 - 1), float(1 - p.y / kViewport.height * 2), 0.5f, 1};
}

const uint32_t kRefs[3] = {0, 1, 2};

// How many of the triangles cover each sample of the viewport.
std::vector<int> coverage(const std::vector<std::array<ScreenPoint, 3>>& triangles) {
  std::vector<int> count(kTileSize * kTileSize, 0);
  for (const auto& tri : triangles) {
    const Vec4 clip[3] = {at(tri[0]), at(tri[1]), at(tri[2])};
    SetupTriangle t;
    if (!setup_triangle(clip, kRefs, /*double_sided=*/true, kViewport, t)) continue;
    auto tile = std::make_unique<TileBuffer>();
    tile->reset(0, 0, kViewport);
    rasterize(t, 0, *tile);
    for (int i = 0; i < kTileSize * kTileSize; ++i) count[i] += tile->triangle[i] != kNoTriangle;
  }
  return count;
}

// Signed distance of sample centre (x + 1/2, y + 1/2) inside a convex CCW/CW polygon; > 0 inside.
double inside_distance(const std::vector<ScreenPoint>& poly, int x, int y) {
  double px = x + 0.5, py = y + 0.5, d = 1e9;
  double orientation = 0;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const ScreenPoint &a = poly[i], &b = poly[(i + 1) % poly.size()];
    orientation += (b.x - a.x) * (b.y + a.y);
  }
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const ScreenPoint &a = poly[i], &b = poly[(i + 1) % poly.size()];
    double len = std::hypot(b.x - a.x, b.y - a.y);
    double e = ((b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x)) / len;
    d = std::min(d, orientation > 0 ? -e : e);
  }
  return d;
}

void expect_exactly_once(const std::vector<int>& count, const std::vector<ScreenPoint>& outline,
                         const std::string& what) {
  int inside = 0;
  for (int y = 0; y < kTileSize; ++y)
    for (int x = 0; x < kTileSize; ++x) {
      int c = count[y * kTileSize + x];
      ASSERT_LE(c, 1) << what << ": sample " << x << "," << y << " drawn twice";
      double d = inside_distance(outline, x, y);
      if (d > 1e-3) {
        ASSERT_EQ(c, 1) << what << ": sample " << x << "," << y << " missed";
        ++inside;
      }
      if (d < -1e-3) {
        ASSERT_EQ(c, 0) << what << ": sample " << x << "," << y << " outside";
      }
    }
  EXPECT_GT(inside, 100) << what;
}

}  // namespace

TEST(FillRule, FanCoversItsDiscExactlyOnceAtEverySubpixelOffset) {
  for (int oy = 0; oy < 8; ++oy)
    for (int ox = 0; ox < 8; ++ox) {
      ScreenPoint centre{32 + ox / 8.0, 32 + oy / 8.0};
      std::vector<ScreenPoint> rim;
      const int n = 13;
      for (int i = 0; i < n; ++i) {
        double a = 2 * M_PI * i / n + 0.1 * ox;
        rim.push_back({centre.x + 25 * std::cos(a), centre.y + 25 * std::sin(a)});
      }
      std::vector<std::array<ScreenPoint, 3>> fan;
      for (int i = 0; i < n; ++i) fan.push_back({centre, rim[i], rim[(i + 1) % n]});
      expect_exactly_once(coverage(fan), rim,
                          "fan offset " + std::to_string(ox) + "," + std::to_string(oy));
    }
}

TEST(FillRule, JitteredGridCoversItsSquareExactlyOnceAtEverySubpixelOffset) {
  for (int oy = 0; oy < 8; ++oy)
    for (int ox = 0; ox < 8; ++ox) {
      const int n = 7;
      const double step = 7.0, x0 = 6 + ox / 8.0, y0 = 6 + oy / 8.0;
      std::vector<ScreenPoint> grid;
      for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) {
          // Interior vertices move; border ones stay so the union is a square.
          bool border = i == 0 || j == 0 || i == n || j == n;
          double jx = border ? 0 : std::sin(i * 3.1 + j * 1.7 + ox) * 2.3;
          double jy = border ? 0 : std::cos(i * 2.3 + j * 0.7 + oy) * 2.3;
          grid.push_back({x0 + i * step + jx, y0 + j * step + jy});
        }
      std::vector<std::array<ScreenPoint, 3>> triangles;
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          ScreenPoint a = grid[j * (n + 1) + i], b = grid[j * (n + 1) + i + 1];
          ScreenPoint c = grid[(j + 1) * (n + 1) + i + 1], d = grid[(j + 1) * (n + 1) + i];
          if ((i + j) % 2) {
            triangles.push_back({a, b, c});
            triangles.push_back({a, c, d});
          } else {
            triangles.push_back({a, b, d});
            triangles.push_back({b, c, d});
          }
        }
      std::vector<ScreenPoint> outline = {
          {x0, y0}, {x0 + n * step, y0}, {x0 + n * step, y0 + n * step}, {x0, y0 + n * step}};
      expect_exactly_once(coverage(triangles), outline,
                          "grid offset " + std::to_string(ox) + "," + std::to_string(oy));
    }
}

TEST(FillRule, SampleOnAVerticalSharedEdgeGoesToTheTriangleOnItsRight) {
  // Edge x = 10.5 passes through the centres of column 10.
  std::vector<std::array<ScreenPoint, 3>> left = {{{{2, 2}, {10.5, 2}, {10.5, 30}}}};
  std::vector<std::array<ScreenPoint, 3>> right = {{{{10.5, 2}, {20, 30}, {10.5, 30}}}};
  std::vector<int> l = coverage(left), r = coverage(right);
  for (int y = 3; y < 29; ++y) {
    EXPECT_EQ(l[y * kTileSize + 10], 0) << y;
    EXPECT_EQ(r[y * kTileSize + 10], 1) << y;
  }
}

TEST(FillRule, SampleOnAHorizontalSharedEdgeGoesToTheTriangleBelow) {
  // Edge y = 10.5 passes through the centres of row 10; the lower triangle
  // (larger y) has it as its top edge.
  std::vector<std::array<ScreenPoint, 3>> upper = {{{{2, 2}, {40, 10.5}, {2, 10.5}}}};
  std::vector<std::array<ScreenPoint, 3>> lower = {{{{2, 10.5}, {40, 10.5}, {2, 30}}}};
  std::vector<int> u = coverage(upper), d = coverage(lower);
  for (int x = 3; x < 20; ++x) {
    EXPECT_EQ(u[10 * kTileSize + x], 0) << x;
    EXPECT_EQ(d[10 * kTileSize + x], 1) << x;
  }
}

TEST(FillRule, PixelAlignedSquareCoversExactlyItsPixels) {
  // Square [4, 12] x [6, 9]: centres 4.5 .. 11.5 and 6.5 .. 8.5 are inside.
  std::vector<std::array<ScreenPoint, 3>> square = {{{{4, 6}, {12, 6}, {12, 9}}},
                                                    {{{4, 6}, {12, 9}, {4, 9}}}};
  std::vector<int> c = coverage(square);
  for (int y = 0; y < kTileSize; ++y)
    for (int x = 0; x < kTileSize; ++x)
      EXPECT_EQ(c[y * kTileSize + x], (x >= 4 && x < 12 && y >= 6 && y < 9) ? 1 : 0)
          << x << "," << y;
}

TEST(FillRule, BackFacesAreCulledUnlessDoubleSided) {
  // Counter-clockwise in the camera's (y-up) view is front-facing.
  const Vec4 a{-0.5f, -0.5f, 0, 1}, b{0.5f, -0.5f, 0, 1}, c{0, 0.5f, 0, 1};
  const Vec4 ccw[3] = {a, b, c}, cw[3] = {a, c, b};
  SetupTriangle t;
  EXPECT_TRUE(setup_triangle(ccw, kRefs, false, kViewport, t));
  EXPECT_FALSE(t.back_facing());
  EXPECT_FALSE(setup_triangle(cw, kRefs, false, kViewport, t));
  EXPECT_TRUE(setup_triangle(cw, kRefs, true, kViewport, t));
  EXPECT_TRUE(t.back_facing());
}

// Setup orders a triangle's corners clockwise on screen; mesh_order gives
// them back in the mesh's order (the fragment stage's tangent frames read
// them so), on either side; a piece of a clipped triangle has none.
TEST(FillRule, SetUpTrianglesGiveBackTheirMeshOrder) {
  const Vec4 a{-0.5f, -0.5f, 0, 1}, b{0.5f, -0.5f, 0, 1}, c{0, 0.5f, 0, 1};
  const uint32_t refs[3] = {7, 11, 13};
  for (const auto& clip :
       {std::array<Vec4, 3>{a, b, c}, std::array<Vec4, 3>{a, c, b}, std::array<Vec4, 3>{c, a, b}}) {
    const Vec4 corners[3] = {clip[0], clip[1], clip[2]};
    SetupTriangle t;
    ASSERT_TRUE(setup_triangle(corners, refs, true, kViewport, t));
    uint32_t order[3];
    ASSERT_TRUE(t.mesh_order(order));
    EXPECT_EQ(std::vector<uint32_t>(order, order + 3), std::vector<uint32_t>(refs, refs + 3));
  }
  const uint32_t clipped[3] = {kClippedVertex, kClippedVertex | 1, kClippedVertex | 2};
  const Vec4 corners[3] = {a, b, c};
  SetupTriangle t;
  ASSERT_TRUE(setup_triangle(corners, clipped, true, kViewport, t));
  uint32_t order[3];
  EXPECT_FALSE(t.mesh_order(order));
}
