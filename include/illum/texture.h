// Image textures (lecture: "the color of a point can be specified by a
// pre-defined image-map"): a mip pyramid of linear RGB texels and the
// sampling of OpenGL 4.6, chapter 8 (wrap modes, nearest / bilinear /
// trilinear filtering, the level of detail from screen-space derivatives).
#pragma once

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "illum/math.h"

namespace illum {

enum class WrapMode { repeat, clamp, mirror };
enum class TextureFilter { nearest, bilinear, trilinear };

// Wrap modes per axis, as OpenGL's GL_TEXTURE_WRAP_S and _T (and glTF's
// sampler wrapS, wrapT).
struct Sampler {
  WrapMode wrap_u = WrapMode::repeat;
  WrapMode wrap_v = WrapMode::repeat;
  TextureFilter filter = TextureFilter::trilinear;
};

// Where a filtered lookup reads, and with what weights: up to 8 texels
// (trilinear), each an index into Texture::texels(). It depends only on the
// pyramid's size, the sampler and uv with its level of detail, so maps of
// one size and sampler (a material's colour and normal maps) share it at
// each pixel.
struct TexelFootprint {
  int taps = 0;
  uint32_t texel[8];
  float weight[8];
};

class Texture {
 public:
  struct Level {
    int width = 0, height = 0;
    std::size_t first = 0;  // its texel (0, 0) in texels()
  };

  // Builds the pyramid from a level-0 image (row 0 the top row): each level
  // halves the one before (rounding down, at least 1) with a 2x2 box filter
  // in linear light.
  Texture(int width, int height, std::vector<Rgb> texels);

  const std::vector<Level>& levels() const { return levels_; }
  int width() const { return levels_[0].width; }
  int height() const { return levels_[0].height; }
  // Every level's texels, level after level, each row by row from the top,
  // as RGB and a fourth float of padding (0): a texel is one 16-byte load.
  const std::vector<Vec4>& texels() const { return texels_; }
  Rgb at(int level, int i, int j) const {
    const Level& l = levels_[std::size_t(level)];
    return texels_[l.first + std::size_t(j) * std::size_t(l.width) + std::size_t(i)].xyz();
  }

  // The filtered colour at uv, (0,0) the bottom-left corner of the image and
  // texel centres at ((i + 1/2) / W, (j + 1/2) / H) (OpenGL's convention), at
  // level of detail `lod` (0: the full image).
  Rgb sample(Vec2 uv, float lod, const Sampler& sampler) const {
    return gather(footprint(uv, lod, sampler));
  }
  // The lookup in two steps: where it reads, and the weighted sum there (of
  // this texture or of another of the same size).
  TexelFootprint footprint(Vec2 uv, float lod, const Sampler& sampler) const;
  Rgb gather(const TexelFootprint& f) const;

  // OpenGL's level of detail (GL 4.6, eq. 8.4-8.6): log2 of the larger of the
  // lengths of the texel-space derivatives of uv along x and y.
  float lod(Vec2 duv_dx, Vec2 duv_dy) const;
  // Both sides powers of two (so every level's are too): the lookups' fast case.
  bool sides_are_powers_of_two() const { return power_of_two_; }

 private:
  void add_nearest(int level, Vec2 uv, const Sampler& sampler, TexelFootprint& f) const;
  void add_bilinear(int level, Vec2 uv, const Sampler& sampler, float weight,
                    TexelFootprint& f) const;

  std::vector<Level> levels_;
  std::vector<Vec4> texels_;
  bool power_of_two_ = false;  // both sides, so that every level's are too
};

// An affine map of texture coordinates, uv' = A uv + b: glTF's
// KHR_texture_transform (offset, rotation, scale), already converted to
// illum's convention of v up the image.
struct UvTransform {
  float a[2][2] = {{1, 0}, {0, 1}};
  Vec2 b{0, 0};

