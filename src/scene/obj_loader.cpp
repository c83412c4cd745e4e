#include "scene/obj_loader.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "core/read_file.h"
#include "illum/error.h"
#include "scene/normals.h"

namespace illum {

namespace {

// The file's text. A NUL byte is refused at its line: tinyobjloader reads
// each line as a C string, so "map_Kd a.png\0../../b" would silently name
// a.png.
std::string read_text(const FileAccess& files, const std::filesystem::path& path,
                      const std::string& name) {
  std::string text = files.read(path, name, kMaxModelFileBytes);
  std::size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    auto line = std::count(text.begin(), text.begin() + std::ptrdiff_t(nul), '\n') + 1;
    throw InputError(name, "line " + std::to_string(line), "holds a NUL byte");
  }
  return text;
}

// Reads the MTL files an OBJ names, relative to the OBJ's folder, and notes
// which materials state Ka: the spec's "Ka defaults to Kd" needs to tell an
// absent Ka from tinyobjloader's default of zero.
class MtlReader : public tinyobj::MaterialReader {
 public:
  MtlReader(std::filesystem::path folder, std::string obj_name, const FileAccess& files)
      : folder_(std::move(folder)), obj_name_(std::move(obj_name)), files_(files) {}

  bool operator()(const std::string& mtl_name, std::vector<tinyobj::material_t>* materials,
                  std::map<std::string, int>* material_map, std::string* warn,
                  std::string* err) override {
    const std::string library = "material library '" + mtl_name + "'";
    std::string text;
    try {
      std::filesystem::path path = files_.check(folder_ / mtl_name, library);
      if (!path_exists(path)) {
        // As Blender and three.js do: the geometry with the default material.
        missing_.push_back(mtl_name);
        return false;
      }
      text = read_text(files_, path, library);
    } catch (const InputError& e) {
      error_ = e.what();
      return false;
    }
    note_ambient(text);
    std::istringstream stream(text);
    tinyobj::LoadMtl(material_map, materials, &stream, warn, err);
    return true;
  }

  const std::string& error() const { return error_; }
  // The one warning line for the libraries that were not found, or "".
  std::string missing_warning() const {
    if (missing_.empty()) return "";
    std::string names;
    for (const std::string& m : missing_) names += (names.empty() ? "'" : ", '") + m + "'";
    return "material librar" + std::string(missing_.size() == 1 ? "y " : "ies ") + names +
           " not found next to the OBJ; drawn with the default material";
  }
  bool states_ambient(const std::string& material) const { return with_ka_.count(material) > 0; }

 private:
  void note_ambient(const std::string& text) {
    std::istringstream lines(text);
    std::string line, current;
    while (std::getline(lines, line)) {
      std::size_t start = line.find_first_not_of(" \t");
      if (start == std::string::npos) continue;
      std::string_view l(line.c_str() + start);
      if (l.starts_with("newmtl")) {
        std::string name(l.substr(6));
        name.erase(0, name.find_first_not_of(" \t"));
        name.erase(name.find_last_not_of(" \t\r") + 1);
        current = name;
      } else if (l.starts_with("Ka ") || l.starts_with("Ka\t")) {
        with_ka_.insert(current);
      }
    }
  }

