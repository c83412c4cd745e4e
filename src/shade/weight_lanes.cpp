#include "shade/weight_lanes.h"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/simd_clones.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace illum {

namespace {

// The batch's triangle corners and sample centres, one lane a fragment:
// gathered once, so that the arithmetic below runs in vector lanes.
// Coordinates are within +-2^28 (kMaxScreenCoordinate in 1/256 units), so
// every difference below fits in 32 bits, as SetupTriangle::edge has them.
struct CornerLanes {
  int32_t x[3][kBatchSize], y[3][kBatchSize];
  int32_t px[kBatchSize], py[kBatchSize];
  float inv_w[3][kBatchSize];
};

#if defined(__SSE2__)
// A vertex's varyings as two rows of four: (px py pz nx), (ny nz u v).
static_assert(sizeof(SurfaceVaryings) == 32 && offsetof(SurfaceVaryings, world_normal) == 12);

// The rows a triangle's corners start at (x0 x1 x2 y0, y1 y2 z0 z1,
// inv_w0 inv_w1 inv_w2 vertex[0]), read as four lanes each.
static_assert(offsetof(SetupTriangle, y) == offsetof(SetupTriangle, x) + 12);
static_assert(offsetof(SetupTriangle, y) + 20 <= sizeof(SetupTriangle));
static_assert(offsetof(SetupTriangle, inv_w) + 16 <= sizeof(SetupTriangle));
static_assert(offsetof(Fragment, sy) == offsetof(Fragment, sx) + 4 &&
              offsetof(Fragment, sx) == offsetof(Fragment, index) + 4);

inline __m128 row(const void* at) {
  return _mm_castsi128_ps(_mm_loadu_si128(static_cast<const __m128i*>(at)));
}
inline void store_row(int32_t* to, __m128 v) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(to), _mm_castps_si128(v));
}

// Four fragments at a time, their triangles' rows transposed into lanes
// (SSE2): a third of the loads and stores of the fragments one by one,
// which cost more than the arithmetic.
ILLUM_INLINE inline void gather_four(const Fragment* f, int i, CornerLanes& c) {
  const SetupTriangle* t[4] = {f[0].triangle, f[1].triangle, f[2].triangle, f[3].triangle};
  __m128 x0 = row(t[0]->x), x1 = row(t[1]->x), x2 = row(t[2]->x), x3 = row(t[3]->x);
  _MM_TRANSPOSE4_PS(x0, x1, x2, x3);
  store_row(&c.x[0][i], x0);
  store_row(&c.x[1][i], x1);
  store_row(&c.x[2][i], x2);
  store_row(&c.y[0][i], x3);
  const __m128 y01 = _mm_unpacklo_ps(row(&t[0]->y[1]), row(&t[1]->y[1]));
  const __m128 y23 = _mm_unpacklo_ps(row(&t[2]->y[1]), row(&t[3]->y[1]));
  store_row(&c.y[1][i], _mm_movelh_ps(y01, y23));
  store_row(&c.y[2][i], _mm_movehl_ps(y23, y01));
  __m128 w0 = _mm_loadu_ps(t[0]->inv_w), w1 = _mm_loadu_ps(t[1]->inv_w);
  __m128 w2 = _mm_loadu_ps(t[2]->inv_w), w3 = _mm_loadu_ps(t[3]->inv_w);
  _MM_TRANSPOSE4_PS(w0, w1, w2, w3);
  _mm_storeu_ps(&c.inv_w[0][i], w0);
  _mm_storeu_ps(&c.inv_w[1][i], w1);
  _mm_storeu_ps(&c.inv_w[2][i], w2);
  __m128 s0 = row(&f[0].index), s1 = row(&f[1].index), s2 = row(&f[2].index), s3 = row(&f[3].index);
  _MM_TRANSPOSE4_PS(s0, s1, s2, s3);
  // sample_centre: i * kSubpixelOne + kSubpixelHalf.
  const __m128i half = _mm_set1_epi32(int32_t(kSubpixelHalf));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&c.px[i]),
                   _mm_add_epi32(_mm_slli_epi32(_mm_castps_si128(s1), kSubpixelBits), half));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(&c.py[i]),
                   _mm_add_epi32(_mm_slli_epi32(_mm_castps_si128(s2), kSubpixelBits), half));
}

#endif

