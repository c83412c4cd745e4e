// The shadow map's reader: where a surface point falls in the light's view,
// and the percentage-closer filter's compares around it (Reeves, Salesin and
// Cook 1987, "Rendering antialiased shadows with depth maps"). A batch's
// projections run in vector lanes; the compares stay per point.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include "core/simd_clones.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if ILLUM_SIMD_CLONES
#include <immintrin.h>
#endif

#include "core/assert.h"
#include "core/batch.h"
#include "shadow/shadow_map.h"

namespace illum {

namespace {

// ShadowMap::lit_fraction's compares for a kernel of radius R whose taps
// all lie inside the map, `depth` and `slope` at its centre texel, rows
// `stride` apart: the same arithmetic as the clamped loop, term for term.
template <int R>
int lit_taps_inside(const float* depth, const float* slope, std::ptrdiff_t stride, float z,
                    float receiver_slope) {
  int lit = 0;
  for (int dj = -R; dj <= R; ++dj) {
    const float* depth_row = depth + dj * stride;
    const float* slope_row = slope + dj * stride;
    for (int di = -R; di <= R; ++di) {
      const float reach =
          float(std::abs(di) + std::abs(dj)) * std::max(receiver_slope, slope_row[di]);
      // Lecture: "if depth is equal: point is not in shadow".
      lit += z <= depth_row[di] + reach;
    }
  }
  return lit;
}

#if defined(__SSE2__)
// The 3 x 3 kernel's taps a row at a time in SSE2's four lanes, the
// fourth (texel i + 2, read, never counted) masked off: max, multiply,
// add and compare are IEEE's in a lane as in a scalar, and _mm_max_ps(s,
// r) is (s > r ? s : r), std::max(r, s) operand for operand (NaN and
// signed zeros alike), so the count is the scalar loop's.
int lit_taps_3x3_lanes(const float* depth, const float* slope, std::ptrdiff_t stride, float z,
                       float receiver_slope) {
  // How many of the low three bits are set.
  static constexpr int kCount[8] = {0, 1, 1, 2, 1, 2, 2, 3};
  const __m128 zs = _mm_set1_ps(z), receiver = _mm_set1_ps(receiver_slope);
  // float(|di| + |dj|) for di = -1, 0, 1 (and the unused lane).
  const __m128 outer = _mm_setr_ps(2, 1, 2, 0), middle = _mm_setr_ps(1, 0, 1, 0);
  int lit = 0;
  for (int dj = -1; dj <= 1; ++dj) {
    const __m128 d = _mm_loadu_ps(depth + dj * stride - 1);
    const __m128 s = _mm_loadu_ps(slope + dj * stride - 1);
    const __m128 reach = _mm_mul_ps(dj == 0 ? middle : outer, _mm_max_ps(s, receiver));
    lit += kCount[_mm_movemask_ps(_mm_cmple_ps(zs, _mm_add_ps(d, reach))) & 7];
  }
  return lit;
}
#endif

// float(lit) / float(9) for each count of a 3 x 3 kernel, as filtered
// divides (a division rounds the same at compile time as at run time).
constexpr std::array<float, 10> kNinths = [] {
  std::array<float, 10> f{};
  for (int lit = 0; lit <= 9; ++lit) f[std::size_t(lit)] = float(lit) / float(9);
  return f;
}();

// The kernel's lit fraction around texel (i, j) of `view`, inside the map,
// for a receiver at window depth z.
float filtered(const ShadowMap& map, const ShadowView& view, int i, int j, float z) {
  const int resolution = map.resolution;
  // The receiver's own surface, as drawn into the texel it falls in.
  const float receiver_slope =
      view.slope[std::size_t(j) * std::size_t(resolution) + std::size_t(i)];
  const int radius =
      map.settings.filter == ShadowSettings::Filter::none ? 0 : map.settings.kernel / 2;
  const int taps = (2 * radius + 1) * (2 * radius + 1);
  // Most lookups' kernels lie inside the map: no clamps, and for the
  // default 3 x 3 kernel the taps unrolled (the same compares).
  if (radius == 1 && i >= 1 && j >= 1 && i + 1 < resolution && j + 1 < resolution) {
    const std::size_t texel = std::size_t(j) * std::size_t(resolution) + std::size_t(i);
    const float* depth = &view.depth[texel];
    const float* slope = &view.slope[texel];
    const auto stride = std::ptrdiff_t(resolution);
#if defined(__SSE2__)
    // The lanes read a texel past the kernel's right column: inside the row.
    if (i + 2 < resolution)
      return float(lit_taps_3x3_lanes(depth, slope, stride, z, receiver_slope)) / float(taps);
#endif
    return float(lit_taps_inside<1>(depth, slope, stride, z, receiver_slope)) / float(taps);
  }
  int lit = 0;
  for (int dj = -radius; dj <= radius; ++dj)
    for (int di = -radius; di <= radius; ++di) {
      int ti = std::clamp(i + di, 0, resolution - 1), tj = std::clamp(j + dj, 0, resolution - 1);
      std::size_t texel = std::size_t(tj) * std::size_t(resolution) + std::size_t(ti);
      float reach =
          float(std::abs(di) + std::abs(dj)) * std::max(receiver_slope, view.slope[texel]);
      // Lecture: "if depth is equal: point is not in shadow".
      lit += z <= view.depth[texel] + reach;
    }
  return float(lit) / float(taps);
}

// The cube face of the major axis of d, the direction from the light
// (GL 4.6, 8.13 "Cube Map Texture Selection"; ties go to x, then y, as
// lit_fraction always broke them).
ILLUM_INLINE inline int cube_face(float dx, float dy, float dz) {
  const float ax = std::abs(dx), ay = std::abs(dy), az = std::abs(dz);
  // Selects without branches (& for &&), so that a loop of them vectorizes.
  const bool x_major = (ax >= ay) & (ax >= az), y_major = ay >= az;
  const int x_face = dx >= 0 ? 0 : 1, y_face = dy >= 0 ? 2 : 3, z_face = dz >= 0 ? 4 : 5;
  const int yz_face = y_major ? y_face : z_face;
  return x_major ? x_face : yz_face;
}

// What a batch's projections read of the map, as arrays a lane can index by
// its face: each view's clip_from_world row-major, m[face][4 * row + col].
struct ViewTable {
  float m[6][16];
  float texel_world_size[6];
  int32_t perspective[6];
  float normal_offset = 0;
  Vec3 light_position;
  float resolution = 0;
};

// A batch's lookups where they fall: lane k is in the map (else it is
// lit) at texel (i, j) of view `face`, at window depth z; `kernel_inside`
// where a 3 x 3 kernel's rows can be read four texels at a time
// (lit_taps_3x3_lanes and _avx2, i - 1 to i + 2) without leaving the map.
struct ProjectedLanes {
  int32_t inside[kBatchSize], kernel_inside[kBatchSize];
  int32_t i[kBatchSize], j[kBatchSize], face[kBatchSize];
  float z[kBatchSize];
};

// lit_fraction's projection in each lane, operation for operation: the
// same floats, every lane through view `view`. kOffset: normal_offset > 0.
// Lanes begin to end.
template <bool kOffset>
ILLUM_INLINE inline void project(const ViewTable& table, int view, const VectorLanes& positions,
                                 const VectorLanes& normals, int begin, int end,
                                 ProjectedLanes& out) {
  const float* m = table.m[view];
  for (int k = begin; k < end; ++k) {
    float px = positions.x[k], py = positions.y[k], pz = positions.z[k];
    // Mat4 * Vec4{p, 1}: each row's products summed left to right; the
    // last, m(r, 3) * 1, is m(r, 3) exactly.
    if (kOffset) {
      // A perspective texel grows with the distance along the view axis;
      // times 1 an orthographic one is unchanged, bit for bit.
      const float w = m[12] * px + m[13] * py + m[14] * pz + m[15];
      const float texel = table.texel_world_size[view] * (table.perspective[view] ? w : 1.0f);
      const float s = table.normal_offset * texel;
      px += normals.x[k] * s;
      py += normals.y[k] * s;
      pz += normals.z[k] * s;
    }
    const float cx = m[0] * px + m[1] * py + m[2] * pz + m[3];
    const float cy = m[4] * px + m[5] * py + m[6] * pz + m[7];
    const float cz = m[8] * px + m[9] * py + m[10] * pz + m[11];
    const float cw = m[12] * px + m[13] * py + m[14] * pz + m[15];
    const float x = cx / cw, y = cy / cw, z = cz / cw * 0.5f + 0.5f;
    // Map coordinates as the rasterizer drew them: row 0 at the top.
    const float u = (x * 0.5f + 0.5f) * table.resolution;
    const float v = (0.5f - y * 0.5f) * table.resolution;
    // Behind the light, past the far plane, outside the map, or NaN: lit.
    const bool inside =
        cw > 0 && !(z > 1) && u >= 0 && v >= 0 && u < table.resolution && v < table.resolution;
    out.inside[k] = inside;
    // i = int(u) >= 1 and i + 2 < resolution, as u >= 1 and u < resolution - 2 (u >= 0).
    out.kernel_inside[k] =
        inside & (u >= 1) & (v >= 1) & (u < table.resolution - 2) & (v < table.resolution - 1);
    // Converted only in range (else 0), which no lane's int() exceeds.
    const int32_t i = int32_t(inside ? u : 0.0f), j = int32_t(inside ? v : 0.0f);
    out.i[k] = i;
    out.j[k] = j;
    out.z[k] = z;
    out.face[k] = view;
  }
}

// A cube's lookups: each lane's face from its direction, then the lanes
// of each face together through project, its matrix the same for all of
// them (picking a matrix per lane is a gather, which GCC does not
// vectorize), and back into their places.
ILLUM_INLINE inline void project_cube(const ViewTable& table, bool offset,
                                      const VectorLanes& positions, const VectorLanes& normals,
                                      int count, ProjectedLanes& out) {
  int32_t faces[kBatchSize];
  for (int k = 0; k < count; ++k)
    faces[k] =
        cube_face(positions.x[k] - table.light_position.x, positions.y[k] - table.light_position.y,
                  positions.z[k] - table.light_position.z);
  // A counting sort by face: face f's lanes at start[f] to start[f + 1].
  int start[7] = {};
  for (int k = 0; k < count; ++k) ++start[faces[k] + 1];
  for (int f = 0; f < 6; ++f) start[f + 1] += start[f];
  int next[6];
  std::copy_n(start, 6, next);
  VectorLanes p, n;
  int index[kBatchSize];
  for (int k = 0; k < count; ++k) {
    const int q = next[faces[k]]++;
    index[q] = k;
    p.set(q, positions[k]);
    n.set(q, normals[k]);
  }
  ProjectedLanes sorted;
  for (int f = 0; f < 6; ++f) {
    const int first = start[f], end = start[f + 1];
    if (first == end) continue;
    offset ? project<true>(table, f, p, n, first, end, sorted)
           : project<false>(table, f, p, n, first, end, sorted);
  }
  for (int q = 0; q < count; ++q) {
    const int k = index[q];
    out.inside[k] = sorted.inside[q];
    out.kernel_inside[k] = sorted.kernel_inside[q];
    out.i[k] = sorted.i[q];
    out.j[k] = sorted.j[q];
    out.z[k] = sorted.z[q];
    out.face[k] = sorted.face[q];
  }
}

// Built for each of the processor's vector widths (core/simd_clones.h).
ILLUM_LANES void project_lanes(const ViewTable& table, bool cube, const VectorLanes& positions,
                               const VectorLanes& normals, int count, ProjectedLanes& out) {
  const bool offset = table.normal_offset > 0;
  if (cube)
    project_cube(table, offset, positions, normals, count, out);
  else
    offset ? project<true>(table, 0, positions, normals, 0, count, out)
           : project<false>(table, 0, positions, normals, 0, count, out);
}

ViewTable view_table(const ShadowMap& map) {
  ViewTable t;
  for (std::size_t f = 0; f < map.views.size(); ++f) {
    const ShadowView& view = map.views[f];
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) t.m[f][4 * r + c] = view.clip_from_world(r, c);
    t.texel_world_size[f] = view.texel_world_size;
    t.perspective[f] = view.perspective;
  }
  t.normal_offset = map.settings.normal_offset;
  t.light_position = map.light_position;
  t.resolution = float(map.resolution);
  return t;
}

// What a batch's filter reads of the map, found once: each view's arrays.
struct FilterArrays {
  const float* depth[6] = {};
  const float* slope[6] = {};
  std::ptrdiff_t stride = 0;
};

// A lookup's fraction where its 3 x 3 kernel is not wholly inside the map
// (or the kernel is another): 1 outside it, else filtered's.
inline float lit_elsewhere(const ShadowMap& map, const ProjectedLanes& lanes, int k) {
  if (!lanes.inside[k]) return 1;
  return filtered(map, map.views[std::size_t(lanes.face[k])], lanes.i[k], lanes.j[k], lanes.z[k]);
}

// Each projected lookup's fraction for the 3 x 3 kernel: where it lies
// inside the map, filtered's fast path inline (its arrays and bounds found
// once a batch or in the lanes).
void filter_3x3_sse2(const ShadowMap& map, const FilterArrays& a, const ProjectedLanes& lanes,
                     int count, float* out) {
  for (int k = 0; k < count; ++k) {
    if (!lanes.kernel_inside[k]) {
      out[k] = lit_elsewhere(map, lanes, k);
      continue;
    }
    const auto face = std::size_t(lanes.face[k]);
    const std::ptrdiff_t texel = lanes.j[k] * a.stride + lanes.i[k];
    const float* depth = a.depth[face] + texel;
    const float* slope = a.slope[face] + texel;
#if defined(__SSE2__)
    const int lit = lit_taps_3x3_lanes(depth, slope, a.stride, lanes.z[k], *slope);
#else
    const int lit = lit_taps_inside<1>(depth, slope, a.stride, lanes.z[k], *slope);
#endif
    out[k] = kNinths[std::size_t(lit)];
  }
}

#if ILLUM_SIMD_CLONES
#define ILLUM_SHADOW_AVX2 __attribute__((target("avx2,popcnt")))

// lit_taps_3x3_lanes with the kernel's outer rows (dj = -1 and 1: the same
// weights |di| + 1) in one AVX2 register of 8 lanes, the middle row in 4:
// the same max (_mm256_max_ps is _mm_max_ps in each lane), multiply, add
// and compare (_CMP_LE_OS is cmpleps) per tap, the nine compares' bits
// counted at once.
ILLUM_SHADOW_AVX2 ILLUM_INLINE inline int lit_taps_3x3_avx2(const float* depth, const float* slope,
                                                            std::ptrdiff_t stride, float z,
                                                            float receiver_slope) {
  // float(|di| + |dj|) for di = -1, 0, 1; the fourth lane (texel i + 2) is not counted.
  const __m256 outer = _mm256_setr_ps(2, 1, 2, 0, 2, 1, 2, 0);
  const __m128 middle = _mm_setr_ps(1, 0, 1, 0);
  const __m256 zs = _mm256_set1_ps(z), receiver = _mm256_set1_ps(receiver_slope);
  const __m256 d = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(depth - stride - 1)),
                                        _mm_loadu_ps(depth + stride - 1), 1);
  const __m256 s = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(slope - stride - 1)),
                                        _mm_loadu_ps(slope + stride - 1), 1);
  const __m256 reach = _mm256_mul_ps(outer, _mm256_max_ps(s, receiver));
  const int outer_lit = _mm256_movemask_ps(_mm256_cmp_ps(zs, _mm256_add_ps(d, reach), _CMP_LE_OS));
  const __m128 middle_reach =
      _mm_mul_ps(middle, _mm_max_ps(_mm_loadu_ps(slope - 1), _mm256_castps256_ps128(receiver)));
  const int middle_lit = _mm_movemask_ps(
      _mm_cmple_ps(_mm256_castps256_ps128(zs), _mm_add_ps(_mm_loadu_ps(depth - 1), middle_reach)));
  return _mm_popcnt_u32(unsigned(outer_lit & 0x77) | unsigned(middle_lit & 7) << 8);
}

