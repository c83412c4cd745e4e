#include "raster/rasterizer.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <type_traits>

#include "core/assert.h"
#include "core/avx512.h"
#include "setup/triangle_lanes.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace illum {

void TileBuffer::reset(int tile_x, int tile_y, Viewport viewport, bool with_ids) {
  x0 = tile_x * kTileSize;
  y0 = tile_y * kTileSize;
  width = std::min(kTileSize, viewport.width - x0);
  height = std::min(kTileSize, viewport.height - y0);
  std::fill(std::begin(depth), std::end(depth), 1.0f);  // glClearDepth(1)
  if (with_ids) std::fill(std::begin(triangle), std::end(triangle), kNoTriangle);
  // `slope` needs no clearing: where no triangle is drawn the depth is 1, and
  // no compare against it can fail whatever slope it is given.
}

namespace {

// The affine depth plane through the three snapped vertices, from the
// walk's first sample: z = z_origin + dz/dx (x - x_begin) + dz/dy (y - y_begin).
struct DepthPlane {
  double dzdx, dzdy, slope, z_origin;
  // Row dy of the walk, and the clamped depth dx samples along it.
  double row(int dy) const { return z_origin + dzdy * dy; }
  float at_row(double z_row, int dx) const {
    return std::clamp(float(z_row + dzdx * dx), 0.0f, 1.0f);
  }
};

// (px, py) is the fixed-point centre of the walk's first sample.
[[gnu::always_inline]] inline DepthPlane depth_plane(const SetupTriangle& t, int64_t px, int64_t py,
                                                     float depth_bias, float depth_slope_bias) {
  DepthPlane p;
  const double area = double(t.area());
  const double e1x = double(t.x[1] - t.x[0]), e1y = double(t.y[1] - t.y[0]);
  const double e2x = double(t.x[2] - t.x[0]), e2y = double(t.y[2] - t.y[0]);
  const double dz1 = double(t.z[1]) - t.z[0], dz2 = double(t.z[2]) - t.z[0];
  p.dzdx = (dz1 * e2y - dz2 * e1y) / area * double(kSubpixelOne);
  p.dzdy = (dz2 * e1x - dz1 * e2x) / area * double(kSubpixelOne);
  p.slope = std::max(std::abs(p.dzdx), std::abs(p.dzdy));
  const double offset = depth_bias + depth_slope_bias * p.slope;
  p.z_origin = t.z[0] + offset +
               (p.dzdx * double(px - t.x[0]) + p.dzdy * double(py - t.y[0])) / double(kSubpixelOne);
  return p;
}

// The part of a triangle's sample box inside the tile.
struct SampleSpan {
  int x_begin, x_end, y_begin, y_end;
  bool empty() const { return x_begin > x_end || y_begin > y_end; }
  int64_t first_x() const { return sample_centre(x_begin); }
  int64_t first_y() const { return sample_centre(y_begin); }
};

inline SampleSpan span_in_tile(const SetupTriangle& t, const TileBuffer& tile) {
  // The tile is inside the viewport: clamping to it clamps to both.
  const SampleBox box = t.box();
  return {std::max(box.min_x, tile.x0), std::min(box.max_x, tile.x0 + tile.width - 1),
          std::max(box.min_y, tile.y0), std::min(box.max_y, tile.y0 + tile.height - 1)};
}

// The integer edge functions at the span's first sample and their constant
// steps to the next sample right and down (edge functions are affine).
struct EdgeWalk {
  int64_t row[3], step_x[3], step_y[3];
};

inline EdgeWalk edge_walk(const SetupTriangle& t, const SampleSpan& s) {
  EdgeWalk w;
  for (int i = 0; i < 3; ++i) {
    int a = (i + 1) % 3, b = (i + 2) % 3;
    w.row[i] = t.edge(i, s.first_x(), s.first_y()) + t.edge_bias(i);
    w.step_x[i] = -int64_t(t.y[b] - t.y[a]) * kSubpixelOne;
    w.step_y[i] = int64_t(t.x[b] - t.x[a]) * kSubpixelOne;
  }
  return w;
}

// The three edge functions of one sample in the lanes of a vector, the
// fourth lane 0 or more (GCC's vector extension: SSE2 on x86, simd128 in
// WebAssembly).
using EdgeLanes = int32_t __attribute__((vector_size(16)));

struct LaneWalk {
  EdgeLanes row, step_x, step_y;
};

// edge_walk in 32-bit lanes, when every edge is shorter than 2^14
// subpixels (64 samples) each way; false otherwise. An edge function is
// dx (py - y_a) - dy (px - x_a): every sample of the span is within
// 2^14 + 2^8 of each vertex, so each term is below 2^28.1 and the edge
// functions of the whole span below 2^30 (the same integers as edge_walk's).
inline bool lane_walk(const SetupTriangle& t, const SampleSpan& s, LaneWalk& w) {
  EdgeLanes x, y;  // x[0..2] and y[0..2], then the next field
  static_assert(offsetof(SetupTriangle, y) == offsetof(SetupTriangle, x) + 12 &&
                offsetof(SetupTriangle, z) == offsetof(SetupTriangle, y) + 12);
  std::memcpy(&x, t.x, sizeof x);
  std::memcpy(&y, t.y, sizeof y);
  // Edge i runs from vertex a = i + 1 to b = i + 2; lane 3 is made 0.
  const EdgeLanes first_three = {-1, -1, -1, 0};
  const EdgeLanes xa = __builtin_shufflevector(x, x, 1, 2, 0, 3);
  const EdgeLanes ya = __builtin_shufflevector(y, y, 1, 2, 0, 3);
  const EdgeLanes dx = (__builtin_shufflevector(x, x, 2, 0, 1, 3) - xa) & first_three;
  const EdgeLanes dy = (__builtin_shufflevector(y, y, 2, 0, 1, 3) - ya) & first_three;
  const EdgeLanes limit = EdgeLanes{} + (1 << 14);
  const EdgeLanes too_long = (dx >= limit) | (dx <= -limit) | (dy >= limit) | (dy <= -limit);
  if (too_long[0] | too_long[1] | too_long[2]) return false;
  // SetupTriangle::edge_bias in lanes: 0 for a top or left edge, else -1.
  const EdgeLanes zero{};
  const EdgeLanes top_left = (dy < zero) | ((dy == zero) & (dx > zero));
  const EdgeLanes bias = ~top_left & first_three;
  const int32_t px = int32_t(s.first_x()), py = int32_t(s.first_y());
  w.row = dx * (py - ya) - dy * (px - xa) + bias;
  w.step_x = -dy * int32_t(kSubpixelOne);
  w.step_y = dx * int32_t(kSubpixelOne);
  return true;
}

// Bit j set where lane j is negative.
inline unsigned negative_lanes(EdgeLanes e) {
#if defined(__SSE2__)
  return unsigned(_mm_movemask_ps(_mm_castsi128_ps(__m128i(e))));
#else
  return unsigned(e[0] < 0) | unsigned(e[1] < 0) << 1 | unsigned(e[2] < 0) << 2 |
         unsigned(e[3] < 0) << 3;
#endif
}

// The `keep` of opaque triangles: every sample that passes the depth test
// is drawn, which lets a row's samples be tested four at a time.
struct KeepAll {
  bool operator()(int, int) const { return true; }
};

// The depth test and write of a covered sample; `keep(sx, sy)` decides, for a
// sample that passes, whether it is drawn (the alpha test) before any write.
// A depth-only pass's walk in blocks leaves the ids (`write_ids` false).
template <class Keep>
[[gnu::always_inline]] inline void draw_sample(int x, int y, float z, uint32_t id, float slope,
                                               bool record_slope, TileBuffer& tile, Keep&& keep,
                                               bool write_ids = true) {
  const int i = (y - tile.y0) * kTileSize + x - tile.x0;
  if constexpr (std::is_same_v<std::decay_t<Keep>, KeepAll>) {
    // Selects rather than branches: whether a sample of a detailed mesh is
    // in front is as hard to guess as whether it is covered.
    const float old_depth = tile.depth[i];
    const bool nearer = z < old_depth;
    tile.depth[i] = nearer ? z : old_depth;
    if (write_ids) tile.triangle[i] = nearer ? id : tile.triangle[i];
    if (record_slope) tile.slope[i] = nearer ? slope : tile.slope[i];
  } else if (z < tile.depth[i] && keep(x, y)) {
    tile.depth[i] = z;
    tile.triangle[i] = id;
    if (record_slope) tile.slope[i] = slope;
  }
}

// The walk of a triangle with a lane_walk: the three edge functions step
// together in one vector, and one sign test covers them. (The depth plane
// is computed first even for a triangle that covers no sample of the
// tile: waiting for the first covered sample saved instructions but put
// its divisions in the walk's chain, and took longer.)
template <class Keep>
[[gnu::always_inline]] inline void rasterize_in_lanes(const SetupTriangle& t, const SampleSpan& s,
                                                      LaneWalk w, uint32_t id, TileBuffer& tile,
                                                      float depth_bias, float depth_slope_bias,
                                                      bool record_slope, Keep&& keep) {
  const DepthPlane plane = depth_plane(t, s.first_x(), s.first_y(), depth_bias, depth_slope_bias);
  for (int y = s.y_begin; y <= s.y_end; ++y, w.row += w.step_y) {
    EdgeLanes e = w.row;
    for (int x = s.x_begin; x <= s.x_end; ++x, e += w.step_x) {
      if (negative_lanes(e)) continue;
      draw_sample(x, y, plane.at_row(plane.row(y - s.y_begin), x - s.x_begin), id,
                  float(plane.slope), record_slope, tile, keep);
    }
  }
}

#if ILLUM_HAS_AVX512_PATHS

// From this many covered samples of a block on, draw_block tests them.
constexpr int kBlockLanesFrom = 4;

// The covered samples of the block at (bx, by), bit 4 r + c for the
// sample c right and r down, depth-tested and drawn in lanes: each lane's
// depth is draw_sample's (the same double products and sums, rounded to
// float and clamped as std::clamp does), and masked loads and stores
// touch only the covered samples, which are inside the tile.
// One row of draw_block: the samples of `lanes` at index i on.
ILLUM_AVX512 inline void draw_block_row(__mmask8 lanes, int i, __m128 z, uint32_t id, float slope,
                                        bool record_slope, bool write_ids, TileBuffer& tile) {
  if (!lanes) return;
  const __m128 old_depth = _mm_maskz_loadu_ps(lanes, &tile.depth[i]);
  const __mmask8 nearer = _mm_mask_cmp_ps_mask(lanes, z, old_depth, _CMP_LT_OQ);
  _mm_mask_storeu_ps(&tile.depth[i], nearer, z);
  if (write_ids) _mm_mask_storeu_epi32(&tile.triangle[i], nearer, _mm_set1_epi32(int(id)));
  if (record_slope) _mm_mask_storeu_ps(&tile.slope[i], nearer, _mm_set1_ps(slope));
}

// The depths of rows dy and dy + 1 of a block, 4 samples each, as
// draw_sample has them (the masked forms of the intrinsics: GCC 12 warns
// of the others' undefined lanes).
ILLUM_AVX512 inline __m256 block_depths(const DepthPlane& plane, int dy, __m512d dx) {
  const __m512d z_row =
      _mm512_mask_blend_pd(0xf0, _mm512_set1_pd(plane.row(dy)), _mm512_set1_pd(plane.row(dy + 1)));
  __m256 z = _mm512_maskz_cvtpd_ps(
      0xff, _mm512_add_pd(z_row, _mm512_mul_pd(_mm512_set1_pd(plane.dzdx), dx)));
  const __m256 zero = _mm256_setzero_ps(), one = _mm256_set1_ps(1);
  z = _mm256_mask_blend_ps(_mm256_cmp_ps_mask(z, zero, _CMP_LT_OQ), z, zero);
  return _mm256_mask_blend_ps(_mm256_cmp_ps_mask(one, z, _CMP_LT_OQ), z, one);
}

ILLUM_AVX512 inline void draw_block(int bx, int by, unsigned covered, const SampleSpan& s,
                                    const DepthPlane& plane, uint32_t id, bool record_slope,
                                    bool write_ids, TileBuffer& tile) {
  const __m512d dx =
      _mm512_add_pd(_mm512_set_pd(3, 2, 1, 0, 3, 2, 1, 0), _mm512_set1_pd(double(bx - s.x_begin)));
  const int dy = by - s.y_begin;
  const __m256 upper = block_depths(plane, dy, dx), lower = block_depths(plane, dy + 2, dx);
  const float slope = float(plane.slope);
  const int i = (by - tile.y0) * kTileSize + bx - tile.x0;
  const __m128 rows[4] = {_mm256_castps256_ps128(upper), _mm256_extractf128_ps(upper, 1),
                          _mm256_castps256_ps128(lower), _mm256_extractf128_ps(lower, 1)};
  for (int r = 0; r < 4; ++r)
    draw_block_row(__mmask8((covered >> (4 * r)) & 15u), i + r * kTileSize, rows[r], id, slope,
                   record_slope, write_ids, tile);
}

// A triangle's edge functions at its span's first sample and their steps
// to the next sample right and down, as lane_walk has them: from a
// LaneWalk, or from lane j of a TriangleLanes.
struct BlockEdges {
  int32_t row[3], step_x[3], step_y[3];
};

// The walk of a triangle with a lane_walk in blocks of 4 x 4 samples, one
// AVX-512 vector of 16 lanes an edge (lane 4 r + c for the sample c right
// and r down of the block's first): the coverage of a block is three ors
// and one compare, without a branch. Most triangles of a detailed mesh are
// one block; the sample-at-a-time walk guesses wrong about once a sample.
template <class Keep>
[[gnu::always_inline]] ILLUM_AVX512 inline void walk_blocks(const SampleSpan& s,
                                                            const BlockEdges& w,
                                                            const DepthPlane& plane, uint32_t id,
                                                            TileBuffer& tile, bool record_slope,
                                                            bool write_ids, Keep&& keep) {
  const __m512i column = _mm512_set_epi32(3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0, 3, 2, 1, 0);
  const __m512i row = _mm512_set_epi32(3, 3, 3, 3, 2, 2, 2, 2, 1, 1, 1, 1, 0, 0, 0, 0);
  __m512i first[3], block_x[3], block_y[3];
  for (int i = 0; i < 3; ++i) {
    const __m512i step_x = _mm512_set1_epi32(w.step_x[i]), step_y = _mm512_set1_epi32(w.step_y[i]);
    first[i] = _mm512_add_epi32(
        _mm512_set1_epi32(w.row[i]),
        _mm512_add_epi32(_mm512_mullo_epi32(step_x, column), _mm512_mullo_epi32(step_y, row)));
    block_x[i] = _mm512_set1_epi32(4 * w.step_x[i]);
    block_y[i] = _mm512_set1_epi32(4 * w.step_y[i]);
  }
  for (int by = s.y_begin; by <= s.y_end; by += 4) {
    const unsigned rows = s.y_end - by >= 3 ? 0xffffu : (1u << (4 * (s.y_end - by + 1))) - 1;
    __m512i e[3] = {first[0], first[1], first[2]};
    for (int bx = s.x_begin; bx <= s.x_end; bx += 4) {
      const unsigned columns = s.x_end - bx >= 3 ? 15u : (1u << (s.x_end - bx + 1)) - 1;
      const __m512i any = _mm512_or_si512(_mm512_or_si512(e[0], e[1]), e[2]);
      unsigned covered = unsigned(_mm512_movepi32_mask(any)) ^ 0xffffu;
      covered &= rows & (columns * 0x1111u);
      if constexpr (std::is_same_v<std::decay_t<Keep>, KeepAll>) {
        // A block of many covered samples (a triangle of a coarse mesh)
        // is depth-tested in lanes; a tiny triangle's one or two a sample
        // at a time, where the lanes would cost more than they save.
        if (__builtin_popcount(covered) >= kBlockLanesFrom) {
          draw_block(bx, by, covered, s, plane, id, record_slope, write_ids, tile);
          covered = 0;
        }
      }
      for (; covered; covered &= covered - 1) {
        const int bit = __builtin_ctz(covered), x = bx + (bit & 3), y = by + (bit >> 2);
        draw_sample(x, y, plane.at_row(plane.row(y - s.y_begin), x - s.x_begin), id,
                    float(plane.slope), record_slope, tile, keep, write_ids);
      }
      for (int i = 0; i < 3; ++i) e[i] = _mm512_add_epi32(e[i], block_x[i]);
    }
    for (int i = 0; i < 3; ++i) first[i] = _mm512_add_epi32(first[i], block_y[i]);
  }
}

template <class Keep>
[[gnu::always_inline]] ILLUM_AVX512 inline void rasterize_in_blocks(
    const SetupTriangle& t, const SampleSpan& s, const LaneWalk& w, uint32_t id, TileBuffer& tile,
    float depth_bias, float depth_slope_bias, bool record_slope, Keep&& keep) {
  BlockEdges edges;
  for (int i = 0; i < 3; ++i) {
    edges.row[i] = w.row[i];
    edges.step_x[i] = w.step_x[i];
    edges.step_y[i] = w.step_y[i];
  }
  const DepthPlane plane = depth_plane(t, s.first_x(), s.first_y(), depth_bias, depth_slope_bias);
  walk_blocks(s, edges, plane, id, tile, record_slope, /*write_ids=*/true, keep);
}
#endif

using FloatLanes = float __attribute__((vector_size(16)));
using DoubleLanes = double __attribute__((vector_size(32)));

// a where the mask's lane is all ones, b where it is 0 (a comparison's lanes).
template <class V>
inline V select(EdgeLanes mask, V a, V b) {
  return std::bit_cast<V>((mask & std::bit_cast<EdgeLanes>(a)) |
                          (~mask & std::bit_cast<EdgeLanes>(b)));
}

// Samples x_first..x_last of row y, all inside the triangle. The depths are
// the scalar path's: the same double products and sums per lane, rounded
// to float and clamped as std::clamp does; blending the old values into
// the lanes that fail the test stores what a sample at a time leaves.
template <class Keep>
[[gnu::always_inline]] inline void draw_span(int x_first, int x_last, int y, const SampleSpan& s,
                                             const DepthPlane& plane, uint32_t id,
                                             bool record_slope, TileBuffer& tile, Keep&& keep) {
  const double z_row = plane.row(y - s.y_begin);
  int x = x_first;
  if constexpr (std::is_same_v<std::decay_t<Keep>, KeepAll>) {
    const int row_start = (y - tile.y0) * kTileSize - tile.x0;
    const float slope = float(plane.slope);
    const EdgeLanes ids = EdgeLanes{} + int32_t(id);
    DoubleLanes dx = DoubleLanes{0, 1, 2, 3} + double(x - s.x_begin);
    for (; x + 3 <= x_last; x += 4, dx += 4) {
      FloatLanes z = __builtin_convertvector(z_row + plane.dzdx * dx, FloatLanes);
      z = select(z < FloatLanes{}, FloatLanes{}, z);
      z = select(FloatLanes{} + 1 < z, FloatLanes{} + 1, z);
      float* depth = &tile.depth[row_start + x];
      uint32_t* visible = &tile.triangle[row_start + x];
      FloatLanes old_depth;
      EdgeLanes old_ids;
      std::memcpy(&old_depth, depth, sizeof old_depth);
      std::memcpy(&old_ids, visible, sizeof old_ids);
      const EdgeLanes nearer = z < old_depth;
      const FloatLanes new_depth = select(nearer, z, old_depth);
      const EdgeLanes new_ids = select(nearer, ids, old_ids);
      std::memcpy(depth, &new_depth, sizeof new_depth);
      std::memcpy(visible, &new_ids, sizeof new_ids);
      if (record_slope) {
        float* slopes = &tile.slope[row_start + x];
        FloatLanes old_slopes;
        std::memcpy(&old_slopes, slopes, sizeof old_slopes);
        const FloatLanes new_slopes = select(nearer, FloatLanes{} + slope, old_slopes);
        std::memcpy(slopes, &new_slopes, sizeof new_slopes);
      }
    }
  }
  for (; x <= x_last; ++x)
    draw_sample(x, y, plane.at_row(z_row, x - s.x_begin), id, float(plane.slope), record_slope,
                tile, keep);
}

// Narrows [k_first, k_last], samples of a row counted from its first, to
// those where the edge function r + k step is not negative; exact in 64-bit
// integers (|r| < 2^60, |step| < 2^38). A row the edge leaves whole costs
// no division.
inline void clip_to_edge(int64_t r, int64_t step, int& k_first, int& k_last) {
  if (step > 0) {
    if (r + k_first * step < 0) {
      const int64_t first = (-r + step - 1) / step;  // ceil(-r / step), r < 0
      k_first = int(std::min<int64_t>(first, int64_t(k_last) + 1));
    }
  } else if (step < 0) {
    if (r < 0) {
      k_last = -1;
    } else if (r + k_last * step < 0) {
      k_last = int(r / -step);  // floor(r / -step): both are positive
    }
  } else if (r < 0) {
    k_last = -1;
  }
}

// Scan-converts t into the tile: in lanes when its edge functions fit them;
// otherwise, a large triangle, row by row, each row's covered samples
// found from the three edge functions (a triangle is convex: one run per
// row) and drawn as a span.
template <class Keep>
[[gnu::always_inline]] inline void rasterize_samples(const SetupTriangle& t, uint32_t id,
                                                     TileBuffer& tile, float depth_bias,
                                                     float depth_slope_bias, bool record_slope,
                                                     Keep&& keep) {
  const SampleSpan s = span_in_tile(t, tile);
  if (s.empty()) return;
  if (LaneWalk lanes; lane_walk(t, s, lanes)) {
    rasterize_in_lanes(t, s, lanes, id, tile, depth_bias, depth_slope_bias, record_slope, keep);
    return;
  }
  const EdgeWalk w = edge_walk(t, s);
  const DepthPlane plane = depth_plane(t, s.first_x(), s.first_y(), depth_bias, depth_slope_bias);
  int64_t row[3] = {w.row[0], w.row[1], w.row[2]};
  for (int y = s.y_begin; y <= s.y_end; ++y) {
    int k_first = 0, k_last = s.x_end - s.x_begin;
    for (int i = 0; i < 3 && k_first <= k_last; ++i)
      clip_to_edge(row[i], w.step_x[i], k_first, k_last);
    if (k_first <= k_last)
      draw_span(s.x_begin + k_first, s.x_begin + k_last, y, s, plane, id, record_slope, tile, keep);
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

#if ILLUM_HAS_AVX512_PATHS
// rasterize_samples with the small triangles' walk in blocks.
ILLUM_AVX512 void rasterize_avx512(const SetupTriangle& t, uint32_t id, TileBuffer& tile,
                                   float depth_bias, float depth_slope_bias, bool record_slope) {
  const SampleSpan s = span_in_tile(t, tile);
  if (s.empty()) return;
  if (LaneWalk lanes; lane_walk(t, s, lanes))
    rasterize_in_blocks(t, s, lanes, id, tile, depth_bias, depth_slope_bias, record_slope,
                        KeepAll{});
  else
    rasterize_samples(t, id, tile, depth_bias, depth_slope_bias, record_slope, KeepAll{});
}

ILLUM_AVX512_WARNINGS_OFF

// Sixteen triangles of a tile's list as rasterize_avx512 finds them before
// its walk (the span in the tile, lane_walk's edge functions, the depth
// plane), lane j the list's j-th: computed in the lanes of vectors with
// the same integer and double operations as one triangle's call, in the
// same order, so that each lane holds that call's values. One triangle at a
// time, these were a chain of about a hundred scalar instructions and a
// division per triangle, most of a tiny triangle's cost.
constexpr int kTriangleLanes = 16;

struct alignas(64) TriangleLanes {
  int32_t x_begin[kTriangleLanes], x_end[kTriangleLanes];
  int32_t y_begin[kTriangleLanes], y_end[kTriangleLanes];
  int32_t row[3][kTriangleLanes], step_x[3][kTriangleLanes], step_y[3][kTriangleLanes];
  double dzdx[kTriangleLanes], dzdy[kTriangleLanes], slope[kTriangleLanes];
  double z_origin[kTriangleLanes];
  unsigned drawn;      // bit j: lane j's span in the tile is not empty
  unsigned in_blocks;  // bit j: and lane_walk holds for it (walk_blocks)

  BlockEdges edges(int j) const {
    BlockEdges e;
    for (int i = 0; i < 3; ++i) {
      e.row[i] = row[i][j];
      e.step_x[i] = step_x[i][j];
      e.step_y[i] = step_y[i][j];
    }
    return e;
  }
  SampleSpan span(int j) const { return {x_begin[j], x_end[j], y_begin[j], y_end[j]}; }
  DepthPlane plane(int j) const { return {dzdx[j], dzdy[j], slope[j], z_origin[j]}; }
};

// The vertices of the triangles named by ids[0..count), gathered.
struct VertexLanes {
  __m512i x[3], y[3];
  __m512 z[3];
};

ILLUM_AVX512 inline VertexLanes gather_vertices(const SetupTriangle* triangles, const uint32_t* ids,
                                                __mmask16 valid) {
  static_assert(sizeof(SetupTriangle) == 16 * sizeof(int32_t) && offsetof(SetupTriangle, x) == 0 &&
                offsetof(SetupTriangle, y) == 12 && offsetof(SetupTriangle, z) == 24);
  const __m512i index = _mm512_slli_epi32(_mm512_maskz_loadu_epi32(valid, ids), 4);
  const int32_t* base = reinterpret_cast<const int32_t*>(triangles);
  VertexLanes v;
  for (int i = 0; i < 3; ++i) {
    v.x[i] = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), valid, index, base + i, 4);
    v.y[i] = _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), valid, index, base + 3 + i, 4);
    v.z[i] = _mm512_mask_i32gather_ps(_mm512_setzero_ps(), valid, index, base + 6 + i, 4);
  }
  return v;
}

