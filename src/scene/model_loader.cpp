#include "scene/model_loader.h"

#include <algorithm>
#include <fstream>

#include "core/file_names.h"
#include "scene/ply_stl_loader.h"
#include "scene/gltf_loader.h"
#include "scene/obj_loader.h"

namespace illum {

const std::vector<ModelFormat>& model_formats() {
  static const std::vector<ModelFormat> formats = {
      {"Wavefront OBJ", {".obj"}, "", load_obj},
      {"glTF 2.0", {".gltf"}, "", load_gltf},
      {"binary glTF 2.0", {".glb"}, "glTF", load_glb},
      {"PLY", {".ply"}, "ply", load_ply},
      // ASCII and binary share the extension and one loader: a binary
      // header may begin "solid" too, so the size decides (load_stl).
      {"STL", {".stl"}, "", load_stl},
  };
  return formats;
}

namespace {

bool takes(const ModelFormat& format, const std::string& ext) {
  return std::find(format.extensions.begin(), format.extensions.end(), ext) !=
         format.extensions.end();
}

// As many of the file's first bytes as the longest magic has, or fewer.
std::string file_head(const std::filesystem::path& path) {
  std::size_t longest = 0;
  for (const ModelFormat& f : model_formats()) longest = std::max(longest, f.magic.size());
  std::string head(longest, '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(head.data(), std::streamsize(longest));
  head.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

}  // namespace

bool has_model_extension(const std::filesystem::path& path) {
  std::string ext = lower_case_extension(path);
  return std::any_of(model_formats().begin(), model_formats().end(),
                     [&](const ModelFormat& f) { return takes(f, ext); });
}

const ModelFormat* find_model_format(const std::filesystem::path& path) {
  std::string ext = lower_case_extension(path);
  const ModelFormat* first = nullptr;
  std::optional<std::string> head;  // read only when a magic is to be compared
  for (const ModelFormat& f : model_formats()) {
    if (!takes(f, ext)) continue;
    if (!first) first = &f;
    if (f.magic.empty()) return &f;
    if (!head) head = file_head(path);
    if (head->compare(0, f.magic.size(), f.magic) == 0) return &f;
  }
  return first;
}

std::string model_extension_list() {
  std::string list;
  for (const ModelFormat& f : model_formats())
    for (const std::string& ext : f.extensions) list += (list.empty() ? "" : ", ") + ext;
  return list;
}

}  // namespace illum
