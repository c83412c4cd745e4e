#include "illum/texture.h"

#include "texture/png_guard.h"
#include "texture/texture_lanes.h"

#include "illum/fast_math.h"

#include <stb_image.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string_view>
#include <type_traits>

#include "core/assert.h"
#include "core/read_file.h"
#include "core/simd_clones.h"
#include "illum/error.h"
#include "illum/image.h"

namespace illum {

namespace {

// Texel index i folded into [0, n) by the wrap mode (GL 4.6, table 8.20).
int wrap_index(int i, int n, WrapMode mode) {
  switch (mode) {
    case WrapMode::repeat:
      // A power-of-two side (most textures) wraps by a mask, negatives too.
      return (n & (n - 1)) == 0 ? i & (n - 1) : ((i % n) + n) % n;
    case WrapMode::clamp:
      return std::clamp(i, 0, n - 1);
    case WrapMode::mirror: {
      int m = ((i % (2 * n)) + 2 * n) % (2 * n);
      return m < n ? m : 2 * n - 1 - m;
    }
  }
  return 0;
}

// A texel coordinate held within +-2^30 (NaN to -2^30), where floor_to_int
// is defined: that far out a float has no fraction left, so which texel a
// coordinate from beyond finds says nothing either way, but it must be a
// texel, with finite weights. (A max, then a min: one instruction each.)
ILLUM_INLINE inline float held(float x) {
  constexpr float kLimit = float(1 << 30);
  x = x > -kLimit ? x : -kLimit;
  return x < kLimit ? x : kLimit;
}

// Whether |u| and |v| are under `reach` in every lane, a NaN never: on the
// floats' bits (sign cleared, an order-keeping integer), a loop the compiler
// vectorizes.
ILLUM_INLINE inline bool within(const UvLanes& uv, float reach) {
  const int32_t limit = std::bit_cast<int32_t>(reach);
  int32_t outside = 0;
  for (int i = 0; i < uv.count; ++i)
    outside |= int32_t((std::bit_cast<int32_t>(uv.u[i]) & 0x7fffffff) >= limit) |
               int32_t((std::bit_cast<int32_t>(uv.v[i]) & 0x7fffffff) >= limit);
  return outside == 0;
}

// floor(x) as an int, for |x| <= 2^30: a truncation corrected below zero,
// without the baseline build's many-instruction floorf.
ILLUM_INLINE inline int floor_to_int(float x) {
  const int i = int(x);
  return i - (x < float(i) ? 1 : 0);
}

}  // namespace

namespace {

// Each byte's linear value: sRGB-decoded (IEC 61966-2-1) or v / 255, as the
// loader computed level 0's floats before texels were kept as bytes.
const float* srgb_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[std::size_t(v)] = linear_from_srgb(float(v) / 255.0f);
    return t;
  }();
  return table.data();
}

const float* unorm_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int v = 0; v < 256; ++v) t[std::size_t(v)] = float(v) / 255.0f;
    return t;
  }();
  return table.data();
}

// Linear -> the srgb8 code nearest in linear light, without a power: code
// c covers (mid[c-1], mid[c]], the midpoints between the table's values,
// and start[] gives for each 1/4096 of [0, 1] the lowest code there. The
// codes are at least 1/3300 apart in linear (the toe's 1/(255 * 12.92)), so
// the loop steps at most twice.
struct SrgbEncoder {
  std::array<float, 256> mid{};
  std::array<uint8_t, 4097> start{};

  SrgbEncoder() {
    const float* t = srgb_table();
    for (int c = 0; c < 255; ++c) mid[std::size_t(c)] = 0.5f * (t[c] + t[c + 1]);
    mid[255] = 2;  // above every value in [0, 1]
    int c = 0;
    for (int b = 0; b <= 4096; ++b) {
      while (float(b) / 4096 > mid[std::size_t(c)]) ++c;
      start[std::size_t(b)] = uint8_t(c);
    }
  }
  uint8_t operator()(float x) const {
    x = std::clamp(x, 0.0f, 1.0f);
    std::size_t c = start[std::size_t(x * 4096)];
    while (x > mid[c]) ++c;
    return uint8_t(c);
  }
};

const SrgbEncoder& srgb_encoder() {
  static const SrgbEncoder encoder;
  return encoder;
}

int bytes_per_texel(TexelFormat format) {
  switch (format) {
    case TexelFormat::rgb32f:
      return int(sizeof(Vec4));
    case TexelFormat::srgb8:
    case TexelFormat::unorm8:
      return 3;
    case TexelFormat::unorm16:
      return 6;
  }
  return 0;
}

// Past the last texel, so that any texel is one 8-byte read (texture_lanes.h).
constexpr std::size_t kPadding = 8;

