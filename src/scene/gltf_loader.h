#pragma once

#include <filesystem>
#include <string>

#include "scene/obj_loader.h"

namespace illum {

// A glTF 2.0 file (.gltf or .glb) as parts in world space of the file (each
// node's transform applied), one per triangle primitive, with its materials.
// Throws InputError naming the file and the glTF JSON path.
LoadedModel load_gltf(const std::filesystem::path& path, const std::string& display_name);

}  // namespace illum