// The fixed-point centre of sample i (sample_centre).
ILLUM_AVX512 inline __m512i centres(__m512i i) {
  return _mm512_add_epi32(_mm512_slli_epi32(i, kSubpixelBits),
                          _mm512_set1_epi32(int32_t(kSubpixelHalf)));
}

// TriangleLanes' spans: SetupTriangle::box() clamped to the tile
// (span_in_tile).
ILLUM_AVX512 inline void spans_in_lanes(const VertexLanes& v, const TileBuffer& tile,
                                        __mmask16 valid, TriangleLanes& out) {
  const BoxLanes span =
      sample_boxes(v.x, v.y, tile.x0, tile.y0, tile.x0 + tile.width - 1, tile.y0 + tile.height - 1);
  _mm512_store_si512(out.x_begin, span.min_x);
  _mm512_store_si512(out.x_end, span.max_x);
  _mm512_store_si512(out.y_begin, span.min_y);
  _mm512_store_si512(out.y_end, span.max_y);
  out.drawn = valid & span.not_empty();
}

// TriangleLanes' edge functions at the spans' first samples (px, py):
// lane_walk's, lane by lane. Returns the lanes where an edge is too long
// for them.
ILLUM_AVX512 inline unsigned edges_in_lanes(const VertexLanes& v, __m512i px, __m512i py,
                                            TriangleLanes& out) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i limit = _mm512_set1_epi32(1 << 14), minus_limit = _mm512_set1_epi32(-(1 << 14));
  unsigned too_long = 0;
  for (int i = 0; i < 3; ++i) {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    const __m512i dx = _mm512_sub_epi32(v.x[b], v.x[a]), dy = _mm512_sub_epi32(v.y[b], v.y[a]);
    too_long |= _mm512_cmpge_epi32_mask(dx, limit) | _mm512_cmple_epi32_mask(dx, minus_limit) |
                _mm512_cmpge_epi32_mask(dy, limit) | _mm512_cmple_epi32_mask(dy, minus_limit);
    // SetupTriangle::edge_bias: 0 for a top or left edge, else -1.
    const __mmask16 top_left =
        __mmask16(_mm512_cmplt_epi32_mask(dy, zero) |
                  (_mm512_cmpeq_epi32_mask(dy, zero) & _mm512_cmpgt_epi32_mask(dx, zero)));
    const __m512i bias = _mm512_mask_mov_epi32(_mm512_set1_epi32(-1), top_left, zero);
    const __m512i row = _mm512_sub_epi32(_mm512_mullo_epi32(dx, _mm512_sub_epi32(py, v.y[a])),
                                         _mm512_mullo_epi32(dy, _mm512_sub_epi32(px, v.x[a])));
    _mm512_store_si512(out.row[i], _mm512_add_epi32(row, bias));
    _mm512_store_si512(out.step_x[i], _mm512_sub_epi32(zero, _mm512_slli_epi32(dy, kSubpixelBits)));
    _mm512_store_si512(out.step_y[i], _mm512_slli_epi32(dx, kSubpixelBits));
  }
  return too_long;
}

