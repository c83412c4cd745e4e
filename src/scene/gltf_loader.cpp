// glTF 2.0 (.gltf, .glb) through tinygltf (Debian libtinygltf-dev): the
// default scene's node hierarchy, triangle primitives, metallic-roughness
// materials as Cook-Torrance. Images are decoded by illum's own loader.
#include "scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <cstring>
#include <functional>
#include <set>

#include "illum/error.h"
#include "scene/normals.h"

namespace illum {

namespace {

constexpr int kMaxNodeDepth = 256;

// tinygltf hands every image's encoded bytes here; keep them for illum's
// decoder (which knows sRGB from data maps) instead of decoding twice.
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void*) {
  image->image.assign(bytes, bytes + size);
  image->width = image->height = 0;
  return true;
}

class GltfReader {
 public:
  GltfReader(const tinygltf::Model& model, const std::string& name) : model_(model), name_(name) {}

  LoadedModel read() {
    if (!model_.asset.version.starts_with("2"))
      fail("asset.version",
           "glTF " + (model_.asset.version.empty() ? std::string("1.0") : model_.asset.version) +
               " is not supported: only glTF 2.0");
    for (std::size_t i = 0; i < model_.materials.size(); ++i)
      out_.materials.push_back(material(int(i)));
    if (model_.scenes.empty()) {
      // No scene: every root node (a node nobody names as a child).
      std::set<int> children;
      for (const auto& n : model_.nodes) children.insert(n.children.begin(), n.children.end());
      for (int i = 0; i < int(model_.nodes.size()); ++i)
        if (!children.count(i)) visit(i, Mat4::identity(), 0);
    } else {
      int s = model_.defaultScene >= 0 && model_.defaultScene < int(model_.scenes.size())
                  ? model_.defaultScene
                  : 0;
      for (int n : model_.scenes[std::size_t(s)].nodes) visit(n, Mat4::identity(), 0);
    }
    if (out_.parts.empty()) fail("", "the file has no triangles to draw");
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw InputError(name_, where, message);
  }

  // glTF 2.0, 3.5.3: a node's local transform is its matrix, or T * R * S.
  Mat4 local(const tinygltf::Node& n, const std::string& where) const {
    if (n.matrix.size() == 16) {
      Mat4 m;
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) m(r, c) = float(n.matrix[std::size_t(c * 4 + r)]);
      return m;
    }
    Mat4 t = Mat4::identity(), r = Mat4::identity(), s = Mat4::identity();
    if (n.translation.size() == 3)
      t = translation({float(n.translation[0]), float(n.translation[1]), float(n.translation[2])});
    if (n.scale.size() == 3) s = scaling({float(n.scale[0]), float(n.scale[1]), float(n.scale[2])});
    if (n.rotation.size() == 4) {
      double x = n.rotation[0], y = n.rotation[1], z = n.rotation[2], w = n.rotation[3];
      double len = std::sqrt(x * x + y * y + z * z + w * w);
      if (!(len > 0)) fail(where, "rotation must be a non-zero quaternion");
      x /= len, y /= len, z /= len, w /= len;
      r(0, 0) = float(1 - 2 * (y * y + z * z));
      r(0, 1) = float(2 * (x * y - z * w));
      r(0, 2) = float(2 * (x * z + y * w));
      r(1, 0) = float(2 * (x * y + z * w));
      r(1, 1) = float(1 - 2 * (x * x + z * z));
      r(1, 2) = float(2 * (y * z - x * w));
      r(2, 0) = float(2 * (x * z - y * w));
      r(2, 1) = float(2 * (y * z + x * w));
      r(2, 2) = float(1 - 2 * (x * x + y * y));
    }
    return t * r * s;
  }