std::size_t pyramid_texels(int width, int height) {
  std::size_t total = 0;
  for (int w = width, h = height;; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
    total += std::size_t(w) * std::size_t(h);
    if (w == 1 && h == 1) break;
  }
  return total;
}

// One row of the next level from rows a and b (2j and 2j + 1) of a level w
// texels wide: the 2x2 box, (a_i0 + a_i1 + b_i0 + b_i1) / 4 in that order,
// so the floats are those of the pyramid built as one float level after
// another. Four channels in one register (the fourth is padding).
void halve_rows(const Vec4* a, const Vec4* b, int w, int next_w, Vec4* out) {
  for (int i = 0; i < next_w; ++i) {
    const int i0 = std::min(2 * i, w - 1), i1 = std::min(2 * i + 1, w - 1);
#if defined(__SSE2__)
    const __m128 sum =
        _mm_add_ps(_mm_add_ps(_mm_add_ps(_mm_loadu_ps(&a[i0].x), _mm_loadu_ps(&a[i1].x)),
                              _mm_loadu_ps(&b[i0].x)),
                   _mm_loadu_ps(&b[i1].x));
    _mm_storeu_ps(&out[i].x, _mm_mul_ps(sum, _mm_set1_ps(0.25f)));
#else
    for (int c = 0; c < 4; ++c)
      (&out[i].x)[c] = ((&a[i0].x)[c] + (&a[i1].x)[c] + (&b[i0].x)[c] + (&b[i1].x)[c]) * 0.25f;
#endif
  }
}

// Rounds v in [0, 1] to the nearest of `levels` + 1 steps.
uint32_t to_unorm(float v, float levels) {
  return uint32_t(std::clamp(v, 0.0f, 1.0f) * levels + 0.5f);
}

}  // namespace

void Texture::make_levels(int width, int height) {
  power_of_two_ = (width & (width - 1)) == 0 && (height & (height - 1)) == 0;
  std::size_t first = 0;
  for (int w = width, h = height;; w = std::max(1, w / 2), h = std::max(1, h / 2)) {
    levels_.push_back({w, h, first});
    first += std::size_t(w) * std::size_t(h);
    if (w == 1 && h == 1) break;
  }
  texel_count_ = first;
}

std::uint64_t Texture::storage_bytes(int width, int height, TexelFormat format) {
  const std::uint64_t texels = pyramid_texels(width, height);
  return texels * std::uint64_t(bytes_per_texel(format)) +
         (format == TexelFormat::rgb32f ? 0 : kPadding);
}

void MallocFree::operator()(unsigned char* p) const {
  std::free(p);
}

namespace {

MallocBytes copy_level0(int width, int height, TexelFormat format, const void* level0) {
  const std::size_t size =
      std::size_t(width) * std::size_t(height) * std::size_t(bytes_per_texel(format));
  MallocBytes bytes(static_cast<unsigned char*>(std::malloc(size)));
  if (!bytes) throw std::bad_alloc();
  std::memcpy(bytes.get(), level0, size);
  return bytes;
}

}  // namespace

Texture::Texture(int width, int height, std::vector<Rgb> texels) {
  make_levels(width, height);
  floats_.resize(texel_count_);
  build_pyramid(texels.data());
}

Texture::Texture(int width, int height, TexelFormat format, const void* level0)
    : Texture(width, height, format, copy_level0(width, height, format, level0)) {}

Texture::Texture(int width, int height, TexelFormat format, MallocBytes level0) : format_(format) {
  ILLUM_ASSERT(format != TexelFormat::rgb32f, "packed formats only");
  make_levels(width, height);
  byte_count_ = std::size_t(storage_bytes(width, height, format));
  // The mips are written before they are read, so the growth is left
  // uninitialized: no memset of the 4 MiB they take for a 2048^2 map.
  void* grown = std::realloc(level0.get(), byte_count_);
  if (!grown) throw std::bad_alloc();  // level0 still owns the old block
  (void)level0.release();
  bytes_.reset(static_cast<unsigned char*>(grown));
  std::memset(bytes_.get() + byte_count_ - kPadding, 0, kPadding);
  if (format == TexelFormat::srgb8) table_ = srgb_table();
  if (format == TexelFormat::unorm8) table_ = unorm_table();
  build_pyramid(nullptr);
}

Rgb Texture::texel(std::size_t index) const {
  switch (format_) {
    case TexelFormat::rgb32f:
      return floats_[index].xyz();
    case TexelFormat::srgb8:
    case TexelFormat::unorm8: {
      const unsigned char* p = bytes_.get() + 3 * index;
      return {table_[p[0]], table_[p[1]], table_[p[2]]};
    }
    case TexelFormat::unorm16: {
      uint16_t v[3];
      std::memcpy(v, bytes_.get() + 6 * index, sizeof v);
      return {float(v[0]) / 65535.0f, float(v[1]) / 65535.0f, float(v[2]) / 65535.0f};
    }
  }
  return {};
}

