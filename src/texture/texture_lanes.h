// Texture lookups for a run of samples at once: the level of detail and the
// footprints in SIMD lanes, and the weighted sums in SSE registers. Each
// gives what the scalar lookup of illum/texture.h gives for each sample.
#pragma once

#include "illum/texture.h"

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

// The sum over k < taps of texture.texels()[texel(k)] * weight(k).
template <class TexelOf, class WeightOf>
[[gnu::always_inline]] inline Rgb weighted_sum(const Texture& texture, int taps, TexelOf texel,
                                               WeightOf weight) {
  const Vec4* texels = texture.texels().data();
#if defined(__SSE2__)
  // The scalar loop's sums, the three channels in one register.
  __m128 sum = _mm_setzero_ps();
  for (int k = 0; k < taps; ++k)
    sum = _mm_add_ps(sum, _mm_mul_ps(_mm_loadu_ps(&texels[texel(k)].x), _mm_set1_ps(weight(k))));
  alignas(16) float out[4];
  _mm_store_ps(out, sum);
  return {out[0], out[1], out[2]};
#else
  Rgb sum{};
  for (int k = 0; k < taps; ++k) sum += texels[texel(k)].xyz() * weight(k);
  return sum;
#endif
}

// Texture::gather for sample i of a run.
[[gnu::always_inline]] inline Rgb gather(const Texture& texture, const FootprintLanes& f, int i) {
  return weighted_sum(
      texture, f.taps[i], [&](int k) { return f.texel[k][i]; },
      [&](int k) { return f.weight[k][i]; });
}

// Texture::lod at each of `uv`'s samples, into out[0 .. uv.count).
void lods(const Texture& texture, const UvLanes& uv, float* out);

// Texture::footprint at each of `uv`'s samples, the level of detail given.
void footprints(const Texture& texture, const UvLanes& uv, const float* lod, const Sampler& sampler,
                FootprintLanes& out);

// TextureMap::footprint at each of `uv`'s samples, into out[0 .. uv.count).
void footprints(const TextureMap& map, const UvLanes& uv, FootprintLanes& out);

}  // namespace illum