  void visit(int index, const Mat4& parent, int depth) {
    std::string where = "nodes[" + std::to_string(index) + "]";
    if (index < 0 || index >= int(model_.nodes.size())) fail(where, "no such node");
    if (depth > kMaxNodeDepth || on_path_.count(index))
      fail(where,
           "the node hierarchy has a cycle or is deeper than " + std::to_string(kMaxNodeDepth));
    on_path_.insert(index);
    const tinygltf::Node& node = model_.nodes[std::size_t(index)];
    Mat4 world = parent * local(node, where);
    for (int k = 0; k < 16; ++k)
      if (!std::isfinite(world.m[std::size_t(k / 4)][std::size_t(k % 4)]))
        fail(where, "transform is not finite");
    if (node.mesh >= 0) {
      if (node.mesh >= int(model_.meshes.size())) fail(where + ".mesh", "no such mesh");
      mesh(node.mesh, world);
    }
    for (int child : node.children) visit(child, world, depth + 1);
    on_path_.erase(index);
  }

  // The accessor's elements as floats, `components` per element (glTF 2.0,
  // 3.6.2: normalized integers map to [0, 1] or [-1, 1]).
  std::vector<float> read_floats(int accessor, int components, const std::string& where) const {
    if (accessor < 0 || accessor >= int(model_.accessors.size())) fail(where, "no such accessor");
    const tinygltf::Accessor& a = model_.accessors[std::size_t(accessor)];
    int found = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (found != components)
      fail(where,
           "expected " + std::to_string(components) + " components, got " + std::to_string(found));
    std::vector<float> out(a.count * std::size_t(components), 0.0f);
    if (a.bufferView < 0) return out;  // all zeros (glTF 2.0, 3.6.2.4); sparse is not read
    const uint8_t* base;
    std::size_t stride;
    locate(a, where, base, stride);
    int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    for (std::size_t e = 0; e < a.count; ++e)
      for (int c = 0; c < components; ++c) {
        const uint8_t* p = base + e * stride + std::size_t(c * size);
        float v = 0;
        switch (a.componentType) {
          case TINYGLTF_COMPONENT_TYPE_FLOAT:
            std::memcpy(&v, p, 4);
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
            v = float(*p) / (a.normalized ? 255.0f : 1.0f);
            break;
          case TINYGLTF_COMPONENT_TYPE_BYTE:
            v = std::max(float(int8_t(*p)) / (a.normalized ? 127.0f : 1.0f), -1.0f);
            break;
          case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
            uint16_t u;
            std::memcpy(&u, p, 2);
            v = float(u) / (a.normalized ? 65535.0f : 1.0f);
            break;
          }
          case TINYGLTF_COMPONENT_TYPE_SHORT: {
            int16_t i;
            std::memcpy(&i, p, 2);
            v = std::max(float(i) / (a.normalized ? 32767.0f : 1.0f), -1.0f);
            break;
          }
          default:
            fail(where, "unsupported component type " + std::to_string(a.componentType));
        }
        if (!std::isfinite(v)) fail(where, "element " + std::to_string(e) + " is not finite");
        out[e * std::size_t(components) + std::size_t(c)] = v;
      }
    return out;
  }

  std::vector<uint32_t> read_indices(int accessor, const std::string& where) const {
    if (accessor < 0 || accessor >= int(model_.accessors.size())) fail(where, "no such accessor");
    const tinygltf::Accessor& a = model_.accessors[std::size_t(accessor)];
    if (a.type != TINYGLTF_TYPE_SCALAR || a.bufferView < 0)
      fail(where, "indices must be scalars in a buffer");
    const uint8_t* base;
    std::size_t stride;
    locate(a, where, base, stride);
    std::vector<uint32_t> out(a.count);
    for (std::size_t e = 0; e < a.count; ++e) {
      const uint8_t* p = base + e * stride;
      switch (a.componentType) {
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
          out[e] = *p;
          break;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
          uint16_t u;
          std::memcpy(&u, p, 2);
          out[e] = u;
          break;
        }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
          std::memcpy(&out[e], p, 4);
          break;
        default:
          fail(where, "indices must be unsigned bytes, shorts or ints");
      }
    }
    return out;
  }

  // The first element's address and the stride, checked against the buffer.
  void locate(const tinygltf::Accessor& a, const std::string& where, const uint8_t*& base,
              std::size_t& stride) const {
    if (a.bufferView >= int(model_.bufferViews.size())) fail(where, "no such buffer view");
    const tinygltf::BufferView& view = model_.bufferViews[std::size_t(a.bufferView)];
    if (view.buffer < 0 || view.buffer >= int(model_.buffers.size())) fail(where, "no such buffer");
    const tinygltf::Buffer& buffer = model_.buffers[std::size_t(view.buffer)];
    int element = a.ByteStride(view);
    if (element <= 0) fail(where, "invalid element size or stride");
    stride = std::size_t(element);
    std::size_t element_size =
        std::size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)) *
                    tinygltf::GetNumComponentsInType(uint32_t(a.type)));
    std::size_t start = view.byteOffset + a.byteOffset;
    if (a.count > 0) {
      std::size_t end = start + (a.count - 1) * stride + element_size;
      if (end > view.byteOffset + view.byteLength || end > buffer.data.size() || end < start)
        fail(where, "reaches past the end of its buffer");
    }
    base = buffer.data.data() + start;
  }

  void mesh(int index, const Mat4& world) {
    const tinygltf::Mesh& m = model_.meshes[std::size_t(index)];
    Transform to_world(world);
    if (!to_world.invertible()) return;  // a zero scale draws nothing
    for (std::size_t p = 0; p < m.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = m.primitives[p];
      std::string where =
          "meshes[" + std::to_string(index) + "].primitives[" + std::to_string(p) + "]";
      if (prim.mode != -1 && prim.mode != TINYGLTF_MODE_TRIANGLES)
        fail(where, "mode " + std::to_string(prim.mode) +
                        " is not supported: only triangles (4) are drawn");
      auto position = prim.attributes.find("POSITION");
      if (position == prim.attributes.end()) fail(where, "has no POSITION");
      std::vector<float> pos = read_floats(position->second, 3, where + ".attributes.POSITION");
      const std::size_t n = pos.size() / 3;
      Mesh mesh;
      mesh.positions.resize(n);
      for (std::size_t i = 0; i < n; ++i)
        mesh.positions[i] = to_world.point({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]});
      if (prim.indices >= 0) {
        mesh.indices = read_indices(prim.indices, where + ".indices");
        for (uint32_t i : mesh.indices)
          if (i >= n) fail(where + ".indices", "index " + std::to_string(i) + " out of range");
      } else {
        mesh.indices.resize(n);
        for (std::size_t i = 0; i < n; ++i) mesh.indices[i] = uint32_t(i);
      }
      mesh.indices.resize(mesh.indices.size() / 3 * 3);
      if (mesh.indices.empty()) continue;
      auto normal = prim.attributes.find("NORMAL");
      if (normal != prim.attributes.end()) {
        std::vector<float> nrm = read_floats(normal->second, 3, where + ".attributes.NORMAL");
        if (nrm.size() != pos.size())
          fail(where + ".attributes.NORMAL", "count differs from POSITION");
        mesh.normals.resize(n);
        std::vector<Vec3> averaged;
        for (std::size_t i = 0; i < n; ++i) {
          Vec3 v{nrm[3 * i], nrm[3 * i + 1], nrm[3 * i + 2]};
          if (dot(v, v) == 0) {  // a zero normal cannot be lit: use the faces' average
            if (averaged.empty()) averaged = average_face_normals(mesh.positions, mesh.indices);
            mesh.normals[i] = averaged[i];
          } else {
            mesh.normals[i] = to_world.normal(v);
          }
        }
      } else {
        // Vertex normals from the faces sharing each index (spec).
        mesh.normals = average_face_normals(mesh.positions, mesh.indices);
      }
      int material = prim.material;
      if (material >= int(out_.materials.size())) fail(where + ".material", "no such material");
      int uv_set = material >= 0 ? model_.materials[std::size_t(material)]
                                       .pbrMetallicRoughness.baseColorTexture.texCoord
                                 : 0;
      auto uv = prim.attributes.find("TEXCOORD_" + std::to_string(std::max(uv_set, 0)));
      if (uv != prim.attributes.end()) {
        std::vector<float> t = read_floats(uv->second, 2, where + ".attributes.TEXCOORD");
        if (t.size() / 2 != n) fail(where + ".attributes.TEXCOORD", "count differs from POSITION");
        mesh.uvs.resize(n);
        // glTF's (0,0) is the image's top left; illum's, as OpenGL's, the bottom left.
        for (std::size_t i = 0; i < n; ++i) mesh.uvs[i] = {t[2 * i], 1 - t[2 * i + 1]};
      }
      // The world transform is baked in; a mirroring one reverses the winding (glTF 2.0, 3.7.4).
      const Mat4& w = world;
      float det = w(0, 0) * (w(1, 1) * w(2, 2) - w(1, 2) * w(2, 1)) -
                  w(0, 1) * (w(1, 0) * w(2, 2) - w(1, 2) * w(2, 0)) +
                  w(0, 2) * (w(1, 0) * w(2, 1) - w(1, 1) * w(2, 0));
      if (det < 0)
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
          std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
      out_.parts.push_back({std::move(mesh), material});
    }
  }

  std::shared_ptr<const Texture> texture(int index, bool srgb, const std::string& where) {
    if (index < 0) return nullptr;
    if (index >= int(model_.textures.size())) fail(where, "no such texture");
    int source = model_.textures[std::size_t(index)].source;
    if (source < 0 || source >= int(model_.images.size())) fail(where, "texture has no image");
    const tinygltf::Image& image = model_.images[std::size_t(source)];
    auto key = std::make_pair(source, srgb);
    auto cached = images_.find(key);
    if (cached != images_.end()) return cached->second;
    if (image.image.empty()) fail(where, "image " + std::to_string(source) + " has no data");
    std::string image_name = name_ + ": images[" + std::to_string(source) + "]";
    auto t = load_texture_from_memory(image.image.data(), image.image.size(), image_name, srgb);
    images_.emplace(key, t);
    return t;
  }

  // pbrMetallicRoughness as the spec's Cook-Torrance (glTF 2.0, appendix B).
  Material material(int index) {
    const tinygltf::Material& m = model_.materials[std::size_t(index)];
    std::string where = "materials[" + std::to_string(index) + "]";
    const auto& pbr = m.pbrMetallicRoughness;
    Rgb base{1, 1, 1};
    if (pbr.baseColorFactor.size() >= 3)
      base = {float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
              float(pbr.baseColorFactor[2])};
    if (!is_finite(base) || base.x < 0 || base.y < 0 || base.z < 0)
      fail(where + ".baseColorFactor", "must be finite and >= 0");
    MaterialCoefficients c;
    c.base_color = base;
    c.metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
    c.roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
    Material out;
    out.name = m.name.empty() ? where : m.name;
    out.brdf = CookTorrance::from(c);
    out.ka = base;  // spec: Cook-Torrance's ka defaults to base_color
    out.double_sided = m.doubleSided;
    out.texture_map = texture(pbr.baseColorTexture.index, true, where + ".baseColorTexture");
    out.normal_map_image = texture(m.normalTexture.index, false, where + ".normalTexture");
    return out;
  }

  const tinygltf::Model& model_;
  std::string name_;
  LoadedModel out_;
  std::set<int> on_path_;
  std::map<std::pair<int, bool>, std::shared_ptr<const Texture>> images_;
};

}  // namespace

LoadedModel load_gltf(const std::filesystem::path& path, const std::string& name) {
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                          : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  if (!ok) {
    std::string first = err.substr(0, err.find('\n'));
    while (!first.empty() && (first.back() == ' ' || first.back() == '\r')) first.pop_back();
    throw InputError(name, "", first.empty() ? "not a readable glTF file" : first);
  }
  return GltfReader(model, name).read();
}

}  // namespace illum