// Level 0 is stored as given; the pyramid is then built row by row: each
// level keeps its last even row, and with the odd row after it makes the
// next level's row (a level of height 1 pairs its one row with itself; an
// odd height's last row takes no part, as in the 2x2 box rounding down).
// So only two float rows a level are held, never a float level.
void Texture::build_pyramid(const Rgb* float_level0) {
  const std::size_t bpt = std::size_t(bytes_per_texel(format_));
  std::vector<std::vector<Vec4>> pending(levels_.size()), row(levels_.size());
  for (std::size_t l = 0; l < levels_.size(); ++l) {
    pending[l].resize(std::size_t(levels_[l].width));
    row[l].resize(std::size_t(levels_[l].width));
  }
  const SrgbEncoder* encoder = format_ == TexelFormat::srgb8 ? &srgb_encoder() : nullptr;
  auto store = [&](std::size_t l, int j) {
    const Level& level = levels_[l];
    const std::size_t first = level.first + std::size_t(j) * std::size_t(level.width);
    for (int i = 0; i < level.width; ++i) {
      const Vec4& v = row[l][std::size_t(i)];
      unsigned char* p = bytes_ ? bytes_.get() + (first + std::size_t(i)) * bpt : nullptr;
      switch (format_) {
        case TexelFormat::rgb32f:
          floats_[first + std::size_t(i)] = v;
          break;
        case TexelFormat::srgb8:
          p[0] = (*encoder)(v.x), p[1] = (*encoder)(v.y), p[2] = (*encoder)(v.z);
          break;
        case TexelFormat::unorm8:
          p[0] = uint8_t(to_unorm(v.x, 255)), p[1] = uint8_t(to_unorm(v.y, 255)),
          p[2] = uint8_t(to_unorm(v.z, 255));
          break;
        case TexelFormat::unorm16: {
          const uint16_t u[3] = {uint16_t(to_unorm(v.x, 65535)), uint16_t(to_unorm(v.y, 65535)),
                                 uint16_t(to_unorm(v.z, 65535))};
          std::memcpy(p, u, sizeof u);
          break;
        }
      }
    }
  };
  // Row j of level l is in row[l]: store it (level 0 is stored), and pass it on.
  auto push = [&](auto& self, std::size_t l, int j) -> void {
    if (l > 0) store(l, j);
    if (l + 1 == levels_.size()) return;
    const Level& level = levels_[l];
    if (level.height > 1 && j % 2 == 0) {
      std::swap(pending[l], row[l]);
      return;
    }
    const std::vector<Vec4>& a = level.height > 1 ? pending[l] : row[l];
    halve_rows(a.data(), row[l].data(), level.width, levels_[l + 1].width, row[l + 1].data());
    self(self, l + 1, j / 2);
  };
  const int w = levels_[0].width;
  for (int j = 0; j < levels_[0].height; ++j) {
    const std::size_t first = std::size_t(j) * std::size_t(w);
    Vec4* out = row[0].data();
    // Decoded as texel() does, one branch a row: the call and switch per
    // texel were a tenth of DamagedHelmet's load.
    if (float_level0) {
      for (int i = 0; i < w; ++i) {
        const Rgb& t = float_level0[first + std::size_t(i)];
        out[i] = {t.x, t.y, t.z, 0};
      }
      store(0, j);
    } else if (table_) {
      const unsigned char* p = bytes_.get() + 3 * first;
      for (int i = 0; i < w; ++i, p += 3) out[i] = {table_[p[0]], table_[p[1]], table_[p[2]], 0};
    } else {
      for (int i = 0; i < w; ++i) {
        const Rgb t = texel(first + std::size_t(i));
        out[i] = {t.x, t.y, t.z, 0};
      }
    }
    push(push, 0, j);
  }
}

void Texture::add_nearest(int level, Vec2 uv, const Sampler& sampler, TexelFootprint& f) const {
  const Level& l = levels_[std::size_t(level)];
  // v runs up the image, rows down it.
  const int i = wrap_index(floor_to_int(held(uv.x * float(l.width))), l.width, sampler.wrap_u);
  const int j =
      wrap_index(floor_to_int(held((1 - uv.y) * float(l.height))), l.height, sampler.wrap_v);
  f.texel[f.taps] = uint32_t(l.first) + uint32_t(j) * uint32_t(l.width) + uint32_t(i);
  f.weight[f.taps++] = 1;
}