ILLUM_INLINE inline void gather_corners(const Fragment* fragments, int count, CornerLanes& c) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= count; i += 4) gather_four(fragments + i, i, c);
#endif
  for (; i < count; ++i) {
    const SetupTriangle& t = *fragments[i].triangle;
    for (int k = 0; k < 3; ++k) {
      c.x[k][i] = t.x[k];
      c.y[k][i] = t.y[k];
      c.inv_w[k][i] = t.inv_w[k];
    }
    c.px[i] = int32_t(sample_centre(fragments[i].sx));
    c.py[i] = int32_t(sample_centre(fragments[i].sy));
  }
}

// The edge function as doubles: each product of two 32-bit integers is
// exact below 2^52, and so is then their difference (below 2^53), which is
// therefore the double that converting SetupTriangle::edge's int64 gives;
// so is an exact step added to it (IEEE 754 rounds the exact sum once, as
// the conversion does). Larger products (triangles hundreds of thousands of
// samples across) set `inexact`, and the caller takes the scalar path.
inline constexpr double kExactBelow = 0x1p52;

// q_i / sum_j q_j with q_i = e_i inv_w_i: normalized_weights' operations.
ILLUM_INLINE inline void store_weights(const double (&e)[3], const CornerLanes& c, int i,
                                       WeightLanes& out) {
  double q[3];
  for (int k = 0; k < 3; ++k) q[k] = e[k] * double(c.inv_w[k][i]);
  const double inv_sum = 1 / (q[0] + q[1] + q[2]);
  for (int k = 0; k < 3; ++k) out.b[k][i] = float(q[k] * inv_sum);
}

// The weights at each fragment, and with `right` and `down` at its
// neighbours; false where an edge product may be inexact.
template <bool kNeighbours>
ILLUM_INLINE inline bool weigh(const CornerLanes& c, int count, WeightLanes& here,
                               WeightLanes* right, WeightLanes* down) {
  int inexact = 0;
  for (int i = 0; i < count; ++i) {
    double e[3], step_x[3], step_y[3];
    for (int k = 0; k < 3; ++k) {
      const int a = (k + 1) % 3, b = (k + 2) % 3;
      const double dx = double(c.x[b][i] - c.x[a][i]), dy = double(c.y[b][i] - c.y[a][i]);
      const double p = dx * double(c.py[i] - c.y[a][i]);
      const double r = dy * double(c.px[i] - c.x[a][i]);
      inexact |= int(std::abs(p) >= kExactBelow) | int(std::abs(r) >= kExactBelow);
      // + 0 makes a zero edge +0, as the integer's conversion gives, where
      // p - r would be -0 (p = -0, r = +0).
      e[k] = (p - r) + 0.0;
      // The edge function's steps to the next sample right and down (rasterize's).
      step_x[k] = -dy * double(kSubpixelOne);
      step_y[k] = dx * double(kSubpixelOne);
    }
    store_weights(e, c, i, here);
    if constexpr (kNeighbours) {
      double er[3], ed[3];
      for (int k = 0; k < 3; ++k) {
        er[k] = e[k] + step_x[k];
        ed[k] = e[k] + step_y[k];
      }
      store_weights(er, c, i, *right);
      store_weights(ed, c, i, *down);
    }
  }
  return inexact == 0;
}

// The corners' positions and normals, one lane a fragment.
struct VaryingLanes {
  float p[3][3][kBatchSize], n[3][3][kBatchSize];  // [corner][component][fragment]
};

ILLUM_INLINE inline void gather_varyings(const SurfaceVaryings* const (&corners)[3][kBatchSize],
                                         int count, VaryingLanes& v) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= count; i += 4)
    for (int k = 0; k < 3; ++k) {
      const SurfaceVaryings* const* c = &corners[k][i];
      __m128 a0 = row(c[0]), a1 = row(c[1]), a2 = row(c[2]), a3 = row(c[3]);
      _MM_TRANSPOSE4_PS(a0, a1, a2, a3);
      _mm_storeu_ps(&v.p[k][0][i], a0);
      _mm_storeu_ps(&v.p[k][1][i], a1);
      _mm_storeu_ps(&v.p[k][2][i], a2);
      _mm_storeu_ps(&v.n[k][0][i], a3);
      const __m128 n01 = _mm_unpacklo_ps(row(&c[0]->world_normal.y), row(&c[1]->world_normal.y));
      const __m128 n23 = _mm_unpacklo_ps(row(&c[2]->world_normal.y), row(&c[3]->world_normal.y));
      _mm_storeu_ps(&v.n[k][1][i], _mm_movelh_ps(n01, n23));
      _mm_storeu_ps(&v.n[k][2][i], _mm_movehl_ps(n23, n01));
    }
