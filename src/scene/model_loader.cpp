#include "scene/model_loader.h"

#include <algorithm>
#include <fstream>

#include "core/file_names.h"
#include "scene/gltf_loader.h"
#include "scene/obj_loader.h"
#include "scene/ply_stl_loader.h"

namespace illum {

namespace {

// The first word of the first line that is neither blank nor a comment.
std::string_view first_word(std::string_view text) {
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = std::min(text.find('\n', at), text.size());
    std::string_view line = text.substr(at, end - at);
    std::size_t first = line.find_first_not_of(" \t\r");
    if (first != line.npos && line[first] != '#') {
      std::size_t last = line.find_first_of(" \t\r", first);
      return line.substr(first, last == line.npos ? line.npos : last - first);
    }
    at = end + 1;
  }
  return {};
}

bool sniff_obj(std::string_view head, std::uintmax_t) {
  // The statements an OBJ begins with; a JSON scene begins with "{".
  static constexpr std::string_view kStatements[] = {"v", "vt", "vn", "f",      "o",
                                                     "g", "s",  "l",  "mtllib", "usemtl"};
  std::string_view word = first_word(head);
  return std::find(std::begin(kStatements), std::end(kStatements), word) != std::end(kStatements);
}

bool sniff_glb(std::string_view head, std::uintmax_t) {
  return head.starts_with("glTF");
}

bool sniff_ply(std::string_view head, std::uintmax_t) {
  return head.starts_with("ply\n") || head.starts_with("ply\r\n");
}

// Binary by its size (84 + 50 n for the count n at byte 80), else ASCII by
// its first word, as load_stl decides.
bool sniff_stl(std::string_view head, std::uintmax_t size) {
  if (head.size() >= 84) {
    std::uint32_t n = 0;
    for (int i = 3; i >= 0; --i) n = (n << 8) | std::uint8_t(head[80 + std::size_t(i)]);
    if (size == 84 + 50 * std::uintmax_t(n)) return true;
  }
  return first_word(head) == "solid";
}

}  // namespace

const std::vector<ModelFormat>& model_formats() {
  // A glTF JSON without its extension is not sniffed: its buffers and
  // images are files beside it, named by a writer that kept the name.
  static const std::vector<ModelFormat> formats = {
      {"Wavefront OBJ", {".obj"}, "", load_obj, sniff_obj},
      {"glTF 2.0", {".gltf"}, "", load_gltf, nullptr},
      {"binary glTF 2.0", {".glb"}, "glTF", load_glb, sniff_glb},
      {"PLY", {".ply"}, "ply", load_ply, sniff_ply},
      // ASCII and binary share the extension and one loader: a binary
      // header may begin "solid" too, so the size decides (load_stl).
      {"STL", {".stl"}, "", load_stl, sniff_stl},
  };
  return formats;
}

namespace {

bool takes(const ModelFormat& format, const std::string& ext) {
  return std::find(format.extensions.begin(), format.extensions.end(), ext) !=
         format.extensions.end();
}

// The file's first `bytes` bytes, or fewer.
std::string file_head(const std::filesystem::path& path, std::size_t bytes) {
  std::string head(bytes, '\0');
  std::ifstream in(path, std::ios::binary);
  in.read(head.data(), std::streamsize(bytes));
  head.resize(std::size_t(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

const ModelFormat* sniff_model_format(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return nullptr;
  std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec) return nullptr;
  std::string head = file_head(path, kSniffBytes);
  for (const ModelFormat& f : model_formats())
    if (f.sniff && f.sniff(head, size)) return &f;
  return nullptr;
}

}  // namespace

bool has_model_extension(const std::filesystem::path& path) {
  std::string ext = lower_case_extension(path);
  return std::any_of(model_formats().begin(), model_formats().end(),
                     [&](const ModelFormat& f) { return takes(f, ext); });
}

const ModelFormat* find_model_format(const std::filesystem::path& path) {
  std::string ext = lower_case_extension(path);
  if (ext.empty()) return sniff_model_format(path);
  const ModelFormat* first = nullptr;
  std::optional<std::string> head;  // read only when a magic is to be compared
  for (const ModelFormat& f : model_formats()) {
    if (!takes(f, ext)) continue;
    if (!first) first = &f;
    if (f.magic.empty()) return &f;
    if (!head) head = file_head(path, kSniffBytes);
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
