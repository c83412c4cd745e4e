#include "illum/texture.h"

#include "illum/fast_math.h"

#include <stb_image.h>

#include <algorithm>
#include <array>
#include <cmath>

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

// floor(x) as an int: a truncation corrected below zero, without the
// baseline build's many-instruction floorf.
int floor_to_int(float x) {
  const int i = int(x);
  return i - (x < float(i) ? 1 : 0);
}

}  // namespace

Texture::Texture(int width, int height, std::vector<Rgb> texels) {
  levels_.push_back({width, height, std::move(texels)});
  while (levels_.back().width > 1 || levels_.back().height > 1) {
    const Level& src = levels_.back();
    Level dst{std::max(1, src.width / 2), std::max(1, src.height / 2), {}};
    dst.texels.resize(std::size_t(dst.width) * std::size_t(dst.height));
    for (int j = 0; j < dst.height; ++j)
      for (int i = 0; i < dst.width; ++i) {
        int i0 = std::min(2 * i, src.width - 1), i1 = std::min(2 * i + 1, src.width - 1);
        int j0 = std::min(2 * j, src.height - 1), j1 = std::min(2 * j + 1, src.height - 1);
        dst.texels[std::size_t(j) * std::size_t(dst.width) + std::size_t(i)] =
            (src.at(i0, j0) + src.at(i1, j0) + src.at(i0, j1) + src.at(i1, j1)) * 0.25f;
      }
    levels_.push_back(std::move(dst));
  }
}

Rgb Texture::nearest(const Level& level, Vec2 uv, const Sampler& sampler) const {
  // v runs up the image, rows down it.
  int i = floor_to_int(uv.x * float(level.width));
  int j = floor_to_int((1 - uv.y) * float(level.height));
  return level.at(wrap_index(i, level.width, sampler.wrap_u),
                  wrap_index(j, level.height, sampler.wrap_v));
}

Rgb Texture::bilinear(const Level& level, Vec2 uv, const Sampler& sampler) const {
  float x = uv.x * float(level.width) - 0.5f, y = (1 - uv.y) * float(level.height) - 0.5f;
  const int i0 = floor_to_int(x), j0 = floor_to_int(y);
  const float fx = float(i0), fy = float(j0);
  float a = x - fx, b = y - fy;
  // The second texel of each pair: under repeat, the one after the first
  // wrapped (no second division).
  auto pair = [](int i, int n, WrapMode mode) {
    int first = wrap_index(i, n, mode);
    int second =
        mode == WrapMode::repeat ? (first + 1 < n ? first + 1 : 0) : wrap_index(i + 1, n, mode);
    return std::pair{first, second};
  };
  auto [ia, ib] = pair(i0, level.width, sampler.wrap_u);
  auto [ja, jb] = pair(j0, level.height, sampler.wrap_v);
  return (level.at(ia, ja) * (1 - a) + level.at(ib, ja) * a) * (1 - b) +
         (level.at(ia, jb) * (1 - a) + level.at(ib, jb) * a) * b;
}

Rgb Texture::sample(Vec2 uv, float lod, const Sampler& sampler) const {
  switch (sampler.filter) {
    case TextureFilter::nearest:
      return nearest(levels_[0], uv, sampler);
    case TextureFilter::bilinear:
      return bilinear(levels_[0], uv, sampler);
    case TextureFilter::trilinear:
      break;
  }
  // GL_LINEAR_MIPMAP_LINEAR, with GL_LINEAR for magnification (lod <= 0).
  const float top = float(levels_.size() - 1);
  if (!(lod > 0)) return bilinear(levels_[0], uv, sampler);
  float l = std::min(lod, top);
  int l0 = int(std::floor(l));
  int l1 = std::min(l0 + 1, int(top));
  float f = l - float(l0);
  Rgb c0 = bilinear(levels_[std::size_t(l0)], uv, sampler);
  if (f == 0 || l1 == l0) return c0;
  return c0 * (1 - f) + bilinear(levels_[std::size_t(l1)], uv, sampler) * f;
}

