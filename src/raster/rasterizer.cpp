#include "raster/rasterizer.h"

#include <algorithm>
#include <cmath>

#include "core/assert.h"

namespace illum {

void TileBuffer::reset(int tile_x, int tile_y, Viewport viewport) {
  x0 = tile_x * kTileSize;
  y0 = tile_y * kTileSize;
  width = std::min(kTileSize, viewport.width - x0);
  height = std::min(kTileSize, viewport.height - y0);
  std::fill(std::begin(depth), std::end(depth), 1.0f);  // glClearDepth(1)
  std::fill(std::begin(triangle), std::end(triangle), kNoTriangle);
  // `slope` needs no clearing: where no triangle is drawn the depth is 1, and
  // no compare against it can fail whatever slope it is given.
}

namespace {

// Scan-converts t into the tile; `keep(sx, sy)` decides, for a sample that
// passes the depth test, whether it is drawn (the alpha test) before any
// write. Inlined with a constant `true` for opaque triangles: the same code
// as without the test.
template <class Keep>
[[gnu::always_inline]] inline void rasterize_samples(const SetupTriangle& t, uint32_t id,
                                                     TileBuffer& tile, float depth_bias,
                                                     float depth_slope_bias, bool record_slope,
                                                     Keep&& keep) {
  const int x_begin = std::max(t.min_x, tile.x0),
            x_end = std::min(t.max_x, tile.x0 + tile.width - 1);
  const int y_begin = std::max(t.min_y, tile.y0),
            y_end = std::min(t.max_y, tile.y0 + tile.height - 1);
  if (x_begin > x_end || y_begin > y_end) return;

  // Edge functions are affine: step them by their constant increments.
  int64_t row[3], step_x[3], step_y[3];
  const int64_t px = sample_centre(x_begin), py = sample_centre(y_begin);
  for (int i = 0; i < 3; ++i) {
    int a = (i + 1) % 3, b = (i + 2) % 3;
    row[i] = t.edge(i, px, py) + t.edge_bias[i];
    step_x[i] = -int64_t(t.y[b] - t.y[a]) * kSubpixelOne;
    step_y[i] = int64_t(t.x[b] - t.x[a]) * kSubpixelOne;
  }
  // Depth is affine in screen space: z = z0 + dz/dx (x - x0) + dz/dy (y - y0),
  // from the plane through the three snapped vertices.
  const double area = double(t.area);
  const double e1x = double(t.x[1] - t.x[0]), e1y = double(t.y[1] - t.y[0]);
  const double e2x = double(t.x[2] - t.x[0]), e2y = double(t.y[2] - t.y[0]);
  const double dz1 = double(t.z[1]) - t.z[0], dz2 = double(t.z[2]) - t.z[0];
  const double dzdx = (dz1 * e2y - dz2 * e1y) / area * double(kSubpixelOne);
  const double dzdy = (dz2 * e1x - dz1 * e2x) / area * double(kSubpixelOne);
  const double slope = std::max(std::abs(dzdx), std::abs(dzdy));
  const double offset = depth_bias + depth_slope_bias * slope;
  const double z_origin =
      t.z[0] + offset +
      (dzdx * double(px - t.x[0]) + dzdy * double(py - t.y[0])) / double(kSubpixelOne);

  for (int y = y_begin; y <= y_end; ++y) {
    int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    float* depth = &tile.depth[(y - tile.y0) * kTileSize];
    uint32_t* visible = &tile.triangle[(y - tile.y0) * kTileSize];
    const double z_row = z_origin + dzdy * (y - y_begin);
    for (int x = x_begin; x <= x_end; ++x) {
      if ((e0 | e1 | e2) >= 0) {
        float z = std::clamp(float(z_row + dzdx * (x - x_begin)), 0.0f, 1.0f);
        int i = x - tile.x0;
        if (z < depth[i] && keep(x, y)) {
          depth[i] = z;
          visible[i] = id;
          if (record_slope) tile.slope[(y - tile.y0) * kTileSize + i] = float(slope);
        }
      }
      e0 += step_x[0];
      e1 += step_x[1];
      e2 += step_x[2];
    }
    for (int i = 0; i < 3; ++i) row[i] += step_y[i];
  }
}

// The opacity map's alpha at the mesh's uv, through the map's uv transform.
float sample_alpha(const AlphaTest& test, Vec2 uv) {
  const TextureMap& map = *test.map;
  const Vec2 at = map.transform.identity() ? uv : map.transform.apply(uv);
  return map.image->sample(at, 0, test.base_level).x;
}

// The alpha of a masked triangle at sample (sx, sy): opacity times the
// opacity map at the perspective-correct uv, interpolated as the fragment
// stage interpolates it (a mesh without the map's uv set reads (0, 0)).
float alpha_at(const AlphaTest& test, const SetupTriangle& t, const SetupChunk& chunk, int sx,
               int sy) {
  if (!test.map) return test.opacity;
  const Weights w = perspective_weights(t, sx, sy);
  const TriangleVertices vertices{*test.draw, chunk};
  const bool second_set = test.map->uv_set == 1;
  if (second_set && test.draw->extra.empty()) return test.opacity * sample_alpha(test, {});
  Vec2 uv{};
  for (int k = 0; k < 3; ++k)
    uv = uv +
         (second_set ? vertices.extra(t.vertex[k]).uv1 : vertices.surface(t.vertex[k]).uv) * w.b[k];
  return test.opacity * sample_alpha(test, uv);
}

}  // namespace

void rasterize(const SetupTriangle& t, uint32_t id, TileBuffer& tile, float depth_bias,
               float depth_slope_bias, bool record_slope) {
  rasterize_samples(t, id, tile, depth_bias, depth_slope_bias, record_slope,
                    [](int, int) { return true; });
}

void rasterize_masked(const SetupTriangle& t, uint32_t id, const AlphaTest& test,
                      const SetupChunk& chunk, TileBuffer& tile, float depth_bias,
                      float depth_slope_bias, bool record_slope) {
  rasterize_samples(t, id, tile, depth_bias, depth_slope_bias, record_slope, [&](int sx, int sy) {
    return !(alpha_at(test, t, chunk, sx, sy) < test.cutoff);
  });
}

void rasterize_tile(const SetupFrame& setup, int tile_x, int tile_y, TileBuffer& tile) {
  ILLUM_ASSERT(
      tile_x >= 0 && tile_x < setup.grid.tiles_x && tile_y >= 0 && tile_y < setup.grid.tiles_y,
      "a tile of the frame's grid: t indexes every chunk's tile_start");
  tile.reset(tile_x, tile_y, setup.viewport);
  tile.triangles.clear();
  const int t = tile_y * setup.grid.tiles_x + tile_x;
  const std::vector<SetupChunk>& chunks = setup.chunks;
  // The tile's list in each chunk, and the triangles it names, are cache
  // misses in a chain (start -> list -> triangle), met once per chunk and
  // tile. Fetched ahead in a pipeline: the start of the list two chunks on,
  // the head of the next chunk's list, the triangles a few places on.
  constexpr uint32_t kTrianglesAhead = 8;
  auto prefetch_triangle = [](const SetupTriangle& triangle) {
    __builtin_prefetch(&triangle);
    __builtin_prefetch(reinterpret_cast<const char*>(&triangle) + sizeof(SetupTriangle) - 1);
  };
  for (std::size_t c = 0; c < chunks.size(); ++c) {
    if (c + 2 < chunks.size()) __builtin_prefetch(&chunks[c + 2].tile_start[t]);
    if (c + 1 < chunks.size()) {
      const SetupChunk& next = chunks[c + 1];
      const uint32_t first = next.tile_start[t];
      if (first < next.tile_start[t + 1]) __builtin_prefetch(&next.tile_triangles[first]);
    }
    const SetupChunk& chunk = chunks[c];
    // A chunk holds one draw's triangles: its alpha test, if any, is found once.
    const AlphaTest* test = setup.alpha_tests.empty() || !setup.alpha_tests[chunk.draw].draw
                                ? nullptr
                                : &setup.alpha_tests[chunk.draw];
    const uint32_t begin = chunk.tile_start[t], end = chunk.tile_start[t + 1];
    for (uint32_t k = begin; k < std::min(end, begin + kTrianglesAhead); ++k)
      prefetch_triangle(chunk.triangles[chunk.tile_triangles[k]]);
    for (uint32_t k = begin; k < end; ++k) {
      if (k + kTrianglesAhead < end)
        prefetch_triangle(chunk.triangles[chunk.tile_triangles[k + kTrianglesAhead]]);
      const SetupTriangle& triangle = chunk.triangles[chunk.tile_triangles[k]];
      if (test)
        rasterize_masked(triangle, uint32_t(tile.triangles.size()), *test, chunk, tile,
                         setup.depth_bias, setup.depth_slope_bias, setup.record_slopes);
      else
        rasterize(triangle, uint32_t(tile.triangles.size()), tile, setup.depth_bias,
                  setup.depth_slope_bias, setup.record_slopes);
      tile.triangles.push_back({&triangle, &chunk});
    }
  }
}

NeighbourWeights perspective_weights_and_neighbours(const SetupTriangle& t, int sx, int sy) {
  const int64_t px = sample_centre(sx), py = sample_centre(sy);
  double here[3], right[3], down[3];
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    const int64_t e = t.edge(i, px, py);
    // The edge function's steps to the next sample right and down (rasterize's).
    const int64_t step_x = -int64_t(t.y[b] - t.y[a]) * kSubpixelOne;
    const int64_t step_y = int64_t(t.x[b] - t.x[a]) * kSubpixelOne;
    here[i] = double(e) * t.inv_w[i];
    right[i] = double(e + step_x) * t.inv_w[i];
    down[i] = double(e + step_y) * t.inv_w[i];
  }
  return {normalized_weights(here), normalized_weights(right), normalized_weights(down)};
}

}  // namespace illum