// Lanes 0-7 (half 0) or 8-15 (half 1) of a vector as doubles.
ILLUM_AVX512 inline __m512d doubles_of(__m512i lanes, int half) {
  return _mm512_cvtepi32_pd(half_of(lanes, half));
}
ILLUM_AVX512 inline __m512d doubles_of(__m512 lanes, int half) {
  return _mm512_cvtps_pd(half ? _mm512_extractf32x8_ps(lanes, 1) : _mm512_castps512_ps256(lanes));
}

// depth_plane for the 8 lanes of one half, from the spans' first samples.
ILLUM_AVX512 inline void depth_planes_in_lanes(const VertexLanes& v, __m512i px, __m512i py,
                                               int half, float depth_bias, float depth_slope_bias,
                                               TriangleLanes& out) {
  // SetupTriangle::area(), the same integer as twice_signed_area.
  const __m512d area = _mm512_cvtepi64_pd(twice_areas(v.x, v.y, half));
  const __m512d e1x = doubles_of(_mm512_sub_epi32(v.x[1], v.x[0]), half);
  const __m512d e1y = doubles_of(_mm512_sub_epi32(v.y[1], v.y[0]), half);
  const __m512d e2x = doubles_of(_mm512_sub_epi32(v.x[2], v.x[0]), half);
  const __m512d e2y = doubles_of(_mm512_sub_epi32(v.y[2], v.y[0]), half);
  const __m512d z0 = doubles_of(v.z[0], half);
  const __m512d dz1 = _mm512_sub_pd(doubles_of(v.z[1], half), z0);
  const __m512d dz2 = _mm512_sub_pd(doubles_of(v.z[2], half), z0);
  const __m512d one = _mm512_set1_pd(double(kSubpixelOne));
  const __m512d dzdx = _mm512_mul_pd(
      _mm512_div_pd(_mm512_sub_pd(_mm512_mul_pd(dz1, e2y), _mm512_mul_pd(dz2, e1y)), area), one);
  const __m512d dzdy = _mm512_mul_pd(
      _mm512_div_pd(_mm512_sub_pd(_mm512_mul_pd(dz2, e1x), _mm512_mul_pd(dz1, e2x)), area), one);
  // std::max(a, b) is b > a ? b : a, which max_pd(b, a) is, NaN included.
  const __m512d slope = _mm512_max_pd(_mm512_abs_pd(dzdy), _mm512_abs_pd(dzdx));
  const __m512d offset =
      _mm512_add_pd(_mm512_set1_pd(double(depth_bias)),
                    _mm512_mul_pd(_mm512_set1_pd(double(depth_slope_bias)), slope));
  const __m512d moved =
      _mm512_add_pd(_mm512_mul_pd(dzdx, doubles_of(_mm512_sub_epi32(px, v.x[0]), half)),
                    _mm512_mul_pd(dzdy, doubles_of(_mm512_sub_epi32(py, v.y[0]), half)));
  const __m512d z_origin = _mm512_add_pd(_mm512_add_pd(z0, offset), _mm512_div_pd(moved, one));
  const int at = 8 * half;
  _mm512_store_pd(out.dzdx + at, dzdx);
  _mm512_store_pd(out.dzdy + at, dzdy);
  _mm512_store_pd(out.slope + at, slope);
  _mm512_store_pd(out.z_origin + at, z_origin);
}

