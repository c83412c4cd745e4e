// Stages 2 and 3 over a whole frame: primitive assembly, culling, clipping,
// setup and binning into screen tiles (as llvmpipe's lp_setup bins a scene
// for lp_rast). The output is a list of chunks, each covering a contiguous
// run of the frame's triangles in draw order, with per-tile lists of its set-up
// triangles; reading the chunks in order gives every tile its triangles in
// submission order whatever thread built which chunk.
#pragma once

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

// A cache line of its own: chunks are built side by side by different threads,
// whose push_backs would otherwise share the lines of the vectors' ends.
struct alignas(64) SetupChunk {
  uint32_t draw = 0;  // the one draw whose triangles it holds
  // The draw's material is blended (alpha_mode "blend"): its triangles are
  // kept out of the depth-writing pass and rasterized afterwards into the
  // tile's layers (rasterize_blended_tile).
  bool blended = false;
  std::vector<SetupTriangle> triangles;
  std::vector<ClipVertex> clipped_vertices;  // new vertices made by clipping
  // Triangles overlapping tile t: tile_triangles[tile_start[t] .. tile_start[t+1]).
  std::vector<uint32_t> tile_start;
  std::vector<uint32_t> tile_triangles;
  std::vector<std::pair<uint32_t, uint32_t>> binned;  // (tile, triangle), before sorting

  void clear();
};

// Each vertex of a draw after the viewport transform, with its outcode:
// computed once, read by every triangle that shares the vertex.
struct ScreenVertices {
  std::vector<ScreenVertex> vertices;  // valid where outcodes[i] == 0
  std::vector<uint8_t> outcodes;       // and kOutcodePadding bytes more
};
// Setup in lanes reads the outcodes 4 bytes at a time (setup_lanes.h).
inline constexpr std::size_t kOutcodePadding = 3;

// A masked material's alpha test (spec, "Additions: transparency"): a
// sample whose alpha, opacity times the opacity map at its uv, is below
// alpha_cutoff is discarded before it writes depth, in every pass. A
// blended material's alpha is read the same way (the cutoff unused).
struct AlphaTest {
  const Draw* draw = nullptr;       // null: the draw is not tested
  const TextureMap* map = nullptr;  // null: alpha is the opacity alone
  Sampler base_level;               // the map's wrap, read at level 0 (docs/spec-notes.md)
  float opacity = 1;
  float cutoff = 0.5f;
};

struct SetupFrame {
  Viewport viewport;
  std::vector<ScreenVertices> screen;  // per draw
  TileGrid grid;
  float depth_bias = 0, depth_slope_bias = 0;  // the pass's polygon offset, for the rasterizer
  bool record_slopes = false;                  // a depth-only pass keeps each sample's slope
  // Per draw, for a frame with masked materials; empty in any other, so
  // that an opaque frame's only cost is one test per chunk.
  std::vector<AlphaTest> alpha_tests;
  // Per draw, for a main pass with blended materials (their alpha); empty
  // in any other. A depth-only pass makes no chunks of blended draws: they
  // cast no shadow.
  std::vector<AlphaTest> blend_alphas;
  std::vector<SetupChunk> chunks;
  bool has_blended() const { return !blend_alphas.empty(); }
};

// A set-up triangle's vertex attributes, wherever they live: in the draw's
// streams or, for a vertex that clipping made, in the chunk.
struct TriangleVertices {
  const Draw& draw;
  const SetupChunk& chunk;
  const SurfaceVaryings& surface(uint32_t ref) const {
    return ref & kClippedVertex ? chunk.clipped_vertices[ref & ~kClippedVertex].varyings.surface
                                : draw.surface[ref];
  }
  // Only for a draw with extra varyings (Draw::extra).
  const ExtraVaryings& extra(uint32_t ref) const {
    return ref & kClippedVertex ? chunk.clipped_vertices[ref & ~kClippedVertex].varyings.extra
                                : draw.extra[ref];
  }
  // The vertex's block of Gouraud colours (draw.gouraud_layout).
  const Rgb* gouraud(uint32_t ref) const {
    return ref & kClippedVertex ? chunk.clipped_vertices[ref & ~kClippedVertex].gouraud
                                : draw.gouraud_colors(ref);
  }
};

// Fills `out`, reusing the memory it already holds; with `lanes` AVX-512,
// 16 triangles are set up at a time where none needs clipping.
void setup_frame(const std::vector<Draw>& draws, const RasterPass& pass, ThreadPool& pool,
                 SetupFrame& out, RasterLanes lanes = best_raster_lanes());

}  // namespace illum