void Texture::add_bilinear(int level, Vec2 uv, const Sampler& sampler, float weight,
                           TexelFootprint& f) const {
  const Level& l = levels_[std::size_t(level)];
  const float x = held(uv.x * float(l.width) - 0.5f), y = held((1 - uv.y) * float(l.height) - 0.5f);
  const int i0 = floor_to_int(x), j0 = floor_to_int(y);
  const float a = x - float(i0), b = y - float(j0);
  // The second texel of each pair: under repeat, the one after the first
  // wrapped (no second division).
  auto pair = [](int i, int n, WrapMode mode) {
    int first = wrap_index(i, n, mode);
    int second =
        mode == WrapMode::repeat ? (first + 1 < n ? first + 1 : 0) : wrap_index(i + 1, n, mode);
    return std::pair{uint32_t(first), uint32_t(second)};
  };
  const auto [ia, ib] = pair(i0, l.width, sampler.wrap_u);
  const auto [ja, jb] = pair(j0, l.height, sampler.wrap_v);
  ILLUM_ASSERT(ia < uint32_t(l.width) && ib < uint32_t(l.width) && ja < uint32_t(l.height) &&
                   jb < uint32_t(l.height),
               "wrap_index folds a texel index into its level");
  const uint32_t w = uint32_t(l.width), row_a = uint32_t(l.first) + ja * w,
                 row_b = uint32_t(l.first) + jb * w;
  const uint32_t texels[4] = {row_a + ia, row_a + ib, row_b + ia, row_b + ib};
  const float weights[4] = {(1 - a) * (1 - b), a * (1 - b), (1 - a) * b, a * b};
  for (int k = 0; k < 4; ++k) {
    f.texel[f.taps] = texels[k];
    f.weight[f.taps++] = weights[k] * weight;
  }
}

TexelFootprint Texture::footprint(Vec2 uv, float lod, const Sampler& sampler) const {
  TexelFootprint f;
  switch (sampler.filter) {
    case TextureFilter::nearest:
      add_nearest(0, uv, sampler, f);
      return f;
    case TextureFilter::bilinear:
      add_bilinear(0, uv, sampler, 1, f);
      return f;
    case TextureFilter::trilinear:
      break;
  }
  // GL_LINEAR_MIPMAP_LINEAR, with GL_LINEAR for magnification (lod <= 0).
  const float top = float(levels_.size() - 1);
  if (!(lod > 0)) {
    add_bilinear(0, uv, sampler, 1, f);
    return f;
  }
  float l = std::min(lod, top);
  int l0 = floor_to_int(l);
  int l1 = std::min(l0 + 1, int(top));
  float frac = l - float(l0);
  if (frac == 0 || l1 == l0) {
    add_bilinear(l0, uv, sampler, 1, f);
    return f;
  }
  add_bilinear(l0, uv, sampler, 1 - frac, f);
  add_bilinear(l1, uv, sampler, frac, f);
  return f;
}

namespace {

// OpenGL's level of detail for a texture of w x h texels: log2 of the longer
// texel-space derivative, from the squared lengths (log2(sqrt(a)) =
// log2(a) / 2, without hypot's call: texel-space derivatives are far from
// overflowing). log2 x = ln x / ln 2, through the shading loops' logarithm
// (relative error 2e-7; libm's log2f is a call, which would keep the batch
// loop from vectorizing).
[[gnu::always_inline]] inline float level_of_detail(float w, float h, float du_dx, float dv_dx,
                                                    float du_dy, float dv_dy) {
  const float along_x = du_dx * w * du_dx * w + dv_dx * h * dv_dx * h;
  const float along_y = du_dy * w * du_dy * w + dv_dy * h * dv_dy * h;
  const float rho2 = std::max(along_x, along_y);
  return rho2 > 1e-30f ? fast::log(rho2) * (0.5f / 0.693147180559945f) : -128.0f;
}

}  // namespace

float Texture::lod(Vec2 duv_dx, Vec2 duv_dy) const {
  return level_of_detail(float(width()), float(height()), duv_dx.x, duv_dx.y, duv_dy.x, duv_dy.y);
}

Rgb Texture::gather(const TexelFootprint& f) const {
  Rgb out;
  with_format(*this, [&](auto format) {
    out = weighted_sum_in<decltype(format)::value>(
        *this, f.taps, [&](int k) { return f.texel[k]; }, [&](int k) { return f.weight[k]; });
  });
  return out;
}

