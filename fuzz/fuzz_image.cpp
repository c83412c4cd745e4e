// The image loader (PNG, JPEG through stb_image) and the mip pyramid.
#include <cstdint>

#include "core/memory_budget.h"
#include "illum/error.h"
#include "illum/texture.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  try {
    // A header may claim 16384 x 16384: refused from it, as the command
    // line's budget refuses it, instead of decoding gigabytes.
    MemoryLedger budget(std::uint64_t(256) << 20);
    auto texture = load_texture_from_memory(
        data, size, "fuzz.png", size % 2 == 0,
        [&](int, int, std::uint64_t bytes) { budget.charge(bytes, "the image", "fuzz.png"); });
    texture->sample({0.3f, 0.7f}, 1.5f, {});
  } catch (const InputError&) {
  }
  return 0;
}
