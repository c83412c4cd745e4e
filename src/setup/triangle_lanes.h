// What setup and the rasterizer both compute for 16 triangles in AVX-512
// lanes: twice the area in 64-bit products, and SetupTriangle::box()
// clamped to a rectangle of samples (setup clamps to the viewport in
// set_up_sixteen, the rasterizer to a tile for its 16 triangles' spans),
// in 32 bits, where the guard band keeps every coordinate.
#pragma once

#include <cstdint>

#include "core/avx512.h"
#include "setup/triangle_setup.h"

#if ILLUM_HAS_AVX512_PATHS

namespace illum {

ILLUM_AVX512_WARNINGS_OFF

struct BoxLanes {
  __m512i min_x, min_y, max_x, max_y;  // inclusive, as SampleBox
  ILLUM_AVX512 __mmask16 not_empty() const {
    return _mm512_cmple_epi32_mask(min_x, max_x) & _mm512_cmple_epi32_mask(min_y, max_y);
  }
};

// Lanes 0-7 (half 0) or 8-15 (half 1) of a vector, and the same widened
// to 64 bits.
ILLUM_AVX512 inline __m256i half_of(__m512i lanes, int half) {
  return half ? _mm512_extracti64x4_epi64(lanes, 1) : _mm512_castsi512_si256(lanes);
}
ILLUM_AVX512 inline __m512i int64s_of(__m512i lanes, int half) {
  return _mm512_cvtepi32_epi64(half_of(lanes, half));
}

// twice_signed_area of vertices (x[i], y[i]) for lanes 0-7 or 8-15, exact
// in 64-bit products (SetupTriangle::area() of the same vertices is the
// same integer: the same cross product from another corner).
ILLUM_AVX512 inline __m512i twice_areas(const __m512i (&x)[3], const __m512i (&y)[3], int half) {
  return _mm512_sub_epi64(_mm512_mul_epi32(int64s_of(_mm512_sub_epi32(x[1], x[0]), half),
                                           int64s_of(_mm512_sub_epi32(y[2], y[0]), half)),
                          _mm512_mul_epi32(int64s_of(_mm512_sub_epi32(x[2], x[0]), half),
                                           int64s_of(_mm512_sub_epi32(y[1], y[0]), half)));
}

// The first sample centre at or right of (below) the lowest coordinate:
// ceil_div_subpixel(lo - half) is -((half - lo) >> 8). Then the last one at
// or left of (above) the highest, floor_div_subpixel(hi - half).
ILLUM_AVX512 inline __m512i first_centre_lanes(const __m512i (&c)[3]) {
  const __m512i lo = _mm512_min_epi32(c[0], _mm512_min_epi32(c[1], c[2]));
  const __m512i half = _mm512_set1_epi32(int32_t(kSubpixelHalf));
  return _mm512_sub_epi32(_mm512_setzero_si512(),
                          _mm512_srai_epi32(_mm512_sub_epi32(half, lo), kSubpixelBits));
}
ILLUM_AVX512 inline __m512i last_centre_lanes(const __m512i (&c)[3]) {
  const __m512i hi = _mm512_max_epi32(c[0], _mm512_max_epi32(c[1], c[2]));
  const __m512i half = _mm512_set1_epi32(int32_t(kSubpixelHalf));
  return _mm512_srai_epi32(_mm512_sub_epi32(hi, half), kSubpixelBits);
}

// The sample boxes of the triangles with vertices (x[i], y[i]) clamped to
// [first_x, last_x] x [first_y, last_y].
ILLUM_AVX512 inline BoxLanes sample_boxes(const __m512i (&x)[3], const __m512i (&y)[3], int first_x,
                                          int first_y, int last_x, int last_y) {
  return {_mm512_max_epi32(first_centre_lanes(x), _mm512_set1_epi32(first_x)),
          _mm512_max_epi32(first_centre_lanes(y), _mm512_set1_epi32(first_y)),
          _mm512_min_epi32(last_centre_lanes(x), _mm512_set1_epi32(last_x)),
          _mm512_min_epi32(last_centre_lanes(y), _mm512_set1_epi32(last_y))};
}

ILLUM_AVX512_WARNINGS_ON

}  // namespace illum

#endif