ILLUM_LANES void gather(const Texture& texture, const FootprintLanes& f, int count, Rgb* out) {
  with_format(texture, [&](auto format) ILLUM_INLINE {
    for (int i = 0; i < count; ++i) {
      auto texel = [&](int k) ILLUM_INLINE { return f.texel[k][i]; };
      auto weight = [&](int k) ILLUM_INLINE { return f.weight[k][i]; };
#if defined(__SSE2__)
      store_rgb(weighted_sum_register<decltype(format)::value>(texture, f.taps[i], texel, weight),
                out[i]);
#else
      out[i] = weighted_sum_in<decltype(format)::value>(texture, f.taps[i], texel, weight);
#endif
    }
  });
}

// Cloned (ILLUM_LANES): eight lanes where AVX2 has them, four in SSE2.
ILLUM_LANES void lods(const Texture& texture, const UvLanes& uv, float* out) {
  const float w = float(texture.width()), h = float(texture.height());
  for (int i = 0; i < uv.count; ++i)
    out[i] = level_of_detail(w, h, uv.du_dx[i], uv.dv_dx[i], uv.du_dy[i], uv.dv_dy[i]);
}

namespace {

// A mip level's shape as the lane loops read it.
struct LevelShape {
  uint32_t width, height, first;
};

// add_bilinear() for sample i on level l of a repeated texture with sides
// of powers of two, scaled by `weight`, into taps [tap, tap + 4): the same
// arithmetic without branches or calls, so the same texels and weights.
ILLUM_INLINE inline void bilinear_taps(const UvLanes& uv, int i, LevelShape l, float weight,
                                       int tap, FootprintLanes& out) {
  // Through int32_t: the same float (a side is below 2^31), in one
  // conversion a lane where SSE2 has none from unsigned (seven instructions).
  const float x = uv.u[i] * float(int32_t(l.width)) - 0.5f,
              y = (1 - uv.v[i]) * float(int32_t(l.height)) - 0.5f;
  const int i0 = floor_to_int(x), j0 = floor_to_int(y);
  const float a = x - float(i0), b = y - float(j0);
  // wrap_index's mask, and the next texel wrapped.
  const uint32_t ia = uint32_t(i0) & (l.width - 1), ib = (ia + 1) & (l.width - 1);
  const uint32_t ja = uint32_t(j0) & (l.height - 1), jb = (ja + 1) & (l.height - 1);
  const uint32_t row_a = l.first + ja * l.width, row_b = l.first + jb * l.width;
  out.texel[tap][i] = row_a + ia;
  out.texel[tap + 1][i] = row_a + ib;
  out.texel[tap + 2][i] = row_b + ia;
  out.texel[tap + 3][i] = row_b + ib;
  out.weight[tap][i] = (1 - a) * (1 - b) * weight;
  out.weight[tap + 1][i] = a * (1 - b) * weight;
  out.weight[tap + 2][i] = (1 - a) * b * weight;
  out.weight[tap + 3][i] = a * b * weight;
}

// GL_LINEAR_MIPMAP_LINEAR's level at a sample, with GL_LINEAR for
// magnification (footprint()'s), at most `top`.
ILLUM_INLINE inline float level_at(float lod, float top) {
  return lod > 0 ? std::min(lod, top) : 0.0f;
}

// The lanes where every sample's first level is l0: the two levels' shapes
// are the run's, so the loop has no per-lane look-ups and is cloned for
// AVX2 and AVX-512 (most runs: the level of detail changes slowly across
// the screen). `blends` is whether level l0 has a level above it.
ILLUM_LANES void footprints_on_levels(const UvLanes& uv, const float* lod, float top, int l0,
                                      LevelShape first, LevelShape second, bool blends,
                                      FootprintLanes& __restrict out) {
  // Two loops: with the test inside, the loop had control flow and stayed scalar.
  auto run = [&](auto blend) ILLUM_INLINE {
    for (int i = 0; i < uv.count; ++i) {
      const float frac = blend ? level_at(lod[i], top) - float(l0) : 0.0f;
      out.taps[i] = frac == 0 ? 4 : 8;
      bilinear_taps(uv, i, first, 1 - frac, 0, out);
      bilinear_taps(uv, i, second, frac, 4, out);
    }
  };
  blends ? run(std::true_type{}) : run(std::false_type{});
}

}  // namespace