// filter_3x3_sse2 with the AVX2 taps, for processors that have them
// (every AVX-512 one too). The loop is written again: GCC cannot inline an
// AVX2 function into one built for the baseline, a shared template's.
ILLUM_SHADOW_AVX2 void filter_3x3_avx2(const ShadowMap& map, const FilterArrays& a,
                                       const ProjectedLanes& lanes, int count, float* out) {
  for (int k = 0; k < count; ++k) {
    if (!lanes.kernel_inside[k]) {
      out[k] = lit_elsewhere(map, lanes, k);
      continue;
    }
    const auto face = std::size_t(lanes.face[k]);
    const std::ptrdiff_t texel = lanes.j[k] * a.stride + lanes.i[k];
    out[k] = kNinths[std::size_t(lit_taps_3x3_avx2(a.depth[face] + texel, a.slope[face] + texel,
                                                   a.stride, lanes.z[k], a.slope[face][texel]))];
  }
}
#endif

}  // namespace

float ShadowMap::lit_fraction(Vec3 p, Vec3 normal) const {
  ILLUM_ASSERT(views.size() == 1 || views.size() == 6, "a map has one view or a cube's six");
  const std::size_t face =
      views.size() == 6 ? std::size_t(cube_face(p.x - light_position.x, p.y - light_position.y,
                                                p.z - light_position.z))
                        : 0;
  const ShadowView& view = views[face];
  if (settings.normal_offset > 0) {
    float texel = view.texel_world_size;
    if (view.perspective) {
      // A perspective texel grows with the distance along the view axis.
      Vec4 c = view.clip_from_world * Vec4{p.x, p.y, p.z, 1};
      texel *= c.w;
    }
    p += normal * (settings.normal_offset * texel);
  }
  Vec4 c = view.clip_from_world * Vec4{p.x, p.y, p.z, 1};
  if (c.w <= 0) return 1;
  float x = c.x / c.w, y = c.y / c.w, z = c.z / c.w * 0.5f + 0.5f;
  if (z > 1) return 1;
  // Map coordinates as the rasterizer drew them: row 0 at the top.
  float u = (x * 0.5f + 0.5f) * float(resolution), v = (0.5f - y * 0.5f) * float(resolution);
  // Outside the map, or NaN: lit.
  if (!(u >= 0 && v >= 0 && u < float(resolution) && v < float(resolution))) return 1;
  return filtered(*this, view, int(u), int(v), z);
}