  std::filesystem::path folder_;
  std::string obj_name_;
  const FileAccess& files_;
  std::string error_;
  std::vector<std::string> missing_;
  std::set<std::string> with_ka_;
};

Rgb rgb(const tinyobj::real_t c[3]) {
  return {float(c[0]), float(c[1]), float(c[2])};
}

Material convert(const tinyobj::material_t& m, const MtlReader& reader,
                 const std::filesystem::path& folder, const std::string& name) {
  auto check = [&](Rgb c, const char* key) {
    if (!is_finite(c) || c.x < 0 || c.y < 0 || c.z < 0)
      throw InputError(name, "material '" + m.name + "'", std::string(key) + " must be >= 0");
    return c;
  };
  Material out;
  out.name = m.name;
  Rgb kd = check(rgb(m.diffuse), "Kd");
  Rgb ks = check(rgb(m.specular), "Ks");
  out.ka = reader.states_ambient(m.name) ? check(rgb(m.ambient), "Ka") : kd;
  float ns = std::isfinite(m.shininess) ? std::clamp(float(m.shininess), 0.0f, 1000.0f) : 0.0f;
  out.brdf = BlinnPhong{kd, ks, ns};
  auto map_path = [&](std::string tex) {
    // MTL files written on Windows name maps with backslashes (".\\wood.jpg").
    std::replace(tex.begin(), tex.end(), '\\', '/');
    return tex.empty() ? std::string() : (folder / tex).lexically_normal().string();
  };
  out.texture.path = map_path(m.diffuse_texname);
  out.bump.path = map_path(m.bump_texname);
  out.bump_scale = float(m.bump_texopt.bump_multiplier);
  out.normal_map.path = map_path(m.normal_texname);
  out.specular_map.path = map_path(m.specular_texname);
  // Ke and map_Ke: the spec's emission and emission_map.
  out.emission = check(rgb(m.emission), "Ke");
  out.emission_map.path = map_path(m.emissive_texname);
  // d, the dissolve (Tr is 1 - d: tinyobjloader reads either into it), and
  // map_d: opacity and its map; below 1, or with a map, the material blends,
  // as three.js's MTLLoader makes it transparent.
  out.opacity = std::isfinite(m.dissolve) ? std::clamp(float(m.dissolve), 0.0f, 1.0f) : 1.0f;
  out.opacity_map.path = map_path(m.alpha_texname);
  if (out.opacity < 1 || !out.opacity_map.path.empty()) out.alpha_mode = AlphaMode::blend;
  return out;
}

struct Corner {
  int v, vn, vt;
  auto operator<=>(const Corner&) const = default;
};

std::vector<Vec3> read_positions(const tinyobj::attrib_t& attrib, const std::string& name) {
  const std::size_t vertex_count = attrib.vertices.size() / 3;
  std::vector<Vec3> positions(vertex_count);
  for (std::size_t i = 0; i < vertex_count; ++i) {
    positions[i] = {float(attrib.vertices[3 * i]), float(attrib.vertices[3 * i + 1]),
                    float(attrib.vertices[3 * i + 2])};
    if (!is_finite(positions[i]))
      throw InputError(name, "vertex " + std::to_string(i + 1), "coordinates must be finite");
  }
  return positions;
}

// Every face fan-triangulated (v0, vk, vk+1), each triangle with its
// corners and material; and the polygons' corners, for the averaged normals.
struct FanTriangles {
  struct Triangle {
    Corner c[3];
    int material;
  };
  std::vector<Triangle> triangles;
  std::vector<uint32_t> polygon_corners, polygon_start{0};
};

FanTriangles fan_triangulate(const tinyobj::attrib_t& attrib,
                             const std::vector<tinyobj::shape_t>& shapes, int material_count,
                             const std::string& name) {
  const std::size_t vertex_count = attrib.vertices.size() / 3;
  const std::size_t normal_count = attrib.normals.size() / 3;
  const std::size_t uv_count = attrib.texcoords.size() / 2;
  FanTriangles out;
  int face_number = 0;
  for (const tinyobj::shape_t& shape : shapes) {
    std::size_t offset = 0;
    for (std::size_t f = 0; f < shape.mesh.num_face_vertices.size(); ++f) {
      ++face_number;
      auto fail = [&](const char* message) {
        throw InputError(name, "face " + std::to_string(face_number), message);
      };
      std::size_t n = shape.mesh.num_face_vertices[f];
      std::vector<Corner> corners;
      for (std::size_t k = 0; k < n; ++k) {
        const tinyobj::index_t& idx = shape.mesh.indices[offset + k];
        if (idx.vertex_index < 0 || std::size_t(idx.vertex_index) >= vertex_count)
          fail("vertex index out of range");
        if (idx.normal_index >= 0 && std::size_t(idx.normal_index) >= normal_count)
          fail("normal index out of range");
        if (idx.texcoord_index >= 0 && std::size_t(idx.texcoord_index) >= uv_count)
          fail("texture coordinate index out of range");
        corners.push_back({idx.vertex_index, idx.normal_index, idx.texcoord_index});
      }
      offset += n;
      int material = f < shape.mesh.material_ids.size() ? shape.mesh.material_ids[f] : -1;
      if (material >= material_count) material = -1;
      if (n < 3) continue;
      for (std::size_t k = 1; k + 1 < n; ++k)
        out.triangles.push_back({{corners[0], corners[k], corners[k + 1]}, material});
      for (const Corner& c : corners) out.polygon_corners.push_back(uint32_t(c.v));
      out.polygon_start.push_back(uint32_t(out.polygon_corners.size()));
    }
  }
  if (out.triangles.empty()) throw InputError(name, "", "the file has no faces");
  return out;
}

// One part per material, each an indexed mesh whose vertices are the
// distinct (v, vn, vt) corners its triangles use.
void build_parts(const tinyobj::attrib_t& attrib, const std::vector<Vec3>& positions,
                 const FanTriangles& fan, const std::string& name, LoadedModel& model) {
  // Spec: the unit normals of the faces sharing an OBJ `v` index, each face once.
  std::vector<Vec3> averaged =
      average_polygon_normals(positions, fan.polygon_corners, fan.polygon_start);
  std::map<int, std::size_t> part_of_material;
  std::vector<std::map<Corner, uint32_t>> corner_maps;
  for (const FanTriangles::Triangle& t : fan.triangles) {
    auto [it, added] = part_of_material.try_emplace(t.material, model.parts.size());
    if (added) {
      model.parts.push_back({{}, t.material});
      corner_maps.emplace_back();
    }
    Mesh& mesh = model.parts[it->second].mesh;
    auto& corner_map = corner_maps[it->second];
    for (const Corner& c : t.c) {
      auto [vit, fresh] = corner_map.try_emplace(c, uint32_t(mesh.positions.size()));
      if (fresh) {
        mesh.positions.push_back(positions[c.v]);
        Vec3 n = averaged[c.v];
        if (c.vn >= 0) {
          Vec3 given{float(attrib.normals[3 * c.vn]), float(attrib.normals[3 * c.vn + 1]),
                     float(attrib.normals[3 * c.vn + 2])};
          if (!is_finite(given))
            throw InputError(name, "normal " + std::to_string(c.vn + 1), "must be finite");
          // A zero normal in the file cannot be lit: fall back to the average.
          if (dot(given, given) > 0) n = normalize(given);
        }
        mesh.normals.push_back(n);
        Vec2 uv{};
        if (c.vt >= 0) {
          uv = {float(attrib.texcoords[2 * c.vt]), float(attrib.texcoords[2 * c.vt + 1])};
          if (!std::isfinite(uv.x) || !std::isfinite(uv.y))
            throw InputError(name, "texture coordinate " + std::to_string(c.vt + 1),
                             "must be finite");
        }
        mesh.uvs.push_back(uv);
      }
      mesh.indices.push_back(vit->second);
    }
  }
}

}  // namespace

