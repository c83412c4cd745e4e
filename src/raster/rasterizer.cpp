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

// A triangle's walk over the part of its sample box inside the tile: the
// integer edge functions at the first sample and their constant steps
// (edge functions are affine), and the affine depth plane through the three
// snapped vertices, z = z0 + dz/dx (x - x0) + dz/dy (y - y0).
struct TriangleWalk {
  int x_begin, x_end, y_begin, y_end;
  int64_t row[3], step_x[3], step_y[3];
  double dzdx, dzdy, slope, z_origin;
  bool empty() const { return x_begin > x_end || y_begin > y_end; }
};

[[gnu::always_inline]] inline TriangleWalk walk_in_tile(const SetupTriangle& t,
                                                        const TileBuffer& tile, float depth_bias,
                                                        float depth_slope_bias) {
  TriangleWalk w;
  w.x_begin = std::max(t.min_x, tile.x0);
  w.x_end = std::min(t.max_x, tile.x0 + tile.width - 1);
  w.y_begin = std::max(t.min_y, tile.y0);
  w.y_end = std::min(t.max_y, tile.y0 + tile.height - 1);
  if (w.empty()) return w;
  const int64_t px = sample_centre(w.x_begin), py = sample_centre(w.y_begin);
  for (int i = 0; i < 3; ++i) {
    int a = (i + 1) % 3, b = (i + 2) % 3;
    w.row[i] = t.edge(i, px, py) + t.edge_bias[i];
    w.step_x[i] = -int64_t(t.y[b] - t.y[a]) * kSubpixelOne;
    w.step_y[i] = int64_t(t.x[b] - t.x[a]) * kSubpixelOne;
  }
  const double area = double(t.area);
  const double e1x = double(t.x[1] - t.x[0]), e1y = double(t.y[1] - t.y[0]);
  const double e2x = double(t.x[2] - t.x[0]), e2y = double(t.y[2] - t.y[0]);
  const double dz1 = double(t.z[1]) - t.z[0], dz2 = double(t.z[2]) - t.z[0];
  w.dzdx = (dz1 * e2y - dz2 * e1y) / area * double(kSubpixelOne);
  w.dzdy = (dz2 * e1x - dz1 * e2x) / area * double(kSubpixelOne);
  w.slope = std::max(std::abs(w.dzdx), std::abs(w.dzdy));
  const double offset = depth_bias + depth_slope_bias * w.slope;
  w.z_origin = t.z[0] + offset +
               (w.dzdx * double(px - t.x[0]) + w.dzdy * double(py - t.y[0])) / double(kSubpixelOne);
  return w;
}

// Scan-converts t into the tile; `keep(sx, sy)` decides, for a sample that
// passes the depth test, whether it is drawn (the alpha test) before any
// write. Inlined with a constant `true` for opaque triangles: the same code
// as without the test.
template <class Keep>
[[gnu::always_inline]] inline void rasterize_samples(const SetupTriangle& t, uint32_t id,
                                                     TileBuffer& tile, float depth_bias,
                                                     float depth_slope_bias, bool record_slope,
                                                     Keep&& keep) {
  const TriangleWalk w = walk_in_tile(t, tile, depth_bias, depth_slope_bias);
  if (w.empty()) return;
  int64_t row[3] = {w.row[0], w.row[1], w.row[2]};
  for (int y = w.y_begin; y <= w.y_end; ++y) {
    int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    float* depth = &tile.depth[(y - tile.y0) * kTileSize];
    uint32_t* visible = &tile.triangle[(y - tile.y0) * kTileSize];
    const double z_row = w.z_origin + w.dzdy * (y - w.y_begin);
    for (int x = w.x_begin; x <= w.x_end; ++x) {
      if ((e0 | e1 | e2) >= 0) {
        float z = std::clamp(float(z_row + w.dzdx * (x - w.x_begin)), 0.0f, 1.0f);
        int i = x - tile.x0;
        if (z < depth[i] && keep(x, y)) {
          depth[i] = z;
          visible[i] = id;
          if (record_slope) tile.slope[(y - tile.y0) * kTileSize + i] = float(w.slope);
        }
      }
      e0 += w.step_x[0];
      e1 += w.step_x[1];
      e2 += w.step_x[2];
    }
    for (int i = 0; i < 3; ++i) row[i] += w.step_y[i];
  }
}

