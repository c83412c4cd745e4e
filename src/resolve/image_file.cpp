// Which format an image is written in: the output's extension decides, so
// that `-o out.jpg` holds a JPEG and not PNG bytes under a JPEG name.
#include <stb_image_write.h>

#include <stdexcept>

#include "core/file_names.h"
#include "illum/error.h"
#include "illum/image.h"
#include "resolve/exr_file.h"
#include "resolve/stb_write.h"

namespace illum {

namespace {

constexpr int kJpegQuality = 95;

enum class Format { png, jpeg, exr };

struct ImageFormat {
  const char* extension;
  Format format;
};

// In the order messages list them.
const ImageFormat kImageFormats[] = {
    {".png", Format::png},
    {".jpg", Format::jpeg},
    {".jpeg", Format::jpeg},
    {".exr", Format::exr},
};

const ImageFormat* format_of(const std::filesystem::path& path) {
  std::string ext = lower_case_extension(path);
  for (const ImageFormat& f : kImageFormats)
    if (ext == f.extension) return &f;
  return nullptr;
}

// The format, or an OutputError with image_output_problem's message.
Format checked_format(const std::filesystem::path& path, const WriteOptions& options) {
  std::string problem = image_output_problem(path, options);
  if (!problem.empty()) throw OutputError(problem);
  return format_of(path)->format;
}

// Bytes as the values they encode, for the formats that take more than 8
// bits: b / 255, which quantize16 makes b * 257 and quantize makes b again.
LinearImage from_bytes(const Image8& image) {
  LinearImage out;
  out.width = image.width;
  out.height = image.height;
  out.pixels.resize(std::size_t(image.width) * std::size_t(image.height));
  for (std::size_t i = 0; i < out.pixels.size(); ++i)
    out.pixels[i] = {float(image.rgb[3 * i]) / 255.0f, float(image.rgb[3 * i + 1]) / 255.0f,
                     float(image.rgb[3 * i + 2]) / 255.0f};
  return out;
}

}  // namespace

std::vector<uint8_t> jpeg_bytes(const Image8& image) {
  std::vector<uint8_t> bytes;
  if (!stbi_write_jpg_to_func(append_to_byte_vector, &bytes, image.width, image.height, 3,
                              image.rgb.data(), kJpegQuality))
    throw std::runtime_error("JPEG encoding failed");
  return bytes;
}

bool is_image_file_name(const std::filesystem::path& path) {
  return format_of(path) != nullptr;
}

std::string image_extension_list() {
  std::string list;
  for (const ImageFormat& f : kImageFormats)
    list += (list.empty() ? "" : ", ") + std::string(f.extension);
  return list;
}

std::string image_output_problem(const std::filesystem::path& path, const WriteOptions& options) {
  const ImageFormat* format = format_of(path);
  if (!format) {
    std::string ext = path.extension().string();
    return path.string() + ": " +
           (ext.empty() ? "no extension to tell the image format by"
                        : "unknown image format \"" + ext + "\"") +
           " (" + image_extension_list() + ")";
  }
  if (options.bit_depth != 8 && options.bit_depth != 16)
    return path.string() + ": a bit depth of " + std::to_string(options.bit_depth) + " (8 or 16)";
  if (options.bit_depth == 16 && format->format != Format::png)
    return path.string() + ": a bit depth of 16 is for PNG only (" +
           (format->format == Format::exr ? "EXR holds 32-bit floats" : "JPEG has 8 bits") + ")";
  return "";
}

std::vector<uint8_t> image_file_bytes(const std::filesystem::path& path, const LinearImage& image,
                                      Encoding encoding, const WriteOptions& options) {
  switch (checked_format(path, options)) {
    case Format::exr:
      return exr_bytes(image);
    case Format::jpeg:
      return jpeg_bytes(encode(image, encoding));
    case Format::png:
      break;
  }
  return options.bit_depth == 16 ? png16_bytes(image, encoding)
                                 : png_bytes(encode(image, encoding));
}

void write_image(const std::filesystem::path& path, const LinearImage& image, Encoding encoding,
                 const WriteOptions& options) {
  write_file_atomically(path, image_file_bytes(path, image, encoding, options), options.output);
}

std::vector<uint8_t> image_file_bytes(const std::filesystem::path& path, const Image8& image,
                                      const WriteOptions& options) {
  Format format = checked_format(path, options);
  if (format == Format::png && options.bit_depth == 8) return png_bytes(image);
  if (format == Format::jpeg) return jpeg_bytes(image);
  return image_file_bytes(path, from_bytes(image), Encoding::linear, options);
}

void write_image(const std::filesystem::path& path, const Image8& image, OutputOptions options) {
  write_file_atomically(path, image_file_bytes(path, image), options);
}

}  // namespace illum
