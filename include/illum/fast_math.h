// Branch-free exp, log and pow on floats, for loops over a batch of points
// that the compiler vectorizes (a call to libm's powf cannot be). The
// polynomials are Cephes's expf and logf (S. L. Moshier, "Methods and
// Programs for Mathematical Functions", 1989), as SIMD libraries use them;
// relative error about 2e-7 on each.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

namespace illum::fast {

// ln x for x > 0 (normal numbers).
[[gnu::always_inline]] inline float log(float x) {
  const uint32_t bits = std::bit_cast<uint32_t>(x);
  float e = float(int((bits >> 23) & 0xff) - 126);
  float m = std::bit_cast<float>((bits & 0x007fffffu) | 0x3f000000u);  // [0.5, 1)
  // Keep the mantissa in [sqrt(1/2), sqrt(2)) so that the series converges
  // fast: below sqrt(1/2), 2m - 1 and e - 1, else m - 1 and e. Selected with
  // a bit mask, not a ?: which GCC turned into a branch and then, joining
  // the arms again in the vectorized loops, into the whole polynomial
  // computed on both. (m - 1) + m is 2m - 1 exactly (Sterbenz: both steps
  // are exact), and adding +0 changes nothing, so the values are the same.
  const uint32_t small = 0u - uint32_t(m < 0.707106781186547524f);
  e -= std::bit_cast<float>(std::bit_cast<uint32_t>(1.0f) & small);
  m = (m - 1) + std::bit_cast<float>(std::bit_cast<uint32_t>(m) & small);
  const float z = m * m;
  float y = 7.0376836292e-2f;
  y = y * m - 1.1514610310e-1f;
  y = y * m + 1.1676998740e-1f;
  y = y * m - 1.2420140846e-1f;
  y = y * m + 1.4249322787e-1f;
  y = y * m - 1.6668057665e-1f;
  y = y * m + 2.0000714765e-1f;
  y = y * m - 2.4999993993e-1f;
  y = y * m + 3.3333331174e-1f;
  y = y * m * z;
  y += e * -2.12194440e-4f;  // ln 2 in two parts, the small one first
  y -= 0.5f * z;
  return m + y + e * 0.693359375f;
}

// e^x; 0 below -87 and inf above 88.
[[gnu::always_inline]] inline float exp(float x) {
  const bool underflows = x < -87.0f;
  x = std::max(-87.0f, std::min(x, 88.0f));  // minps and maxps
  // x = n ln 2 + r, |r| <= ln 2 / 2.
  const float n = std::floor(x * 1.44269504088896341f + 0.5f);
  x -= n * 0.693359375f;
  x -= n * -2.12194440e-4f;
  const float z = x * x;
  float y = 1.9875691500e-4f;
  y = y * x + 1.3981999507e-3f;
  y = y * x + 8.3334519073e-3f;
  y = y * x + 4.1665795894e-2f;
  y = y * x + 1.6666665459e-1f;
  y = y * x + 5.0000001201e-1f;
  y = y * z + x + 1.0f;
  const float scale = std::bit_cast<float>(uint32_t(int(n) + 127) << 23);
  return underflows ? 0.0f : y * scale;
}

// x^p for x >= 0 and p > 0: 0 at x = 0 (callers treat p = 0 apart: 0^0 = 1).
[[gnu::always_inline]] inline float pow(float x, float p) {
  const float r = fast::exp(p * fast::log(x > 1e-30f ? x : 1.0f));
  return x > 1e-30f ? r : 0.0f;
}

// The exponent of a shading loop, the same at every point: x^p by
// fast::pow for any p, or, for a whole p in [1, 255], by repeated squaring
// (Knuth, TAOCP vol. 2, 4.6.3): at most 7 squarings and 8 products of
// exact 1s or squares, where the logarithm and exponential are some 40
// operations. Each product rounds once, so for x in [0, 1] the result is
// within (p + 8) 2^-24 of the exact power (3e-6 at p = 40): as close as
// fast::pow, and far below an 8-bit channel's 1/255.
struct AnyPower {
  float p;
  [[gnu::always_inline]] float operator()(float x) const { return fast::pow(x, p); }
};
template <int kBits>  // p < 2^kBits
struct WholePower {
  uint32_t p;
  [[gnu::always_inline]] float operator()(float x) const {
    float r = (p & 1u) ? x : 1.0f;
    for (int k = 1; k < kBits; ++k) {
      x *= x;
      r *= ((p >> k) & 1u) ? x : 1.0f;
    }
    return r;
  }
};

// Calls f with the fastest of the powers above that computes x^p.
template <class F>
[[gnu::always_inline]] inline void with_power(float p, F&& f) {
  const bool whole = p >= 1 && p <= 255 && p == std::floor(p);
  const uint32_t n = whole ? uint32_t(p) : 0;
  if (!whole)
    f(AnyPower{p});
  else if (n < 16)
    f(WholePower<4>{n});
  else if (n < 64)
    f(WholePower<6>{n});
  else
    f(WholePower<8>{n});
}

}  // namespace illum::fast
