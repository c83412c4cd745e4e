#include "setup/setup_lanes.h"

#include <cstddef>

#include "core/avx512.h"
#include "setup/triangle_lanes.h"

namespace illum {

#if ILLUM_HAS_AVX512_PATHS

namespace {

ILLUM_AVX512_WARNINGS_OFF

// rows[f] holds field f of 16 triangles, lane j triangle j's; afterwards
// rows[j] holds triangle j's 16 fields in order. Dwords unpacked in pairs,
// then quadwords, then 128-bit lanes shuffled twice.
ILLUM_AVX512 inline void transpose_16x16(__m512i (&rows)[16]) {
  __m512i pairs[16], quads[16];
  for (int i = 0; i < 16; i += 2) {
    pairs[i] = _mm512_unpacklo_epi32(rows[i], rows[i + 1]);
    pairs[i + 1] = _mm512_unpackhi_epi32(rows[i], rows[i + 1]);
  }
  // quads[4 g + m], 128-bit lane k: column 4 k + m of rows 4 g .. 4 g + 3.
  for (int g = 0; g < 16; g += 4) {
    quads[g] = _mm512_unpacklo_epi64(pairs[g], pairs[g + 2]);
    quads[g + 1] = _mm512_unpackhi_epi64(pairs[g], pairs[g + 2]);
    quads[g + 2] = _mm512_unpacklo_epi64(pairs[g + 1], pairs[g + 3]);
    quads[g + 3] = _mm512_unpackhi_epi64(pairs[g + 1], pairs[g + 3]);
  }
  for (int m = 0; m < 4; ++m) {
    const __m512i low_ab = _mm512_shuffle_i32x4(quads[m], quads[4 + m], 0x44);
    const __m512i high_ab = _mm512_shuffle_i32x4(quads[m], quads[4 + m], 0xee);
    const __m512i low_cd = _mm512_shuffle_i32x4(quads[8 + m], quads[12 + m], 0x44);
    const __m512i high_cd = _mm512_shuffle_i32x4(quads[8 + m], quads[12 + m], 0xee);
    rows[m] = _mm512_shuffle_i32x4(low_ab, low_cd, 0x88);
    rows[4 + m] = _mm512_shuffle_i32x4(low_ab, low_cd, 0xdd);
    rows[8 + m] = _mm512_shuffle_i32x4(high_ab, high_cd, 0x88);
    rows[12 + m] = _mm512_shuffle_i32x4(high_ab, high_cd, 0xdd);
  }
}

// The lanes where twice_signed_area is positive; `zero` gets those where
// it is 0.
ILLUM_AVX512 inline __mmask16 positive_area(const __m512i (&x)[3], const __m512i (&y)[3],
                                            __mmask16& zero) {
  unsigned positive = 0, none = 0;
  for (int half = 0; half < 2; ++half) {
    const __m512i area = twice_areas(x, y, half);
    positive |= unsigned(_mm512_cmpgt_epi64_mask(area, _mm512_setzero_si512())) << (8 * half);
    none |= unsigned(_mm512_cmpeq_epi64_mask(area, _mm512_setzero_si512())) << (8 * half);
  }
  zero = __mmask16(none);
  return __mmask16(positive);
}

// The vertices' four dwords (ScreenVertex: x, y, z, inv_w), vertex i of
// lane j being screen vertex refs[i][j]. Every lane, whatever its
// outcodes: the gathers need not wait for them, and the vertices of a
// lane that is not set up are read, never used.
ILLUM_AVX512 inline void gather_screen_vertices(const ScreenVertices& screen,
                                                const __m512i (&refs)[3],
                                                __m512i (&coordinates)[4][3]) {
  static_assert(sizeof(ScreenVertex) == 16 && offsetof(ScreenVertex, y) == 4 &&
                offsetof(ScreenVertex, z) == 8 && offsetof(ScreenVertex, inv_w) == 12);
  const int32_t* base = reinterpret_cast<const int32_t*>(screen.vertices.data());
  for (int i = 0; i < 3; ++i) {
    const __m512i at = _mm512_slli_epi32(refs[i], 2);
    for (int c = 0; c < 4; ++c)
      coordinates[c][i] =
          _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), 0xffff, at, base + c, 4);
  }
}

