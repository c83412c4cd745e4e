// Images as the renderer produces them (linear RGB floats) and as they are
// written (8-bit RGB, encoded per the spec's image.encoding).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "illum/math.h"
#include "illum/output.h"
#include "illum/scene.h"

namespace illum {

struct LinearImage {
  int width = 0, height = 0;
  std::vector<Rgb> pixels;  // row 0 is the top row
  Rgb at(int x, int y) const {
    return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
};

struct Image8 {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  // 3 bytes a pixel, row 0 is the top row
  const uint8_t* at(int x, int y) const {
    return &rgb[(std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3];
  }
};

// The sRGB transfer function (IEC 61966-2-1), linear -> encoded, on [0, 1].
float srgb_from_linear(float linear);
float linear_from_srgb(float encoded);

// Spec: byte = floor(clamp(v, 0, 1) * 255 + 0.5).
uint8_t quantize(float v);

Image8 encode(const LinearImage& image, Encoding encoding);

// PNG through stb_image_write (Debian libstb-dev).
std::vector<uint8_t> png_bytes(const Image8& image);
// Writes the PNG as write_file_atomically does (illum/output.h): the file is
// replaced whole or left untouched; throws OutputError naming the path.
void write_png(const std::filesystem::path& path, const Image8& image, OutputOptions options = {});

// JPEG at quality 95 through stb_image_write: the same encoded bytes as the
// PNG, lossily compressed.
std::vector<uint8_t> jpeg_bytes(const Image8& image);

// Spec ("Additions: outputs"): 16-bit PNG = floor(clamp(v, 0, 1) * 65535 + 0.5)
// of the encoded value.
uint16_t quantize16(float v);

// A 16-bit RGB PNG through libpng: `image` encoded as `encoding` says, each
// channel quantize16'd (no gAMA or sRGB chunk, as the 8-bit PNG has none).
std::vector<uint8_t> png16_bytes(const LinearImage& image, Encoding encoding);

// The formats an image is written in, told apart by the file's extension
// in any case: .png, .jpg or .jpeg for JPEG, and .exr (OpenEXR: 32-bit float
// linear RGB, unclamped, whatever the encoding).
bool is_image_file_name(const std::filesystem::path& path);
// ".png, .jpg, .jpeg, .exr", for messages.
std::string image_extension_list();

// How write_image writes a LinearImage: bits per channel, 8 or 16 (16 only
// for PNG: `illum render --bit-depth 16`), and the OutputSet's options.
struct WriteOptions {
  int bit_depth = 8;
  OutputOptions output;
};

// Why `path` cannot be written with `options` (an unknown or missing
// extension, a bit depth other than 8 or 16, 16 bits for other than PNG),
// as one line naming the path; "" when it can. Check it before rendering.
std::string image_output_problem(const std::filesystem::path& path,
                                 const WriteOptions& options = {});

// `image` in the format of `path`'s extension, for an OutputSet: PNG and
// JPEG encoded as `encoding` says (the spec's image.encoding) and clamped,
// EXR the linear values as they are. Throws OutputError with
// image_output_problem's message.
std::vector<uint8_t> image_file_bytes(const std::filesystem::path& path, const LinearImage& image,
                                      Encoding encoding, const WriteOptions& options = {});
// Writes that (as write_file_atomically does): the file is replaced whole or
// left untouched; throws OutputError naming the path.
void write_image(const std::filesystem::path& path, const LinearImage& image, Encoding encoding,
                 const WriteOptions& options = {});

// Bytes already encoded, in the format of `path`'s extension: PNG and JPEG
// as they are, 16-bit PNG each byte b as b * 257, EXR each byte as b / 255
// (the encoded value, not decoded to linear). Throws OutputError with
// image_output_problem's message.
std::vector<uint8_t> image_file_bytes(const std::filesystem::path& path, const Image8& image,
                                      const WriteOptions& options = {});
void write_image(const std::filesystem::path& path, const Image8& image,
                 OutputOptions options = {});

// Reads an 8-bit PNG as RGB (alpha dropped), for tests and tools; throws
// InputError naming the file.
Image8 read_png(const std::filesystem::path& path);

}  // namespace illum
