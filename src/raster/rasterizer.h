// Stage 4, rasterization of one screen tile: every set-up triangle binned to
// the tile, in submission order, is scan-converted against the tile's 32-bit
// float depth buffer (less-than test: on a tie the first drawn wins). What
// survives is recorded per sample as the id of the visible triangle, a
// visibility buffer that the shading stage reads, so that each visible sample
// is shaded once whatever the overdraw.
#pragma once

#include <cstdint>
#include <vector>

#include "setup/setup_stage.h"

namespace illum {

inline constexpr uint32_t kNoTriangle = UINT32_MAX;

// A triangle binned to a tile, where the shading stage finds it.
struct TileTriangle {
  const SetupTriangle* triangle;
  const SetupChunk* chunk;  // holds the vertices that clipping made
};

struct TileBuffer {
  int x0 = 0, y0 = 0;         // first sample of the tile
  int width = 0, height = 0;  // samples in this tile (smaller at the screen's edge)
  float depth[kTileSize * kTileSize];
  // The visible triangle: an index into `triangles` (rasterize_tile) or the
  // id given to rasterize(); kNoTriangle where nothing is drawn.
  uint32_t triangle[kTileSize * kTileSize];
  std::vector<TileTriangle> triangles;  // rasterize_tile's, in drawing order
  // The visible triangle's depth slope (the larger of |dz/dx|, |dz/dy| per
  // sample), written only when the frame records slopes (shadow passes).
  float slope[kTileSize * kTileSize];

  // Depth 1 everywhere, and no triangle, unless `with_ids` is false (a
  // depth-only pass, which reads only the depths and slopes).
  void reset(int tile_x, int tile_y, Viewport viewport, bool with_ids = true);
};

// `depth_bias` + `depth_slope_bias` * (the largest of |dz/dx|, |dz/dy|) is
// added to every depth of the triangle (glPolygonOffset's units and factor).
void rasterize(const SetupTriangle& t, uint32_t id, TileBuffer& tile, float depth_bias = 0,
               float depth_slope_bias = 0, bool record_slope = false,
               RasterLanes lanes = best_raster_lanes());

// rasterize() with the alpha test of t's masked draw: a covered sample
// whose alpha is below the cutoff is discarded, its depth left as it was.
void rasterize_masked(const SetupTriangle& t, uint32_t id, const AlphaTest& test,
                      const SetupChunk& chunk, TileBuffer& tile, float depth_bias = 0,
                      float depth_slope_bias = 0, bool record_slope = false);

// Rasterizes every triangle binned to tile (tile_x, tile_y) but the blended
// ones, each masked draw's with its alpha test. A depth-only pass (setup's
// record_slopes) leaves `triangles` as it was and `triangle` unspecified
// (the AVX-512 walk does not write it): its tiles are read for their depths
// and slopes alone. With AVX-512, the opaque triangles are set up for their
// walks 16 at a time.
void rasterize_tile(const SetupFrame& setup, int tile_x, int tile_y, TileBuffer& tile,
                    RasterLanes lanes = best_raster_lanes());

// Order-independent transparency (spec, "Additions: transparency"): each
// sample keeps up to kMaxLayers fragments of blended triangles in front of
// the opaque depth, nearest first. Beyond the budget the farthest fall off:
// a new fragment behind the kMaxLayers nearest is dropped, one in front of
// the farthest pushes it out. The kept layers are then the sample's nearest
// whatever the order the triangles came in (docs/architecture.md).
inline constexpr int kMaxLayers = 8;

struct BlendLayer {
  float depth;
  float alpha;        // opacity times the opacity map, in (0, 1]
  uint32_t triangle;  // index into TileBuffer::triangles
};

// Per-worker memory of the blended pass, sized once (about 50 kB a layer).
struct LayerBuffer {
  std::vector<uint8_t> count;      // per sample of the tile: layers kept
  std::vector<BlendLayer> layers;  // [sample * kMaxLayers + l], nearest first
  std::size_t fragments = 0;       // this tile's kept fragments
  std::size_t dropped = 0;         // this tile's fragments beyond the budget
};

// After rasterize_tile: every blended triangle binned to the tile, depth
// tested against the opaque depth (z < depth, no write) and appended to the
// sample's layers when its alpha is above 0. The order of the layers is
// (depth, then drawing order): nearer first, a depth tie to the first drawn.
void rasterize_blended_tile(const SetupFrame& setup, TileBuffer& tile, LayerBuffer& layers);

// Perspective-correct barycentric weights at sample (sx, sy) (GL 4.6 spec,
// eq. 14.9): screen-space weights lambda_i = edge_i / area, then
// b_i = (lambda_i / w_i) / sum_j (lambda_j / w_j).
struct Weights {
  float b[3];
};

// b_i = q_i / sum_j q_j with q_i = edge_i * inv_w_i.
inline Weights normalized_weights(const double (&q)[3]) {
  const double inv_sum = 1 / (q[0] + q[1] + q[2]);
  return {{float(q[0] * inv_sum), float(q[1] * inv_sum), float(q[2] * inv_sum)}};
}

// Inline: the fragment stage calls it for every sample.
inline Weights perspective_weights(const SetupTriangle& t, int sx, int sy) {
  const int64_t px = sample_centre(sx), py = sample_centre(sy);
  // lambda_i's common factor 1 / area cancels in the quotient.
  double q[3];
  for (int i = 0; i < 3; ++i) q[i] = double(t.edge(i, px, py)) * t.inv_w[i];
  return normalized_weights(q);
}

// The same at a sample and at its right and lower neighbours (texture
// derivatives), from one evaluation of the edge functions and their steps.
struct NeighbourWeights {
  Weights here, right, down;
};
NeighbourWeights perspective_weights_and_neighbours(const SetupTriangle& t, int sx, int sy);

}  // namespace illum