// Not cloned for AVX2 as lods is: its clone took 880M instructions of
// textured.json's 3 frames where the SSE2 build takes 513M (the per-lane
// level shapes become emulated gathers). Runs on one level pair take
// footprints_on_levels.
void footprints(const Texture& texture, const UvLanes& uv, const float* lod, const Sampler& sampler,
                FootprintLanes& out) {
  const std::vector<Texture::Level>& levels = texture.levels();
  // The lanes skip held(): they are taken only when no coordinate needs it
  // (|u|, |v| < 2^29 / the longer side keeps |x|, |y| under 2^30).
  const bool lanes =
      texture.sides_are_powers_of_two() && sampler.wrap_u == WrapMode::repeat &&
      sampler.wrap_v == WrapMode::repeat && sampler.filter != TextureFilter::nearest &&
      within(uv, float(1 << 29) / float(std::max(texture.width(), texture.height())));
  if (!lanes) {
    for (int i = 0; i < uv.count; ++i) {
      const TexelFootprint f = texture.footprint({uv.u[i], uv.v[i]}, lod[i], sampler);
      out.taps[i] = f.taps;
      for (int k = 0; k < f.taps; ++k) {
        out.texel[k][i] = f.texel[k];
        out.weight[k][i] = f.weight[k];
      }
    }
    return;
  }
  LevelShape shape[32];
  for (std::size_t l = 0; l < levels.size(); ++l)
    shape[l] = {uint32_t(levels[l].width), uint32_t(levels[l].height), uint32_t(levels[l].first)};
  // Bilinear filtering reads level 0 whatever the level of detail.
  const float top = sampler.filter == TextureFilter::trilinear ? float(levels.size() - 1) : 0.0f;
  const int top_level = int(levels.size()) - 1;
  int lowest = top_level, highest = 0;
  for (int i = 0; i < uv.count; ++i) {
    const int l0 = int(level_at(lod[i], top));  // >= 0
    lowest = std::min(lowest, l0);
    highest = std::max(highest, l0);
  }
  if (lowest == highest) {
    const int l1 = std::min(lowest + 1, top_level);
    footprints_on_levels(uv, lod, top, lowest, shape[lowest], shape[l1], l1 != lowest, out);
    return;
  }
  for (int i = 0; i < uv.count; ++i) {
    // A blend with no weight on the second level reads only the first.
    const float l = level_at(lod[i], top);
    const int l0 = int(l);
    const int l1 = std::min(l0 + 1, top_level);
    const float frac = l1 == l0 ? 0.0f : l - float(l0);
    out.taps[i] = frac == 0 ? 4 : 8;
    bilinear_taps(uv, i, shape[l0], 1 - frac, 0, out);
    bilinear_taps(uv, i, shape[l1], frac, 4, out);
  }
}

void footprints(const TextureMap& map, const UvLanes& uv, FootprintLanes& out) {
  const UvTransform& transform = map.transform;
  float lod[UvLanes::kCapacity];
  if (transform.identity()) {
    lods(*map.image, uv, lod);
    footprints(*map.image, uv, lod, map.sampler, out);
    return;
  }
  UvLanes moved;
  moved.count = uv.count;
  for (int i = 0; i < uv.count; ++i) {
    const Vec2 at = transform.apply({uv.u[i], uv.v[i]});
    const Vec2 dx = transform.linear({uv.du_dx[i], uv.dv_dx[i]});
    const Vec2 dy = transform.linear({uv.du_dy[i], uv.dv_dy[i]});
    moved.u[i] = at.x;
    moved.v[i] = at.y;
    moved.du_dx[i] = dx.x;
    moved.dv_dx[i] = dx.y;
    moved.du_dy[i] = dy.x;
    moved.dv_dy[i] = dy.y;
  }
  lods(*map.image, moved, lod);
  footprints(*map.image, moved, lod, map.sampler, out);
}

namespace {

// Decodes through stb_image from memory: files are read by
// read_regular_file, which refuses FIFOs and devices and bounds the size.
struct ImageSource {
  const std::string& name;
  const unsigned char* bytes = nullptr;
  std::size_t size = 0;

