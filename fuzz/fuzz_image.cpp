// The image loader (PNG, JPEG through stb_image) and the mip pyramid.
#include <cstdint>

#include "illum/error.h"
#include "illum/texture.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  try {
    auto texture = load_texture_from_memory(data, size, "fuzz.png", size % 2 == 0);
    texture->sample({0.3f, 0.7f}, 1.5f, {});
  } catch (const InputError&) {
  }
  return 0;
}
