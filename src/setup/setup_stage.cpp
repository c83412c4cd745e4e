#include "setup/setup_stage.h"

#include <algorithm>

#include "core/assert.h"
#include "setup/screen_lanes.h"
#include "setup/setup_lanes.h"

namespace illum {

namespace {

constexpr std::size_t kTrianglesPerChunk = 16384;

struct ChunkRange {
  std::size_t draw, begin, end;  // triangles (or vertices) [begin, end) of one draw
};

constexpr std::size_t kVerticesPerItem = 16384;
static_assert(kTrianglesPerChunk % kClusterTriangles == 0 && kVerticesPerItem % kVertexBlock == 0,
              "chunks hold whole clusters, items whole vertex blocks");
static_assert(kClusterTriangles % kSetupLanes == 0, "a group of 16 triangles is in one cluster");

// Counting sort of the chunk's binned triangles by tile; stable, so each
// tile's list stays in submission order. Consecutive triangles mostly fall
// in the same tile, so both passes count in runs, one memory update a run:
// an update per triangle waited on the previous one's store to the same
// counter (a quarter of setup_chunk's time at 1M triangles).
void sort_by_tile(const TileGrid& grid, SetupChunk& chunk) {
  const auto& binned = chunk.binned;
  std::vector<uint32_t>& start = chunk.tile_start;
  start.assign(std::size_t(grid.count()) + 1, 0);
  uint32_t run_tile = 0, run = 0;
  for (const auto& [tile, id] : binned) {
    if (tile != run_tile) {
      start[run_tile + 1] += run;
      run_tile = tile;
      run = 0;
    }
    ++run;
  }
  start[run_tile + 1] += run;
  for (int t = 0; t < grid.count(); ++t) start[t + 1] += start[t];
  chunk.tile_triangles.resize(binned.size());
  // start[t] serves as tile t's write position, then is shifted back.
  uint32_t* out = chunk.tile_triangles.data();
  uint32_t at = start[0];
  run_tile = 0;
  for (const auto& [tile, id] : binned) {
    if (tile != run_tile) {
      start[run_tile] = at;
      run_tile = tile;
      at = start[tile];
    }
    out[at++] = id;
  }
  start[run_tile] = at;
  for (int t = grid.count(); t > 0; --t) start[t] = start[t - 1];
  start[0] = 0;
}

void setup_chunk(const std::vector<Draw>& draws, const ChunkRange& range, uint32_t draw_index,
                 const ScreenVertices& screen, const ClipPlanes& planes, Viewport viewport,
                 const TileGrid& grid, bool cull_back_faces, RasterLanes lanes, SetupChunk& chunk) {
  const Draw& draw = draws[range.draw];
  const bool double_sided = draw.material->double_sided || !cull_back_faces;
  chunk.clear();
  chunk.draw = draw_index;
  chunk.blended = draw.material->alpha_mode == AlphaMode::blend;
  auto& binned = chunk.binned;
  // Keeps a set-up triangle and bins it to the tiles its box touches.
  auto keep = [&](SetupTriangle& t, const SampleBox& box, uint32_t face) {
    t.face_and_side |= face;
    // The tile indices below count tile_start[], sized for the grid.
    ILLUM_ASSERT(box.min_x >= 0 && box.min_y >= 0 && box.max_x < viewport.width &&
                     box.max_y < viewport.height && !box.empty() &&
                     face < SetupTriangle::kBackFacing,
                 "setup_triangle keeps the sample box inside the viewport; a mesh has fewer "
                 "than 2^31 faces");
    uint32_t id = uint32_t(chunk.triangles.size());
    chunk.triangles.push_back(t);
    // The box is inside the viewport: unsigned division is a shift.
    const unsigned tx_begin = unsigned(box.min_x) / kTileSize,
                   tx_end = unsigned(box.max_x) / kTileSize;
    const unsigned ty_begin = unsigned(box.min_y) / kTileSize,
                   ty_end = unsigned(box.max_y) / kTileSize;
    for (unsigned ty = ty_begin; ty <= ty_end; ++ty)
      for (unsigned tx = tx_begin; tx <= tx_end; ++tx)
        binned.push_back({ty * unsigned(grid.tiles_x) + tx, id});
  };
  auto emit = [&](const auto& vertices, const uint32_t(&refs)[3], uint32_t face) {
    SetupTriangle t;
    SampleBox box;
    if (setup_triangle(vertices, refs, double_sided, viewport, t, box)) keep(t, box, face);
  };
  auto set_up_one = [&](std::size_t f) {
    const uint32_t* idx = draw.triangle(f);
    const unsigned ca = screen.outcodes[idx[0]], cb = screen.outcodes[idx[1]],
                   cc = screen.outcodes[idx[2]];
    if (ca & cb & cc) return;  // wholly outside one plane
    if ((ca | cb | cc) == 0) {
      // Most triangles of a closed mesh that are culled face away: tested
      // before anything is copied.
      const int64_t area = twice_signed_area(screen.vertices[idx[0]], screen.vertices[idx[1]],
                                             screen.vertices[idx[2]]);
      if (culled_by_area(area, double_sided)) return;
      const uint32_t refs[3] = {idx[0], idx[1], idx[2]};
      const ScreenVertex v[3] = {screen.vertices[idx[0]], screen.vertices[idx[1]],
                                 screen.vertices[idx[2]]};
      SetupTriangle t;
      SampleBox box;
      if (setup_unculled_triangle(v, refs, area, viewport, t, box)) keep(t, box, uint32_t(f));
      return;
    }
    ClipVertex polygon[kMaxClippedVertices];
    int n = clip_triangle(draw.vertex(idx[0]), draw.vertex(idx[1]), draw.vertex(idx[2]), planes,
                          polygon);
    if (n == 0) return;
    const uint32_t base = uint32_t(chunk.clipped_vertices.size()) | kClippedVertex;
    for (int i = 0; i < n; ++i) chunk.clipped_vertices.push_back(polygon[i]);
    for (int i = 1; i + 1 < n; ++i) {
      const Vec4 piece[3] = {polygon[0].clip, polygon[i].clip, polygon[i + 1].clip};
      const uint32_t refs[3] = {base, base + uint32_t(i), base + uint32_t(i) + 1};
      emit(piece, refs, uint32_t(f));
    }
  };
  // In groups of 16 (the range starts at a cluster, whose size they divide).
  SetUpSixteen sixteen;
  for (std::size_t f = range.begin; f < range.end;) {
    // Clusters culled before vertex processing, whole (cull/cluster_cull.h).
    if (f % kClusterTriangles == 0 && draw.culling &&
        !draw.culling->cluster_drawn(f / kClusterTriangles)) {
      f += kClusterTriangles;
      continue;
    }
    const std::size_t group_end = std::min(range.end, f + kSetupLanes);
    if (lanes == RasterLanes::avx512 && group_end - f == kSetupLanes &&
        set_up_sixteen(draw.triangle(f), screen, double_sided, viewport, sixteen)) {
      for (unsigned kept = sixteen.kept; kept; kept &= kept - 1) {
        const int j = __builtin_ctz(kept);
        keep(sixteen.triangles[j], sixteen.box(j), uint32_t(f) + uint32_t(j));
      }
    } else {
      for (std::size_t g = f; g < group_end; ++g) set_up_one(g);
    }
    f = group_end;
  }
  sort_by_tile(grid, chunk);
}

// Draw d's alpha: opacity times its opacity map, read at level 0.
AlphaTest alpha_of(const Draw& draw) {
  const Material& m = *draw.material;
  AlphaTest test;
  test.draw = &draw;
  test.map = m.opacity_map ? &m.opacity_map : nullptr;
  test.opacity = m.opacity;
  test.cutoff = m.alpha_cutoff;
  if (test.map) {
    test.base_level = m.opacity_map.sampler;
    if (test.base_level.filter == TextureFilter::trilinear)
      test.base_level.filter = TextureFilter::bilinear;
  }
  return test;
}

// The alpha test of each masked draw. A mask whose alpha cannot fall below
// the cutoff (no map, opacity at or above it) tests nothing. And, outside
// depth-only passes, each blended draw's alpha.
void find_alpha_tests(const std::vector<Draw>& draws, bool depth_only,
                      std::vector<AlphaTest>& tests, std::vector<AlphaTest>& blends) {
  tests.clear();
  blends.clear();
  for (std::size_t d = 0; d < draws.size(); ++d) {
    const Material& m = *draws[d].material;
    if (m.alpha_mode == AlphaMode::blend && !depth_only) {
      blends.resize(draws.size());
      blends[d] = alpha_of(draws[d]);
    }
    if (m.alpha_mode != AlphaMode::mask || (!m.opacity_map && m.opacity >= m.alpha_cutoff))
      continue;
    tests.resize(draws.size());
    tests[d] = alpha_of(draws[d]);
  }
}

}  // namespace

void SetupChunk::clear() {
  triangles.clear();
  clipped_vertices.clear();
  binned.clear();
}

void setup_frame(const std::vector<Draw>& draws, const RasterPass& pass, ThreadPool& pool,
                 SetupFrame& out, RasterLanes lanes) {
  out.viewport = {pass.sample_width(), pass.sample_height()};
  out.grid = TileGrid::covering(out.viewport);
  out.depth_bias = pass.depth_bias;
  out.depth_slope_bias = pass.depth_slope_bias;
  out.record_slopes = pass.depth_only;
  find_alpha_tests(draws, pass.depth_only, out.alpha_tests, out.blend_alphas);
  // The guard band keeps |screen coordinate| <= kMaxScreenCoordinate.
  int side = std::max(out.viewport.width, out.viewport.height);
  ClipPlanes planes{float(2 * kMaxScreenCoordinate / side - 1)};

  // The viewport transform once per vertex.
  out.screen.resize(draws.size());
  std::vector<ChunkRange> vertex_ranges;
  for (std::size_t d = 0; d < draws.size(); ++d) {
    const std::size_t n =
        skipped_in_pass(*draws[d].material, pass.depth_only) ? 0 : draws[d].clip.size();
    out.screen[d].vertices.resize(n);
    out.screen[d].outcodes.resize(n + kOutcodePadding);
    for (std::size_t b = 0; b < n; b += kVerticesPerItem)
      vertex_ranges.push_back({d, b, std::min(n, b + kVerticesPerItem)});
  }
  pool.parallel_for(vertex_ranges.size(), [&](std::size_t i, int) {
    const ChunkRange& r = vertex_ranges[i];
    const std::vector<Vec4>& clip = draws[r.draw].clip;
    const DrawCulling* culling = draws[r.draw].culling;
    ScreenVertices& screen = out.screen[r.draw];
    for (std::size_t b = r.begin; b < r.end; b += kVertexBlock) {
      if (culling && !culling->block_used(b / kVertexBlock)) continue;
      screen_vertex_lanes(&clip[b], std::min(r.end, b + kVertexBlock) - b, planes, out.viewport,
                          &screen.outcodes[b], &screen.vertices[b]);
    }
  });

  std::vector<ChunkRange> ranges;
  for (std::size_t d = 0; d < draws.size(); ++d)
    for (std::size_t b = 0;
         !skipped_in_pass(*draws[d].material, pass.depth_only) && b < draws[d].triangle_count();
         b += kTrianglesPerChunk)
      ranges.push_back({d, b, std::min(draws[d].triangle_count(), b + kTrianglesPerChunk)});
  out.chunks.resize(ranges.size());
  pool.parallel_for(ranges.size(), [&](std::size_t i, int) {
    setup_chunk(draws, ranges[i], uint32_t(ranges[i].draw), out.screen[ranges[i].draw], planes,
                out.viewport, out.grid, pass.cull_back_faces, lanes, out.chunks[i]);
  });
}

}  // namespace illum