  bool info(int& w, int& h, int& c) const {
    return stbi_info_from_memory(bytes, int(size), &w, &h, &c) != 0;
  }
  bool is_16_bit() const { return stbi_is_16_bit_from_memory(bytes, int(size)) != 0; }
  stbi_us* load_16(int& w, int& h, int& c) const {
    return stbi_load_16_from_memory(bytes, int(size), &w, &h, &c, 3);
  }
  stbi_uc* load_8(int& w, int& h, int& c) const {
    return stbi_load_from_memory(bytes, int(size), &w, &h, &c, 3);
  }
};

// Whether stb_image's failure on a w x h image is memory running out: it
// names a failed malloc "outofmem", but sets no reason at all when its
// inflate buffer cannot be had (the one left is stale). So: when what it
// needed at once (inflated rows and output) cannot be allocated now either.
bool memory_ran_out(int w, int h, bool wide) {
  const char* reason = stbi_failure_reason();
  if (reason && std::string_view(reason) == "outofmem") return true;
  const std::size_t output = std::size_t(w) * std::size_t(h) * 3 * (wide ? 2 : 1);
  void* volatile probe = std::malloc(2 * output + std::size_t(h));
  const bool failed = probe == nullptr;
  std::free(probe);
  return failed;
}

// Running out of memory is not the file's fault: std::bad_alloc (exit 4),
// not an InputError (exit 1).
[[noreturn]] void fail_decoding(const std::string& name, int w, int h, bool wide) {
  if (w > 0 && h > 0 && memory_ran_out(w, h, wide)) throw std::bad_alloc();
  const char* reason = stbi_failure_reason();
  throw InputError(name, "", std::string("cannot read image: ") + (reason ? reason : "unknown"));
}

// At most what decoding a w x h image holds at once: stb's output and its
// inflated rows or component planes (3 channels of up to 2 bytes each), and
// the pyramid in the texels' format (its float rows are a few KiB).
std::uint64_t decoding_bytes(int w, int h, TexelFormat format) {
  const std::uint64_t texels = std::uint64_t(w) * std::uint64_t(h);
  return texels * 2 * 6 + Texture::storage_bytes(w, h, format);
}

// A PNG's pixel data inflates to at most 1032 times its deflate stream
// (RFC 1951: at best a 258-byte match in two bits), so a header that claims
// more rows than the file's bytes can hold is a truncated or hostile file,
// refused from its IHDR (PNG 1.2, 11.2.2) before anything is allocated.
//
// Every chunk's length (PNG 1.2, 5.3: 4 bytes, big-endian, then the type,
// the data and a CRC) must also fit in the bytes after it: stb_image grows
// its buffer of IDAT data to a chunk's claimed length before it reads it,
// so a 34 KiB file claiming a 2 GiB chunk made it allocate 2 GiB (found by
// fuzz_image). Such a file is refused before stb sees it.
void check_png_fits_its_file(const ImageSource& src, int w, int h) {
  static constexpr unsigned char kMagic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (src.size < 26 || !std::equal(kMagic, kMagic + 8, src.bytes)) return;
  for (std::size_t at = 8; at + 8 <= src.size;) {
    const unsigned char* chunk = src.bytes + at;
    const std::uint64_t length = std::uint64_t(chunk[0]) << 24 | std::uint64_t(chunk[1]) << 16 |
                                 std::uint64_t(chunk[2]) << 8 | std::uint64_t(chunk[3]);
    const std::uint64_t room = src.size - at - 8;
    if (length > room)
      throw InputError(src.name, "",
                       "PNG chunk at byte " + std::to_string(at) + " claims " +
                           std::to_string(length) + " bytes, where " + std::to_string(room) +
                           " are left: truncated");
    if (std::equal(chunk + 4, chunk + 8, "IEND")) break;
    at += 12 + std::size_t(length);
  }
  const unsigned depth = src.bytes[24], colour_type = src.bytes[25];
  const unsigned samples = colour_type == 2 ? 3 : colour_type == 4 ? 2 : colour_type == 6 ? 4 : 1;
  // Each row: a filter byte and its packed samples (interlacing adds more).
  const std::uint64_t row_bytes = 1 + (std::uint64_t(w) * samples * depth + 7) / 8;
  const std::uint64_t least = row_bytes * std::uint64_t(h) / 1032;
  if (least > src.size)
    throw InputError(src.name, "",
                     "claims " + std::to_string(w) + " x " + std::to_string(h) +
                         " texels, which its " + std::to_string(src.size) +
                         " bytes cannot hold (at least " + std::to_string(least) +
                         " compressed): truncated");
}

// An image's size from its header, checked against the side limit.
void read_header(const ImageSource& src, int& w, int& h, int& channels) {
  if (src.size > std::size_t(INT32_MAX)) throw InputError(src.name, "", "image too large");
  if (!src.info(w, h, channels)) fail_decoding(src.name, 0, 0, false);
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide)
    throw InputError(src.name, "",
                     "image of " + std::to_string(w) + " x " + std::to_string(h) +
                         " texels exceeds the limit of " + std::to_string(kMaxTextureSide));
}

// A 16-bit colour map's values made linear, still 16 bits (an error of at
// most 1/131070, where 8 bits would lose the dark end): through a table of
// every value once the image has more channel values than the table.
void linearize_16(stbi_us* data, std::size_t values) {
  auto convert = [](stbi_us v) {
    return stbi_us(to_unorm(linear_from_srgb(float(v) / 65535.0f), 65535));
  };
  if (values < 65536) {
    for (std::size_t i = 0; i < values; ++i) data[i] = convert(data[i]);
    return;
  }
  std::vector<stbi_us> table(65536);
  for (std::size_t v = 0; v < table.size(); ++v) table[v] = convert(stbi_us(v));
  for (std::size_t i = 0; i < values; ++i) data[i] = table[data[i]];
}