float Texture::lod(Vec2 duv_dx, Vec2 duv_dy) const {
  float w = float(width()), h = float(height());
  // log2 of the longer derivative, from the squared lengths: log2(sqrt(a)) =
  // log2(a) / 2, without hypot's call (texel-space derivatives are far from
  // overflowing).
  auto squared = [&](Vec2 d) { return d.x * w * d.x * w + d.y * h * d.y * h; };
  float rho2 = std::max(squared(duv_dx), squared(duv_dy));
  // log2 x = ln x / ln 2, through the shading loops' logarithm (relative
  // error 2e-7; libm's log2f is a call).
  return rho2 > 1e-30f ? fast::log(rho2) * (0.5f / 0.693147180559945f) : -128.0f;
}

namespace {

// Decodes through stb_image from a file or from memory alike.
struct ImageSource {
  const std::string& name;
  const unsigned char* bytes = nullptr;  // null: read the file `name`
  std::size_t size = 0;

  bool info(int& w, int& h, int& c) const {
    return bytes ? stbi_info_from_memory(bytes, int(size), &w, &h, &c) != 0
                 : stbi_info(name.c_str(), &w, &h, &c) != 0;
  }
  bool is_16_bit() const {
    return bytes ? stbi_is_16_bit_from_memory(bytes, int(size)) != 0
                 : stbi_is_16_bit(name.c_str()) != 0;
  }
  stbi_us* load_16(int& w, int& h, int& c) const {
    return bytes ? stbi_load_16_from_memory(bytes, int(size), &w, &h, &c, 3)
                 : stbi_load_16(name.c_str(), &w, &h, &c, 3);
  }
  stbi_uc* load_8(int& w, int& h, int& c) const {
    return bytes ? stbi_load_from_memory(bytes, int(size), &w, &h, &c, 3)
                 : stbi_load(name.c_str(), &w, &h, &c, 3);
  }
};

std::shared_ptr<const Texture> decode(const ImageSource& src, bool srgb) {
  const std::string& name = src.name;
  int w = 0, h = 0, channels = 0;
  if (src.bytes && src.size > std::size_t(INT32_MAX)) throw InputError(name, "", "image too large");
  if (!src.info(w, h, channels))
    throw InputError(name, "", std::string("cannot read image: ") + stbi_failure_reason());
  if (w <= 0 || h <= 0 || w > kMaxTextureSide || h > kMaxTextureSide)
    throw InputError(name, "",
                     "image of " + std::to_string(w) + " x " + std::to_string(h) +
                         " texels exceeds the limit of " + std::to_string(kMaxTextureSide));
  const std::size_t count = std::size_t(w) * std::size_t(h);
  std::vector<Rgb> texels(count);
  auto decode_channel = [&](float v) { return srgb ? linear_from_srgb(v) : v; };
  if (src.is_16_bit()) {
    stbi_us* data = src.load_16(w, h, channels);
    if (!data)
      throw InputError(name, "", std::string("cannot read image: ") + stbi_failure_reason());
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < 3; ++c)
        texels[i][c] = decode_channel(float(data[3 * i + std::size_t(c)]) / 65535.0f);
    stbi_image_free(data);
  } else {
    stbi_uc* data = src.load_8(w, h, channels);
    if (!data)
      throw InputError(name, "", std::string("cannot read image: ") + stbi_failure_reason());
    std::array<float, 256> table;
    for (int v = 0; v < 256; ++v) table[std::size_t(v)] = decode_channel(float(v) / 255.0f);
    for (std::size_t i = 0; i < count; ++i)
      for (int c = 0; c < 3; ++c) texels[i][c] = table[data[3 * i + std::size_t(c)]];
    stbi_image_free(data);
  }
  return std::make_shared<const Texture>(w, h, std::move(texels));
}

}  // namespace

std::shared_ptr<const Texture> load_texture(const std::filesystem::path& path, bool srgb) {
  const std::string name = path.string();
  return decode(ImageSource{name}, srgb);
}

std::shared_ptr<const Texture> load_texture_from_memory(const unsigned char* bytes,
                                                        std::size_t size, const std::string& name,
                                                        bool srgb) {
  return decode(ImageSource{name, bytes, size}, srgb);
}

}  // namespace illum
