// Which format an image is written in: the output's extension decides, so
// that `-o out.jpg` holds a JPEG and not PNG bytes under a JPEG name.
#include <stb_image_write.h>

#include <stdexcept>

#include "core/file_names.h"
#include "illum/error.h"
#include "illum/image.h"
#include "resolve/stb_write.h"

namespace illum {

namespace {

constexpr int kJpegQuality = 95;

struct ImageFormat {
  const char* extension;
  std::vector<uint8_t> (*encode)(const Image8&);
};

// In the order messages list them.
const ImageFormat kImageFormats[] = {
    {".png", png_bytes},
    {".jpg", jpeg_bytes},
    {".jpeg", jpeg_bytes},
};

const ImageFormat* format_of(const std::filesystem::path& path) {
  std::string ext = lower_case_extension(path);
  for (const ImageFormat& f : kImageFormats)
    if (ext == f.extension) return &f;
  return nullptr;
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

std::vector<uint8_t> image_file_bytes(const std::filesystem::path& path, const Image8& image) {
  const ImageFormat* format = format_of(path);
  if (!format)
    throw OutputError(path.string() + ": unknown image format \"" + path.extension().string() +
                      "\" (" + image_extension_list() + ")");
  return format->encode(image);
}

void write_image(const std::filesystem::path& path, const Image8& image, OutputOptions options) {
  write_file_atomically(path, image_file_bytes(path, image), options);
}

}  // namespace illum
