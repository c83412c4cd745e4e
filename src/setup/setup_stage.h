// Stages 2 and 3 over a whole frame: primitive assembly, culling, clipping,
// setup and binning into screen tiles (as llvmpipe's lp_setup bins a scene
// for lp_rast). The output is a list of chunks, each covering a contiguous
// run of the frame's triangles in draw order, with per-tile lists of its set-up
// triangles; reading the chunks in order gives every tile its triangles in
// submission order whatever thread built which chunk.
#pragma once

#include <deque>
#include <vector>

#include "clip/clip.h"
#include "setup/triangle_setup.h"

namespace illum {

inline constexpr int kTileSize = 64;  // in samples; a multiple of every k (1, 2, 4)

struct TileGrid {
  int tiles_x = 0, tiles_y = 0;
  static TileGrid covering(Viewport v) {
    return {(v.width + kTileSize - 1) / kTileSize, (v.height + kTileSize - 1) / kTileSize};
  }
  int count() const { return tiles_x * tiles_y; }
};

struct SetupChunk {
  uint32_t first_id = 0;  // frame-wide id of triangles[0]
  std::vector<SetupTriangle> triangles;
  std::deque<ClipVertex> clipped_vertices;  // new vertices made by clipping (stable addresses)
  // Triangles overlapping tile t: tile_triangles[tile_start[t] .. tile_start[t+1]).
  std::vector<uint32_t> tile_start;
  std::vector<uint32_t> tile_triangles;
  std::vector<std::pair<uint32_t, uint32_t>> binned;  // (tile, triangle), before sorting

  void clear();
};

struct SetupFrame {
  Viewport viewport;
  TileGrid grid;
  float depth_bias = 0, depth_slope_bias = 0;  // Frame's polygon offset, for the rasterizer
  std::vector<SetupChunk> chunks;

  // The triangle with frame-wide id `id`.
  const SetupTriangle& triangle(uint32_t id) const;
};

// Fills `out`, reusing the memory it already holds.
void setup_frame(const std::vector<Draw>& draws, const Frame& frame, ThreadPool& pool,
                 SetupFrame& out);

}  // namespace illum