// The 16 triangles' vertex i, from the 48 indices in three vectors:
// index 3 k + i of the first two (permutex2var reads 32 lanes), then of
// the third where 3 k + i is past them.
ILLUM_AVX512 inline __m512i vertex_refs(const __m512i (&indices)[3], int i) {
  const __m512i lane = _mm512_set_epi32(15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0);
  const __m512i at =
      _mm512_add_epi32(_mm512_mullo_epi32(lane, _mm512_set1_epi32(3)), _mm512_set1_epi32(i));
  const __m512i first_two = _mm512_permutex2var_epi32(indices[0], at, indices[1]);
  // Lane k of first_two where 3 k + i < 32, else lane 3 k + i - 32 of the third.
  const __m512i second = _mm512_mask_blend_epi32(_mm512_cmplt_epi32_mask(at, _mm512_set1_epi32(32)),
                                                 _mm512_sub_epi32(at, _mm512_set1_epi32(16)), lane);
  return _mm512_permutex2var_epi32(first_two, second, indices[2]);
}

}  // namespace

ILLUM_AVX512 bool set_up_sixteen(const uint32_t* indices, const ScreenVertices& screen,
                                 bool double_sided, Viewport viewport, SetUpSixteen& out) {
  const __m512i zero = _mm512_setzero_si512();
  const __m512i loaded[3] = {_mm512_loadu_si512(indices), _mm512_loadu_si512(indices + 16),
                             _mm512_loadu_si512(indices + 32)};
  __m512i refs[3], codes[3];
  for (int i = 0; i < 3; ++i) {
    refs[i] = vertex_refs(loaded, i);
    // Four bytes from each vertex's outcode on (the vector holds 3 more).
    codes[i] = _mm512_and_si512(
        _mm512_mask_i32gather_epi32(zero, 0xffff, refs[i], screen.outcodes.data(), 1),
        _mm512_set1_epi32(0xff));
  }
  __m512i vertices[4][3];  // x, y, z, inv_w of vertex 0, 1, 2
  gather_screen_vertices(screen, refs, vertices);
  const __m512i any_code = _mm512_or_si512(_mm512_or_si512(codes[0], codes[1]), codes[2]);
  const __m512i all_codes = _mm512_and_si512(_mm512_and_si512(codes[0], codes[1]), codes[2]);
  // Wholly outside one plane: dropped. Partly outside: clipped, one at a time.
  const __mmask16 outside = _mm512_test_epi32_mask(all_codes, all_codes);
  const __mmask16 inside = _mm512_testn_epi32_mask(any_code, any_code);
  if (__mmask16(outside | inside) != 0xffff) return false;

  __mmask16 degenerate;
  const __mmask16 back_facing = positive_area(vertices[0], vertices[1], degenerate);
  // culled_by_area: degenerate, or a back face where they are not drawn.
  const __mmask16 culled = __mmask16(degenerate | (double_sided ? 0 : back_facing));
  const BoxLanes box =
      sample_boxes(vertices[0], vertices[1], 0, 0, viewport.width - 1, viewport.height - 1);
  _mm512_store_si512(out.min_x, box.min_x);
  _mm512_store_si512(out.min_y, box.min_y);
  _mm512_store_si512(out.max_x, box.max_x);
  _mm512_store_si512(out.max_y, box.max_y);
  // setup_unculled_triangle's box, clamped to the viewport.
  const __mmask16 covers = box.not_empty();
  out.kept = unsigned(inside & ~culled & covers);
  if (!out.kept) return true;
  // Clockwise on screen: a front face swaps its last two vertices.
  __m512i fields[16];
  for (int c = 0; c < 5; ++c) {
    const __m512i(&v)[3] = c < 4 ? vertices[c] : refs;
    fields[3 * c] = v[0];
    fields[3 * c + 1] = _mm512_mask_blend_epi32(back_facing, v[2], v[1]);
    fields[3 * c + 2] = _mm512_mask_blend_epi32(back_facing, v[1], v[2]);
  }
  fields[15] =
      _mm512_maskz_mov_epi32(back_facing, _mm512_set1_epi32(int32_t(SetupTriangle::kBackFacing)));
  static_assert(offsetof(SetupTriangle, vertex) == 48 &&
                offsetof(SetupTriangle, face_and_side) == 60);
  transpose_16x16(fields);
  for (int j = 0; j < kSetupLanes; ++j) _mm512_store_si512(&out.triangles[j], fields[j]);
  return true;
}

ILLUM_AVX512_WARNINGS_ON

#else

bool set_up_sixteen(const uint32_t*, const ScreenVertices&, bool, Viewport, SetUpSixteen&) {
  return false;
}

#endif

}  // namespace illum