void ShadowMap::lit_fractions(const VectorLanes& positions, const VectorLanes& normals, int count,
                              float* out) const {
  ILLUM_ASSERT(views.size() == 1 || views.size() == 6, "a map has one view or a cube's six");
  ILLUM_ASSERT(count >= 0 && count <= kBatchSize, "a batch fits its lanes");
  const ViewTable table = view_table(*this);
  const bool kernel_3x3 =
      settings.filter != ShadowSettings::Filter::none && settings.kernel / 2 == 1;
  FilterArrays arrays;
  for (std::size_t f = 0; f < views.size(); ++f) {
    arrays.depth[f] = views[f].depth.data();
    arrays.slope[f] = views[f].slope.data();
  }
  arrays.stride = std::ptrdiff_t(resolution);
#if ILLUM_SIMD_CLONES
  static const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt");
#endif
  ProjectedLanes lanes;
  project_lanes(table, views.size() == 6, positions, normals, count, lanes);
  if (!kernel_3x3) {
    for (int k = 0; k < count; ++k) out[k] = lit_elsewhere(*this, lanes, k);
    return;
  }
#if ILLUM_SIMD_CLONES
  if (avx2) {
    filter_3x3_avx2(*this, arrays, lanes, count, out);
    return;
  }
#endif
  filter_3x3_sse2(*this, arrays, lanes, count, out);
}

}  // namespace illum
