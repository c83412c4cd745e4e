#include <stb_image.h>
#include <stb_image_write.h>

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
