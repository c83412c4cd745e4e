// Wavefront OBJ and MTL through tinyobjloader (Debian libtinyobjloader-dev).
#pragma once

#include <filesystem>
#include <optional>
#include <vector>

#include "illum/scene.h"

namespace illum {

struct LoadedModel {
  struct Part {
    Mesh mesh;
    int material = -1;  // index into `materials`, or -1: the file names none
  };
  std::vector<Part> parts;  // one per material, in order of first use
  std::vector<Material> materials;
  // What a glTF file can also hold: its first perspective camera and its
  // KHR_lights_punctual lights, used when the file is rendered on its own.
  std::optional<Camera> camera;
  std::vector<Light> lights;
};

// Polygons are fan-triangulated (v0, vk, vk+1); missing vertex normals are
// averaged from the faces that share the OBJ `v` index (spec). Throws
// InputError naming the file for anything malformed.
LoadedModel load_obj(const std::filesystem::path& path, const std::string& display_name);

}  // namespace illum
