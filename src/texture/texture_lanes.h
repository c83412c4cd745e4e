// Texture lookups for a run of samples at once: the level of detail and the
// footprints in SIMD lanes, and the weighted sums in SSE registers. Each
// gives what the scalar lookup of illum/texture.h gives for each sample.
#pragma once

#include "illum/texture.h"

#include <cstdint>
#include <cstring>
#include <type_traits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace illum {

// Texture coordinates at a run of samples, with their changes toward the
// next sample right (d*_dx) and down (d*_dy), as arrays of floats: the
// layout in which the level of detail is computed in SIMD lanes.
struct UvLanes {
  static constexpr int kCapacity = 64;
  int count = 0;
  float u[kCapacity], v[kCapacity];
  float du_dx[kCapacity], dv_dx[kCapacity], du_dy[kCapacity], dv_dy[kCapacity];
};

// The footprints of a run of samples, tap-major (texel[k][i] and
// weight[k][i] are sample i's k-th tap): the layout the lane loops write.
struct FootprintLanes {
  static constexpr int kCapacity = UvLanes::kCapacity;
  int taps[kCapacity];
  uint32_t texel[8][kCapacity];
  float weight[8][kCapacity];
};

#if defined(__SSE2__)
// Texel `index` of a texture in format F, linear RGB in the first three
// floats (the fourth is padding or another texel's channel: never read).
template <TexelFormat F>
[[gnu::always_inline]] inline __m128 load_texel(const Texture& texture, uint32_t index) {
  if constexpr (F == TexelFormat::rgb32f) {
    return _mm_loadu_ps(&texture.float_texels()[index].x);
  } else if constexpr (F == TexelFormat::unorm16) {
    // One 8-byte read (the texels end with padding), widened to 4 x 32 bits.
    const __m128i v = _mm_loadl_epi64(
        reinterpret_cast<const __m128i*>(texture.packed_texels() + 6 * std::size_t(index)));
    return _mm_div_ps(_mm_cvtepi32_ps(_mm_unpacklo_epi16(v, _mm_setzero_si128())),
                      _mm_set1_ps(65535.0f));
  } else if constexpr (F == TexelFormat::unorm8) {
    // One 4-byte read (the padding again), widened to 4 x 32 bits and
    // divided by 255: unorm_table's float(v) / 255.0f, the same division,
    // in five instructions where the table took three loads of bytes, three
    // of floats and the shuffles joining them.
    int32_t bytes;
    std::memcpy(&bytes, texture.packed_texels() + 3 * std::size_t(index), sizeof bytes);
    const __m128i zero = _mm_setzero_si128();
    const __m128i v = _mm_unpacklo_epi16(_mm_unpacklo_epi8(_mm_cvtsi32_si128(bytes), zero), zero);
    return _mm_div_ps(_mm_cvtepi32_ps(v), _mm_set1_ps(255.0f));
  } else {
    const unsigned char* p = texture.packed_texels() + 3 * std::size_t(index);
    const float* table = texture.decode_table();
    return _mm_setr_ps(table[p[0]], table[p[1]], table[p[2]], 0.0f);
  }
}
#endif

#if defined(__SSE2__)
// The sum over k < taps of texel(k)'s linear colour * weight(k), for a
// texture in format F, the three channels in one register (the fourth is
// not a channel): the scalar loop's sums in the same order. Bilinear (4
// taps) and trilinear (8) footprints unrolled, without the loop's counter
// and branch: 28M instructions of textured.json's 3 frames
// (docs/performance.md, step 48).
template <TexelFormat F, class TexelOf, class WeightOf>
[[gnu::always_inline]] inline __m128 weighted_sum_register(const Texture& texture, int taps,
                                                           TexelOf texel, WeightOf weight) {
  __m128 sum = _mm_setzero_ps();
  auto add_tap = [&](int k) __attribute__((always_inline)) {
    sum = _mm_add_ps(sum, _mm_mul_ps(load_texel<F>(texture, texel(k)), _mm_set1_ps(weight(k))));
  };
  if (taps == 8) {
#pragma GCC unroll 8
    for (int k = 0; k < 8; ++k) add_tap(k);
  } else if (taps == 4) {
#pragma GCC unroll 4
    for (int k = 0; k < 4; ++k) add_tap(k);
  } else {
    for (int k = 0; k < taps; ++k) add_tap(k);
  }
  return sum;
}

// The register's three channels into an Rgb: 8 bytes and 4, where a
// 16-byte store to the stack and its reloads took seven instructions.
[[gnu::always_inline]] inline void store_rgb(__m128 v, Rgb& out) {
  static_assert(sizeof(Rgb) == 12);
  _mm_storel_pi(reinterpret_cast<__m64*>(&out.x), v);
  _mm_store_ss(&out.z, _mm_movehl_ps(v, v));
}
#endif

// The sum over k < taps of texel(k)'s linear colour * weight(k), for a
// texture in format F (one branch a run of samples, not one a tap).
template <TexelFormat F, class TexelOf, class WeightOf>
[[gnu::always_inline]] inline Rgb weighted_sum_in(const Texture& texture, int taps, TexelOf texel,
                                                  WeightOf weight) {
#if defined(__SSE2__)
  Rgb out;
  store_rgb(weighted_sum_register<F>(texture, taps, texel, weight), out);
  return out;
#else
  Rgb sum{};
  for (int k = 0; k < taps; ++k) sum += texture.texel(texel(k)) * weight(k);
  return sum;
#endif
}

// Calls body(weighted-sum function) with the one for texture's format.
template <class Body>
[[gnu::always_inline]] inline void with_format(const Texture& texture, Body body) {
  switch (texture.format()) {
    case TexelFormat::rgb32f:
      return body(std::integral_constant<TexelFormat, TexelFormat::rgb32f>{});
    case TexelFormat::srgb8:
      return body(std::integral_constant<TexelFormat, TexelFormat::srgb8>{});
    case TexelFormat::unorm8:
      return body(std::integral_constant<TexelFormat, TexelFormat::unorm8>{});
    case TexelFormat::unorm16:
      return body(std::integral_constant<TexelFormat, TexelFormat::unorm16>{});
  }
}

// Texture::gather for samples [0, count) of a run, into out. Out of line,
// cloned (ILLUM_LANES): AVX2 broadcasts a weight from memory, widens bytes
// and inserts floats in one instruction each (texture.cpp).
void gather(const Texture& texture, const FootprintLanes& f, int count, Rgb* out);

// Texture::gather for sample i of a run.
inline Rgb gather(const Texture& texture, const FootprintLanes& f, int i) {
  Rgb out;
  with_format(texture, [&](auto format) {
    out = weighted_sum_in<decltype(format)::value>(
        texture, f.taps[i], [&](int k) { return f.texel[k][i]; },
        [&](int k) { return f.weight[k][i]; });
  });
  return out;
}

// Texture::lod at each of `uv`'s samples, into out[0 .. uv.count).
void lods(const Texture& texture, const UvLanes& uv, float* out);

// Texture::footprint at each of `uv`'s samples, the level of detail given.
void footprints(const Texture& texture, const UvLanes& uv, const float* lod, const Sampler& sampler,
                FootprintLanes& out);

// TextureMap::footprint at each of `uv`'s samples, into out[0 .. uv.count).
void footprints(const TextureMap& map, const UvLanes& uv, FootprintLanes& out);

}  // namespace illum