ILLUM_AVX512 inline void set_up_lanes(const SetupTriangle* triangles, const uint32_t* ids,
                                      int count, const TileBuffer& tile, float depth_bias,
                                      float depth_slope_bias, TriangleLanes& out) {
  const __mmask16 valid = __mmask16((1u << count) - 1u);
  const VertexLanes v = gather_vertices(triangles, ids, valid);
  spans_in_lanes(v, tile, valid, out);
  const __m512i px = centres(_mm512_load_si512(out.x_begin));
  const __m512i py = centres(_mm512_load_si512(out.y_begin));
  out.in_blocks = out.drawn & ~edges_in_lanes(v, px, py, out);
  depth_planes_in_lanes(v, px, py, 0, depth_bias, depth_slope_bias, out);
  if (count > 8) depth_planes_in_lanes(v, px, py, 1, depth_bias, depth_slope_bias, out);
}

// rasterize_avx512 of chunk.triangles[list[k]] for k in [begin, end) with
// ids first_id on, in order, set up 16 at a time; a depth-only pass's
// walks in blocks (`write_ids` false) leave the ids, which nothing reads.
ILLUM_AVX512 void rasterize_list_avx512(const SetupChunk& chunk, uint32_t begin, uint32_t end,
                                        uint32_t first_id, TileBuffer& tile, float depth_bias,
                                        float depth_slope_bias, bool record_slope, bool write_ids) {
  const SetupTriangle* triangles = chunk.triangles.data();
  const uint32_t* list = chunk.tile_triangles.data();
  TriangleLanes lanes;
  for (uint32_t k = begin; k < end; k += kTriangleLanes) {
    // The next sixteen are fetched while these are drawn.
    for (uint32_t n = k + kTriangleLanes; n < std::min(end, k + 2 * kTriangleLanes); ++n)
      __builtin_prefetch(&triangles[list[n]]);
    const int count = int(std::min<uint32_t>(kTriangleLanes, end - k));
    set_up_lanes(triangles, list + k, count, tile, depth_bias, depth_slope_bias, lanes);
    for (unsigned drawn = lanes.drawn; drawn; drawn &= drawn - 1) {
      const int j = __builtin_ctz(drawn);
      const uint32_t id = first_id + (k - begin) + uint32_t(j);
      if (lanes.in_blocks >> j & 1)
        walk_blocks(lanes.span(j), lanes.edges(j), lanes.plane(j), id, tile, record_slope,
                    write_ids, KeepAll{});
      else
        rasterize_samples(triangles[list[k + j]], id, tile, depth_bias, depth_slope_bias,
                          record_slope, KeepAll{});
    }
  }
}
ILLUM_AVX512_WARNINGS_ON
#endif

}  // namespace

