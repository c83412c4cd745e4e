// Model files, every format through one door: a scene's `mesh` and `illum
// render MODEL` find the loader of a file here, by its extension and, where
// a format declares one, the bytes it begins with. A format joins with its
// own loader (a file pair, returning LoadedModel) and one line in
// model_loader.cpp's table.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "core/file_access.h"
#include "core/memory_budget.h"
#include "illum/scene.h"

namespace illum {

// A camera a model file holds (glTF 2.0, 3.10), for `illum render MODEL
// --camera INDEX|NAME` (spec, "Additions: framing a model").
struct ModelCamera {
  int index = 0;                 // into the file's cameras
  std::string name;              // the camera's own name, or ""
  std::string node_name;         // the name of the node that places it, or ""
  std::string type;              // "perspective" or "orthographic"
  std::string where;             // its JSON path, for messages
  std::optional<Camera> camera;  // when it can be used, else
  std::string problem;           // why not
};

struct GltfRig;  // scene/gltf_animation.h

struct LoadedModel {
  struct Part {
    Mesh mesh;
    int material = -1;  // index into `materials`, or -1: the file names none
  };
  std::vector<Part> parts;  // one per material, in order of first use
  std::vector<Material> materials;
  // What a glTF file can also hold: its cameras (each where its first node
  // places it, in node order), used only when `--camera` picks one, and its
  // KHR_lights_punctual lights, used when the file is rendered on its own.
  std::vector<ModelCamera> cameras;
  std::vector<Light> lights;
  // A glTF file's animations, nodes and skins, one GltfPart per part (in
  // order), when the file animates; else null.
  std::shared_ptr<const GltfRig> rig;
  // What was read past rather than refused (an OBJ's missing MTL), one line
  // each naming the file.
  std::vector<std::string> warnings;
};

constexpr std::size_t kNoTriangleLimit = std::size_t(-1);

// What a loader is given besides the file: the triangles left under the
// limit, where it may read the files the model names, and the memory
// ledger that its images are charged to before they are decoded (none: no
// budget).
struct ModelLoadContext {
  std::size_t max_triangles = kNoTriangleLimit;
  FileAccess files;
  MemoryLedger* memory = nullptr;
  int threads = 1;  // that may decode a model's images at once; <= 0: one per core
};

// Throws InputError naming `display_name` for anything malformed, and for
// a model of more than `max_triangles` triangles over all its instances
// (counted before any is made, where a format can instance a mesh).
using ModelLoader = LoadedModel (*)(const std::filesystem::path& path,
                                    const std::string& display_name,
                                    const ModelLoadContext& context);

struct ModelFormat {
  std::string name;                     // for messages: "Wavefront OBJ"
  std::vector<std::string> extensions;  // lower case, with the dot: ".obj"
  // The file's first bytes, or empty. Among formats that share an extension
  // (ASCII and binary STL), the first whose magic the file begins with wins.
  std::string magic;
  ModelLoader load;
  // Whether a file without an extension is one, from its first bytes (at
  // most kSniffBytes) and its size; null: such a file is never taken as one.
  bool (*sniff)(std::string_view head, std::uintmax_t size) = nullptr;
};

constexpr std::size_t kSniffBytes = 512;

// Every format, in the order messages list them.
const std::vector<ModelFormat>& model_formats();

// Whether some format takes `path`'s extension (any case); the file is not read.
bool has_model_extension(const std::filesystem::path& path);

// The format that loads `path`: of those taking its extension, in table
// order, the first without a magic or whose magic the file begins with; if
// none, the first of them (its loader then says what is wrong with the
// file); nullptr when no format takes the extension. A regular file without
// an extension (a download, a pipeline's temporary) goes to the first
// format whose sniff takes it; a pipe is never read for this.
const ModelFormat* find_model_format(const std::filesystem::path& path);

// The extensions of every format, for messages: ".obj, .gltf, .glb, .ply, .stl".
std::string model_extension_list();

}  // namespace illum