// 16-bit images keep 16 bits; 8-bit colour maps their sRGB bytes.
TexelFormat texel_format(const ImageSource& src, bool srgb) {
  return src.is_16_bit() ? TexelFormat::unorm16 : srgb ? TexelFormat::srgb8 : TexelFormat::unorm8;
}

std::shared_ptr<const Texture> decode(const ImageSource& src, bool srgb,
                                      const TextureReservation& reserve) {
  const std::string& name = src.name;
  int w = 0, h = 0, channels = 0;
  read_header(src, w, h, channels);
  const bool wide = src.is_16_bit();
  const TexelFormat format = texel_format(src, srgb);
  if (reserve) reserve(w, h, decoding_bytes(w, h, format));
  check_png_fits_its_file(src, w, h);
  if (wide) {
    MallocBytes data(reinterpret_cast<unsigned char*>(src.load_16(w, h, channels)));
    if (!data) fail_decoding(name, w, h, true);
    if (srgb)
      linearize_16(reinterpret_cast<stbi_us*>(data.get()), std::size_t(w) * std::size_t(h) * 3);
    return std::make_shared<const Texture>(w, h, format, std::move(data));
  }
  MallocBytes data(src.load_8(w, h, channels));
  if (!data) fail_decoding(name, w, h, false);
  return std::make_shared<const Texture>(w, h, format, std::move(data));
}

// The image's alpha channel as a data map (alpha in r, g and b), or nullptr
// when it has none. With `grey_without_alpha`, an image without alpha gives
// its first channel instead (an MTL map_d may be either kind).
std::shared_ptr<const Texture> decode_alpha(const ImageSource& src, bool grey_without_alpha,
                                            const TextureReservation& reserve) {
  const std::string& name = src.name;
  int w = 0, h = 0, channels = 0;
  read_header(src, w, h, channels);
  const bool has_alpha = channels == 2 || channels == 4;
  if (!has_alpha && !grey_without_alpha) return nullptr;
  if (reserve) reserve(w, h, decoding_bytes(w, h, TexelFormat::unorm8));
  check_png_fits_its_file(src, w, h);
  // 8 bits per channel: a 16-bit image's alpha is rounded to 1/255.
  stbi_uc* data = stbi_load_from_memory(src.bytes, int(src.size), &w, &h, &channels, 4);
  if (!data) fail_decoding(name, w, h, false);
  const std::size_t count = std::size_t(w) * std::size_t(h);
  const std::size_t channel = has_alpha ? 3 : 0;
  // In place: texel i's three bytes are written after texel i's four are read.
  for (std::size_t i = 0; i < count; ++i)
    data[3 * i] = data[3 * i + 1] = data[3 * i + 2] = data[4 * i + channel];
  return std::make_shared<const Texture>(w, h, TexelFormat::unorm8, MallocBytes(data));
}

}  // namespace

void check_png_fits_its_file(const std::string& name, const unsigned char* bytes, std::size_t size,
                             int w, int h) {
  check_png_fits_its_file(ImageSource{name, bytes, size}, w, h);
}

std::shared_ptr<const Texture> load_alpha_from_memory(const unsigned char* bytes, std::size_t size,
                                                      const std::string& name,
                                                      const TextureReservation& reserve) {
  return decode_alpha(ImageSource{name, bytes, size}, false, reserve);
}

std::shared_ptr<const Texture> load_opacity_from_memory(const unsigned char* bytes,
                                                        std::size_t size, const std::string& name,
                                                        const TextureReservation& reserve) {
  return decode_alpha(ImageSource{name, bytes, size}, true, reserve);
}

std::shared_ptr<const Texture> load_texture(const std::filesystem::path& path, bool srgb,
                                            const TextureReservation& reserve) {
  const std::string name = path.string();
  std::string bytes = read_regular_file(path, name, kMaxImageFileBytes);
  return decode(
      ImageSource{name, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, srgb,
      reserve);
}

TextureHeader texture_header(const unsigned char* bytes, std::size_t size, const std::string& name,
                             bool srgb) {
  const ImageSource src{name, bytes, size};
  TextureHeader header;
  int channels = 0;
  read_header(src, header.width, header.height, channels);
  header.bytes = decoding_bytes(header.width, header.height, texel_format(src, srgb));
  return header;
}

std::shared_ptr<const Texture> load_texture_from_memory(const unsigned char* bytes,
                                                        std::size_t size, const std::string& name,
                                                        bool srgb,
                                                        const TextureReservation& reserve) {
  return decode(ImageSource{name, bytes, size}, srgb, reserve);
}

}  // namespace illum