// The opacity map's alpha at the mesh's uv, through the map's uv transform.
float sample_alpha(const AlphaTest& test, Vec2 uv) {
  const TextureMap& map = *test.map;
  const Vec2 at = map.transform.identity() ? uv : map.transform.apply(uv);
  return map.image->sample(at, 0, test.base_level).x;
}

// The alpha of a masked or blended triangle at sample (sx, sy): opacity times the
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
    if (chunk.blended) continue;  // drawn after the opaque ones (rasterize_blended_tile)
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

namespace {

// Inserts a fragment at depth z into a sample's layers, kept nearest first;
// `alpha()` is read only for a fragment that is kept. Fragments arrive in
// drawing order, so one at the depth of a kept layer goes behind it.
template <class Alpha>
[[gnu::always_inline]] inline void insert_layer(BlendLayer* kept, uint8_t& count, float z,
                                                uint32_t id, LayerBuffer& layers, Alpha&& alpha) {
  int at = count;
  while (at > 0 && kept[at - 1].depth > z) --at;
  if (at == kMaxLayers) {  // behind the budget's nearest
    ++layers.dropped;
    return;
  }
  const float a = alpha();
  if (!(a > 0)) return;  // C = 0 C_src + 1 C_behind: nothing to composite
  if (count == kMaxLayers)
    ++layers.dropped;  // the farthest falls off
  else
    ++count;
  for (int l = count - 1; l > at; --l) kept[l] = kept[l - 1];
  kept[at] = {z, std::min(a, 1.0f), id};
}

void rasterize_layers(const SetupTriangle& t, uint32_t id, const AlphaTest& alpha,
                      const SetupChunk& chunk, const TileBuffer& tile, LayerBuffer& layers) {
  const TriangleWalk w = walk_in_tile(t, tile, 0, 0);
  if (w.empty()) return;
  int64_t row[3] = {w.row[0], w.row[1], w.row[2]};
  for (int y = w.y_begin; y <= w.y_end; ++y) {
    int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    const int row_start = (y - tile.y0) * kTileSize;
    const double z_row = w.z_origin + w.dzdy * (y - w.y_begin);
    for (int x = w.x_begin; x <= w.x_end; ++x) {
      if ((e0 | e1 | e2) >= 0) {
        const float z = std::clamp(float(z_row + w.dzdx * (x - w.x_begin)), 0.0f, 1.0f);
        const int i = row_start + x - tile.x0;
        // In front of the opaque surface; a tie goes to it, drawn first.
        if (z < tile.depth[i])
          insert_layer(&layers.layers[std::size_t(i) * kMaxLayers], layers.count[std::size_t(i)], z,
                       id, layers, [&] { return alpha_at(alpha, t, chunk, x, y); });
      }
      e0 += w.step_x[0];
      e1 += w.step_x[1];
      e2 += w.step_x[2];
    }
    for (int i = 0; i < 3; ++i) row[i] += w.step_y[i];
  }
}

}  // namespace

void rasterize_blended_tile(const SetupFrame& setup, TileBuffer& tile, LayerBuffer& layers) {
  constexpr std::size_t kSamples = std::size_t(kTileSize) * kTileSize;
  layers.count.assign(kSamples, 0);
  layers.layers.resize(kSamples * kMaxLayers);
  layers.fragments = layers.dropped = 0;
  const int t = (tile.y0 / kTileSize) * setup.grid.tiles_x + tile.x0 / kTileSize;
  for (const SetupChunk& chunk : setup.chunks) {
    if (!chunk.blended) continue;
    const AlphaTest& alpha = setup.blend_alphas[chunk.draw];
    for (uint32_t k = chunk.tile_start[t]; k < chunk.tile_start[t + 1]; ++k) {
      const SetupTriangle& triangle = chunk.triangles[chunk.tile_triangles[k]];
      rasterize_layers(triangle, uint32_t(tile.triangles.size()), alpha, chunk, tile, layers);
      tile.triangles.push_back({&triangle, &chunk});
    }
  }
  for (uint8_t n : layers.count) layers.fragments += n;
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
