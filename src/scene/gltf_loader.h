#pragma once

#include <filesystem>
#include <string>

#include "scene/model_loader.h"

namespace illum {

// A glTF 2.0 file as parts in world space of the file (each node's
// transform applied), one per triangle primitive, with its materials.
// Throws InputError naming the file and the glTF JSON path. load_gltf reads
// the JSON form (.gltf), load_glb the binary container (.glb).
// A node hierarchy that instances meshes more than 2^20 times, or their
// triangles more than `max_triangles` times, is refused before any instance
// is made.
LoadedModel load_gltf(const std::filesystem::path& path, const std::string& display_name,
                      const ModelLoadContext& context = {});
LoadedModel load_glb(const std::filesystem::path& path, const std::string& display_name,
                     const ModelLoadContext& context = {});

}  // namespace illum
