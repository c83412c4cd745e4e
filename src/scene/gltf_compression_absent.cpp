// gltf_compression.h for builds without libdraco and meshoptimizer (the
// WebAssembly build, ILLUM_WEB: neither has a wasm build to link). A file
// that uses either extension is refused, naming where it asks for it.
#include <nlohmann/json.hpp>

#include "illum/error.h"
#include "scene/gltf_compression.h"

namespace illum {

std::string prepared_for_tinygltf(std::string bytes, bool /*binary*/) {
  return bytes;
}

void decode_compressed(tinygltf::Model& model, const std::string& name, MemoryLedger* /*memory*/) {
  const std::string why = " is not decoded in this build (no wasm libdraco or meshoptimizer)";
  for (std::size_t v = 0; v < model.bufferViews.size(); ++v)
    if (model.bufferViews[v].extensions.count("EXT_meshopt_compression"))
      throw InputError(name, "bufferViews[" + std::to_string(v) + "]",
                       "EXT_meshopt_compression" + why);
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
      if (model.meshes[m].primitives[p].extensions.count("KHR_draco_mesh_compression"))
        throw InputError(name,
                         "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]",
                         "KHR_draco_mesh_compression" + why);
}

}  // namespace illum
