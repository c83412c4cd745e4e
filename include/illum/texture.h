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
// (trilinear), each an index into the texture's texels. It depends only on
// the pyramid's size, the sampler and uv with its level of detail, so maps
// of one size and sampler (a material's colour and normal maps) share it at
// each pixel.
struct TexelFootprint {
  int taps = 0;
  uint32_t texel[8];
  float weight[8];
};

// How a pyramid holds its texels. Images keep their file's precision
// (8 or 16 bits a channel, RGB packed without padding), so a 2048^2 map
// and its mips take 16 MiB at 8 bits instead of 85 MiB as floats; the
// filtering is done in float, on decoded texels.
enum class TexelFormat : uint8_t {
  rgb32f,   // three floats and a fourth of padding: one 16-byte load; any value
  srgb8,    // 3 bytes, sRGB-encoded (IEC 61966-2-1), decoded by a 256-entry table
  unorm8,   // 3 bytes, linear, v / 255
  unorm16,  // 6 bytes, linear, v / 65535
};

// Memory from malloc, given back with free: stb_image's buffers (its
// default STBI_MALLOC), which a Texture keeps as its storage.
struct MallocFree {
  void operator()(unsigned char* p) const;
};
using MallocBytes = std::unique_ptr<unsigned char, MallocFree>;

class Texture {
 public:
  struct Level {
    int width = 0, height = 0;
    std::size_t first = 0;  // its texel (0, 0), a texel index
  };

  // Builds the pyramid from a level-0 image (row 0 the top row): each level
  // halves the one before (rounding down, at least 1) with a 2x2 box filter
  // in linear light, in float; levels after the first are then rounded to
  // the format's nearest texel.
  Texture(int width, int height, std::vector<Rgb> texels);  // rgb32f
  // Level 0 as packed RGB, row after row: 3 bytes a texel for srgb8 and
  // unorm8, 3 uint16_t for unorm16, as stb_image gives them.
  Texture(int width, int height, TexelFormat format, const void* level0);
  // The same, level 0 in a buffer from malloc that is grown (realloc, in
  // place for a large block) into the pyramid's storage: no copy of it.
  Texture(int width, int height, TexelFormat format, MallocBytes level0);

  // The bytes a width x height pyramid takes in `format`, its mips included.
  static std::uint64_t storage_bytes(int width, int height, TexelFormat format);

  const std::vector<Level>& levels() const { return levels_; }
  int width() const { return levels_[0].width; }
  int height() const { return levels_[0].height; }
  TexelFormat format() const { return format_; }
  std::size_t texel_count() const { return texel_count_; }
  // What the texels take in memory.
  std::size_t byte_size() const { return floats_.size() * sizeof(Vec4) + byte_count_; }
  // The texels of every level, level after level, each row by row from the
  // top. rgb32f: as RGB and a fourth float of padding (0).
  const Vec4* float_texels() const { return floats_.data(); }
  // The others: packed RGB of 1 or 2 bytes a channel, with padding after
  // the last texel so that a texel is read as one 4- or 8-byte word.
  const unsigned char* packed_texels() const { return bytes_.get(); }
  // srgb8 and unorm8: each byte's linear value.
  const float* decode_table() const { return table_; }

  // Texel `index` (of texel_count()), decoded to linear RGB.
  Rgb texel(std::size_t index) const;
  Rgb at(int level, int i, int j) const {
    const Level& l = levels_[std::size_t(level)];
    return texel(l.first + std::size_t(j) * std::size_t(l.width) + std::size_t(i));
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
  void make_levels(int width, int height);
  void build_pyramid(const Rgb* float_level0);
  void add_nearest(int level, Vec2 uv, const Sampler& sampler, TexelFootprint& f) const;
  void add_bilinear(int level, Vec2 uv, const Sampler& sampler, float weight,
                    TexelFootprint& f) const;

  std::vector<Level> levels_;
  std::size_t texel_count_ = 0;
  TexelFormat format_ = TexelFormat::rgb32f;
  std::vector<Vec4> floats_;  // rgb32f
  MallocBytes bytes_;         // the others
  std::size_t byte_count_ = 0;
  const float* table_ = nullptr;  // srgb8, unorm8
  bool power_of_two_ = false;     // both sides, so that every level's are too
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
// ignored) through stb_image. Colour maps (`srgb`) are decoded from sRGB to
// linear when sampled (8 bits: srgb8) or when loaded (16 bits: unorm16);
// data maps (heights, normals) are linear (unorm8, unorm16). Throws InputError naming the file,
// and std::bad_alloc when memory runs out while decoding.
std::shared_ptr<const Texture> load_texture(const std::filesystem::path& path, bool srgb,
                                            const TextureReservation& reserve = {});

// The same for an image already in memory (a glTF buffer or data URI);
// `name` is used in messages.
std::shared_ptr<const Texture> load_texture_from_memory(const unsigned char* bytes,
                                                        std::size_t size, const std::string& name,
                                                        bool srgb,
                                                        const TextureReservation& reserve = {});

// What load_texture_from_memory reads from an image's header before it
// decodes: the size, and the bytes it would ask `reserve` for. Throws
// InputError as the load would for a bad or oversized header.
struct TextureHeader {
  int width = 0, height = 0;
  std::uint64_t bytes = 0;
};
TextureHeader texture_header(const unsigned char* bytes, std::size_t size, const std::string& name,
                             bool srgb);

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