  Vec2 apply(Vec2 uv) const {
    Vec2 l = linear(uv);
    return {l.x + b.x, l.y + b.y};
  }
  // Compared as bytes: two vector compares where six float compares branch
  // (a -0 only takes the general path).
  bool operator==(const UvTransform& other) const {
    return std::memcmp(this, &other, sizeof *this) == 0;
  }
  bool identity() const { return *this == UvTransform{}; }
  // Derivatives of uv go through the linear part only.
  Vec2 linear(Vec2 d) const {
    return {a[0][0] * d.x + a[0][1] * d.y, a[1][0] * d.x + a[1][1] * d.y};
  }
};

// An image map as a material holds it: where it came from, the texels, how
// they are sampled and where the mesh's texture coordinates land on it.
struct TextureMap {
  std::string path;  // the file (scene, MTL); empty for images inside a glTF file
  std::shared_ptr<const Texture> image;
  Sampler sampler;
  UvTransform transform;
  int uv_set = 0;  // which of the mesh's texture-coordinate sets it reads (Mesh::uv_set)

  explicit operator bool() const { return image != nullptr; }
  // The filtered texel at the mesh's uv, the level of detail from uv's
  // change toward the next sample right (duv_dx) and down (duv_dy).
  Rgb sample(Vec2 uv, Vec2 duv_dx, Vec2 duv_dy) const {
    return image->gather(footprint(uv, duv_dx, duv_dy));
  }
  TexelFootprint footprint(Vec2 uv, Vec2 duv_dx, Vec2 duv_dy) const {
    if (transform.identity()) return image->footprint(uv, image->lod(duv_dx, duv_dy), sampler);
    return image->footprint(transform.apply(uv),
                            image->lod(transform.linear(duv_dx), transform.linear(duv_dy)),
                            sampler);
  }
  // Whether this map reads where `other` reads at every pixel.
  bool shares_footprint_with(const TextureMap& other) const {
    return image->width() == other.image->width() && image->height() == other.image->height() &&
           sampler.wrap_u == other.sampler.wrap_u && sampler.wrap_v == other.sampler.wrap_v &&
           sampler.filter == other.sampler.filter && uv_set == other.uv_set &&
           transform == other.transform;
  }
};

// Called with an image's size, from its header, and the bytes decoding it
// takes at most (the decoder's output, the level-0 texels, the pyramid),
// before any is allocated; it throws to refuse the image (a memory budget).
using TextureReservation = std::function<void(int width, int height, std::uint64_t bytes)>;

// Loads a PNG or JPEG (8 or 16 bits; grey, grey + alpha, RGB or RGBA; alpha
// ignored) through stb_image. Colour maps are sRGB-decoded to linear (`srgb`),
// data maps (heights, normals) are not. Throws InputError naming the file,
// and std::bad_alloc when memory runs out while decoding.
std::shared_ptr<const Texture> load_texture(const std::filesystem::path& path, bool srgb,
                                            const TextureReservation& reserve = {});

// The same for an image already in memory (a glTF buffer or data URI);
// `name` is used in messages.
std::shared_ptr<const Texture> load_texture_from_memory(const unsigned char* bytes,
                                                        std::size_t size, const std::string& name,
                                                        bool srgb,
                                                        const TextureReservation& reserve = {});

// An image's alpha channel (linear, in r, g and b of each texel) as a data
// map, or nullptr when the image has no alpha channel: glTF's base-colour
// alpha and the alpha of specularGlossinessTexture. `name` is for messages.
std::shared_ptr<const Texture> load_alpha_from_memory(const unsigned char* bytes, std::size_t size,
                                                      const std::string& name,
                                                      const TextureReservation& reserve = {});

// An MTL map_d in memory: the image's alpha channel where it has one, else
// its first (grey or red) channel, as a data map.
std::shared_ptr<const Texture> load_opacity_from_memory(const unsigned char* bytes,
                                                        std::size_t size, const std::string& name,
                                                        const TextureReservation& reserve = {});

// The largest texture side accepted, checked before decoding.
inline constexpr int kMaxTextureSide = 16384;

}  // namespace illum