#endif
  for (; i < count; ++i)
    for (int k = 0; k < 3; ++k) {
      const SurfaceVaryings& c = *corners[k][i];
      for (int d = 0; d < 3; ++d) {
        v.p[k][d][i] = c.world_position[d];
        v.n[k][d][i] = c.world_normal[d];
      }
    }
}

// (a0 w0 + a1 w1) + a2 w2, as BatchCorners::at adds Vec3s and Vec2s:
// component d of fragment i of a [corner][component][fragment] array.
template <int kComponents>
ILLUM_INLINE inline float weighted(const float (&a)[3][kComponents][kBatchSize], int d, int i,
                                   const WeightLanes& w) {
  return a[0][d][i] * w.b[0][i] + a[1][d][i] * w.b[1][i] + a[2][d][i] * w.b[2][i];
}

// normalize(): len2 = (x x + y y) + z z, then v * (1 / sqrt(len2)), or 0.
ILLUM_INLINE inline void normalize_lane(float x, float y, float z, VectorLanes& out, int i) {
  const float len2 = x * x + y * y + z * z;
  const float s = 1.0f / std::sqrt(len2);
  out.x[i] = len2 > 0 ? x * s : 0.0f;
  out.y[i] = len2 > 0 ? y * s : 0.0f;
  out.z[i] = len2 > 0 ? z * s : 0.0f;
}

}  // namespace

ILLUM_LANES void interpolate_surface_lanes(const SurfaceVaryings* const (&corners)[3][kBatchSize],
                                           const WeightLanes& weights, int count, const Vec3* eye,
                                           VectorLanes& position, VectorLanes& normal,
                                           VectorLanes& to_viewer) {
  VaryingLanes v;
  gather_varyings(corners, count, v);
  for (int i = 0; i < count; ++i) {
    position.x[i] = weighted(v.p, 0, i, weights);
    position.y[i] = weighted(v.p, 1, i, weights);
    position.z[i] = weighted(v.p, 2, i, weights);
    normalize_lane(weighted(v.n, 0, i, weights), weighted(v.n, 1, i, weights),
                   weighted(v.n, 2, i, weights), normal, i);
  }
  if (!eye) return;
  const Vec3 e = *eye;
  for (int i = 0; i < count; ++i)
    normalize_lane(e.x - position.x[i], e.y - position.y[i], e.z - position.z[i], to_viewer, i);
}

ILLUM_LANES void uv_derivative_lanes(const CornerUvLanes& corners, const WeightLanes& here,
                                     const WeightLanes& right, const WeightLanes& down, int count,
                                     UvLanes& __restrict out) {
  // __restrict: without it the loop stays scalar (out might overlap the
  // weights for the compiler).
  out.count = count;
  const auto& c = corners.uv;
  for (int i = 0; i < count; ++i) {
    const float u = weighted(c, 0, i, here), v = weighted(c, 1, i, here);
    out.u[i] = u;
    out.v[i] = v;
    out.du_dx[i] = weighted(c, 0, i, right) - u;
    out.dv_dx[i] = weighted(c, 1, i, right) - v;
    out.du_dy[i] = weighted(c, 0, i, down) - u;
    out.dv_dy[i] = weighted(c, 1, i, down) - v;
  }
}

ILLUM_LANES void perspective_weight_lanes(const Fragment* fragments, int count, WeightLanes& here) {
  CornerLanes corners;
  gather_corners(fragments, count, corners);
  if (weigh<false>(corners, count, here, nullptr, nullptr)) return;
  for (int i = 0; i < count; ++i) {
    const Weights w = perspective_weights(*fragments[i].triangle, fragments[i].sx, fragments[i].sy);
    for (int k = 0; k < 3; ++k) here.b[k][i] = w.b[k];
  }
}

ILLUM_LANES void neighbour_weight_lanes(const Fragment* fragments, int count, WeightLanes& here,
                                        WeightLanes& right, WeightLanes& down) {
  CornerLanes corners;
  gather_corners(fragments, count, corners);
  if (weigh<true>(corners, count, here, &right, &down)) return;
  for (int i = 0; i < count; ++i) {
    const NeighbourWeights w = perspective_weights_and_neighbours(*fragments[i].triangle,
                                                                  fragments[i].sx, fragments[i].sy);
    for (int k = 0; k < 3; ++k) {
      here.b[k][i] = w.here.b[k];
      right.b[k][i] = w.right.b[k];
      down.b[k][i] = w.down.b[k];
    }
  }
}

}  // namespace illum