LoadedModel load_obj(const std::filesystem::path& path, const std::string& name,
                     const ModelLoadContext& context) {
  std::string text = read_text(context.files, path, name);
  std::istringstream stream(text);
  MtlReader reader(path.parent_path(), name, context.files);
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  bool ok = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &stream, &reader,
                             /*triangulate=*/false, /*default_vcols_fallback=*/false);
  if (!reader.error().empty()) throw InputError(name, "", reader.error());
  if (!ok) {
    std::string first = err.substr(0, err.find('\n'));
    throw InputError(name, "", first.empty() ? "not a readable OBJ file" : first);
  }
  const std::vector<Vec3> positions = read_positions(attrib, name);
  const FanTriangles fan = fan_triangulate(attrib, shapes, int(materials.size()), name);
  LoadedModel model;
  for (const tinyobj::material_t& m : materials)
    model.materials.push_back(convert(m, reader, path.parent_path(), name));
  // Each part's vertices are its distinct corners: about one per triangle.
  if (context.memory)
    context.memory->charge(mesh_bytes_estimate(fan.triangles.size(), fan.triangles.size()),
                           "the model's meshes", name);
  build_parts(attrib, positions, fan, name, model);
  std::string missing = reader.missing_warning();
  if (!missing.empty()) model.warnings.push_back(InputError(name, "", missing).what());
  return model;
}

}  // namespace illum
