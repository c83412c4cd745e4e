// Reading scenes: the JSON scene format (spec: scene-format.md), the meshes it
// names, and the built-in demo scene. Every failure is an InputError naming
// the file and the JSON path or line.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "illum/scene.h"

namespace illum {

// What a scene may ask for, checked before the memory is allocated
// (docs/spec-notes.md, "Limits"; `illum render --max-triangles`).
struct LoadLimits {
  std::size_t max_triangles = std::size_t(1) << 27;  // over all instances
  // Bytes the scene's meshes and textures may take, each counted before it
  // is made (a texture from its image header); `illum render --max-memory`.
  std::uint64_t max_memory = std::uint64_t(-1);
  // When set, every file the scene or model reads (itself, meshes, MTL
  // libraries, glTF buffers and images, textures) must resolve, symlinks
  // followed, inside this folder (`illum render --confine`).
  std::optional<std::filesystem::path> confine_to;
  // Threads that may decode a model's images at once (`--threads`); <= 0:
  // one per core.
  int threads = 1;
};

Scene load_scene_file(const std::filesystem::path& path, const LoadLimits& limits = {});

// `file` names the text in messages; relative paths inside are resolved
// against `base_dir`.
Scene parse_scene(std::string_view json_text, const std::string& file,
                  const std::filesystem::path& base_dir, const LoadLimits& limits = {});

// Whether `path` names a model format that a scene's `mesh` can hold (.obj,
// .gltf, .glb, .ply, .stl), by its extension; a regular file without one by
// its first bytes (a PLY, binary glTF, STL or OBJ; anything else is a
// scene). A pipe is not read for this: it is a scene.
bool is_model_file(const std::filesystem::path& path);

// How a model given alone is seen (spec, "Additions: framing a model";
// `illum render MODEL --azimuth --elevation --up --camera`).
struct ModelView {
  Framing framing{30, 20};  // degrees
  // The model is Z-up (as Blender, CAD and scans): it is turned so that its
  // +z is the world's +y and its -y faces +z, as Blender's Y-up export does.
  bool z_up = false;
  // A camera of the file's own (glTF's `cameras`): its index, or else a
  // camera's or its node's name. None: the framed camera.
  std::optional<std::string> camera;
};

// A scene of just that model, with the spec's defaults: the camera framed
// as `view` says (or the file's camera it names), the default light of that
// camera and the default material; a glTF file's KHR_lights_punctual lights
// replace the default light when it has them.
Scene model_scene(const std::filesystem::path& model, const LoadLimits& limits = {},
                  const ModelView& view = {});

// What `illum render FILE` reads: a model file (is_model_file) in a scene of
// its own, or else a scene file (.json in any case, or a name without an
// extension, such as /dev/stdin). Any other file is an InputError that says
// what the file is (an OBJ material library, an image) or which extensions
// are read, before the file is opened.
// `view` applies to a model only.
Scene load_scene_or_model(const std::filesystem::path& path, const LoadLimits& limits = {},
                          const ModelView& view = {});

// The scene `illum render` draws when it is given none.
Scene demo_scene();
std::string_view demo_scene_json();

}  // namespace illum
