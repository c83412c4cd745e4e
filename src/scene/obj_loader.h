// Wavefront OBJ and MTL through tinyobjloader (Debian libtinyobjloader-dev).
#pragma once

#include <filesystem>
#include <string>

#include "scene/model_loader.h"

namespace illum {

// Polygons are fan-triangulated (v0, vk, vk+1); missing vertex normals are
// averaged from the faces that share the OBJ `v` index (spec). Throws
// InputError naming the file for anything malformed.
// An OBJ draws each face once: its triangles are bounded by its size, and
// the scene counts them after loading.
LoadedModel load_obj(const std::filesystem::path& path, const std::string& display_name,
                     const ModelLoadContext& context = {});

}  // namespace illum