void rasterize(const SetupTriangle& t, uint32_t id, TileBuffer& tile, float depth_bias,
               float depth_slope_bias, bool record_slope, RasterLanes lanes) {
#if ILLUM_HAS_AVX512_PATHS
  if (lanes == RasterLanes::avx512) {
    rasterize_avx512(t, id, tile, depth_bias, depth_slope_bias, record_slope);
    return;
  }
#endif
  (void)lanes;
  rasterize_samples(t, id, tile, depth_bias, depth_slope_bias, record_slope, KeepAll{});
}

void rasterize_masked(const SetupTriangle& t, uint32_t id, const AlphaTest& test,
                      const SetupChunk& chunk, TileBuffer& tile, float depth_bias,
                      float depth_slope_bias, bool record_slope) {
  rasterize_samples(t, id, tile, depth_bias, depth_slope_bias, record_slope, [&](int sx, int sy) {
    return !(alpha_at(test, t, chunk, sx, sy) < test.cutoff);
  });
}

void rasterize_tile(const SetupFrame& setup, int tile_x, int tile_y, TileBuffer& tile,
                    RasterLanes lanes) {
  ILLUM_ASSERT(
      tile_x >= 0 && tile_x < setup.grid.tiles_x && tile_y >= 0 && tile_y < setup.grid.tiles_y,
      "a tile of the frame's grid: t indexes every chunk's tile_start");
  const bool depth_only = setup.record_slopes;
  tile.reset(tile_x, tile_y, setup.viewport, !depth_only);
  tile.triangles.clear();
  const int t = tile_y * setup.grid.tiles_x + tile_x;
  const std::vector<SetupChunk>& chunks = setup.chunks;
  // The tile's list in each chunk, and the triangles it names, are cache
  // misses in a chain (start -> list -> triangle), met once per chunk and
  // tile. Fetched ahead in a pipeline: the start of the list two chunks on,
  // the head of the next chunk's list, the triangles a few places on.
  constexpr uint32_t kTrianglesAhead = 8;
  // A triangle is one aligned cache line.
  auto prefetch_triangle = [](const SetupTriangle& triangle) { __builtin_prefetch(&triangle); };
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
#if ILLUM_HAS_AVX512_PATHS
    if (!test && lanes == RasterLanes::avx512) {
      rasterize_list_avx512(chunk, begin, end, uint32_t(tile.triangles.size()), tile,
                            setup.depth_bias, setup.depth_slope_bias, setup.record_slopes,
                            !depth_only);
      if (!depth_only)
        for (uint32_t k = begin; k < end; ++k)
          tile.triangles.push_back({&chunk.triangles[chunk.tile_triangles[k]], &chunk});
      continue;
    }
#endif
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
                  setup.depth_slope_bias, setup.record_slopes, lanes);
      if (!depth_only) tile.triangles.push_back({&triangle, &chunk});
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
  const SampleSpan s = span_in_tile(t, tile);
  if (s.empty()) return;
  const EdgeWalk w = edge_walk(t, s);
  const DepthPlane plane = depth_plane(t, s.first_x(), s.first_y(), 0, 0);
  int64_t row[3] = {w.row[0], w.row[1], w.row[2]};
  for (int y = s.y_begin; y <= s.y_end; ++y) {
    int64_t e0 = row[0], e1 = row[1], e2 = row[2];
    const int row_start = (y - tile.y0) * kTileSize;
    const double z_row = plane.row(y - s.y_begin);
    for (int x = s.x_begin; x <= s.x_end; ++x) {
      if ((e0 | e1 | e2) >= 0) {
        const float z = plane.at_row(z_row, x - s.x_begin);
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
