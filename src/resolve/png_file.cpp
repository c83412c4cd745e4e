// PNG: 8-bit through stb_image_write (as ever: the same bytes as before),
// 16-bit through libpng, which stb cannot write (not in the WebAssembly
// build, which has no libpng: ILLUM_WITHOUT_LIBPNG).
#ifndef ILLUM_WITHOUT_LIBPNG
#include <png.h>
#endif
#include <stb_image.h>
#include <stb_image_write.h>

#include <cmath>
#include <csetjmp>
#include <stdexcept>

#include "illum/error.h"
#include "illum/image.h"
#include "resolve/stb_write.h"

namespace illum {

std::vector<uint8_t> png_bytes(const Image8& image) {
  std::vector<uint8_t> bytes;
  if (!stbi_write_png_to_func(append_to_byte_vector, &bytes, image.width, image.height, 3,
                              image.rgb.data(), image.width * 3))
    throw std::runtime_error("PNG encoding failed");
  return bytes;
}

#ifndef ILLUM_WITHOUT_LIBPNG
namespace {

void append_png_data(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::vector<uint8_t>*>(png_get_io_ptr(png));
  out->insert(out->end(), data, data + size);
}

// libpng reports errors by longjmp: this function holds nothing with a
// destructor between the setjmp and the calls that may jump, and the rows
// are made by the caller. Returns whether the PNG was written.
bool write_png16(std::vector<uint8_t>& out, int width, int height,
                 const std::vector<png_bytep>& rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return false;
  png_infop info = png_create_info_struct(png);
  if (!info || setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, info ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, &out, append_png_data, nullptr);
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 16, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  png_write_image(png, const_cast<png_bytepp>(rows.data()));
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace
#endif

uint16_t quantize16(float v) {
  if (!(v > 0)) return 0;  // NaN too, as quantize()
  return uint16_t(std::floor(std::min(v, 1.0f) * 65535.0f + 0.5f));
}

#ifndef ILLUM_WITHOUT_LIBPNG
std::vector<uint8_t> png16_bytes(const LinearImage& image, Encoding encoding) {
  // PNG's 16-bit samples are big-endian.
  std::vector<uint8_t> samples(image.pixels.size() * 6);
  for (std::size_t i = 0; i < image.pixels.size(); ++i)
    for (int ch = 0; ch < 3; ++ch) {
      float v = image.pixels[i][ch];
      uint16_t q = quantize16(encoding == Encoding::srgb ? srgb_from_linear(v) : v);
      samples[6 * i + 2 * std::size_t(ch)] = uint8_t(q >> 8);
      samples[6 * i + 2 * std::size_t(ch) + 1] = uint8_t(q & 0xFF);
    }
  std::vector<png_bytep> rows(std::size_t(image.height));
  for (std::size_t y = 0; y < rows.size(); ++y)
    rows[y] = samples.data() + y * std::size_t(image.width) * 6;
  std::vector<uint8_t> bytes;
  if (image.width <= 0 || image.height <= 0 || !write_png16(bytes, image.width, image.height, rows))
    throw std::runtime_error("16-bit PNG encoding failed");
  return bytes;
}
#else
std::vector<uint8_t> png16_bytes(const LinearImage&, Encoding) {
  throw OutputError("16-bit PNG is not in this build (no wasm libpng)");
}
#endif

void write_png(const std::filesystem::path& path, const Image8& image, OutputOptions options) {
  write_file_atomically(path, png_bytes(image), options);
}

Image8 read_png(const std::filesystem::path& path) {
  int w = 0, h = 0, channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &w, &h, &channels, 3);
  if (!data)
    throw InputError(path.string(), "", std::string("cannot read image: ") + stbi_failure_reason());
  Image8 out;
  out.width = w;
  out.height = h;
  out.rgb.assign(data, data + std::size_t(w) * std::size_t(h) * 3);
  stbi_image_free(data);
  return out;
}

}  // namespace illum
