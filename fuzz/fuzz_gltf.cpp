// The glTF loader on .glb (inputs that start with the binary magic) and
// .gltf files.
#include <cstdint>
#include <cstring>

#include "fuzz_support.h"
#include "illum/error.h"
#include "scene/gltf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  bool binary = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  auto path = fuzz::write_input(binary ? "fuzz.glb" : "fuzz.gltf", data, size);
  try {
    // Images over a budget are refused from their headers (as `illum
    // render --max-memory` does), not decoded.
    MemoryLedger budget(std::uint64_t(256) << 20);
    ModelLoadContext context;
    context.memory = &budget;
    binary ? load_glb(path, "fuzz", context) : load_gltf(path, "fuzz", context);
  } catch (const InputError&) {
  }
  return 0;
}
