// glTF 2.0 (.gltf, .glb) through tinygltf (Debian libtinygltf-dev): the
// default scene's node hierarchy, triangle primitives, metallic-roughness
// materials as Cook-Torrance. Images are decoded by illum's own loader.
#include "scene/gltf_loader.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cstring>
#include <functional>
#include <limits>
#include <map>
#include <new>
#include <optional>
#include <set>
#include <string_view>
#include <thread>

#include "core/read_file.h"
#include "core/thread_pool.h"
#include "illum/error.h"
#include "scene/gltf_animation.h"
#include "scene/gltf_compression.h"
#include "scene/json_object.h"
#include "scene/normals.h"

namespace illum {

namespace {

constexpr int kMaxNodeDepth = 256;
// An accessor with no buffer view is all zeros: its memory is not bounded by
// the file's size, so by this.
constexpr std::size_t kMaxBufferlessElements = std::size_t(1) << 24;
// Nodes may name one child many times, and each path from a root is an
// instance: 24 nodes can make 2^23. Each costs a mesh of its own.
constexpr std::size_t kMaxInstances = std::size_t(1) << 20;

std::size_t saturating_add(std::size_t a, std::size_t b) {
  return b > std::size_t(-1) - a ? std::size_t(-1) : a + b;
}

// What a node's subtree makes: its instances, their triangles and the bytes
// of their meshes (each instance bakes a mesh of its own).
struct Load {
  std::size_t instances = 0, triangles = 0;
  std::uint64_t bytes = 0;
  void add(const Load& o) {
    instances = saturating_add(instances, o.instances);
    triangles = saturating_add(triangles, o.triangles);
    bytes = o.bytes > kNoMemoryLimit - bytes ? kNoMemoryLimit : bytes + o.bytes;
  }
};

// tinygltf hands every image's encoded bytes here; keep them for illum's
// decoder (which knows sRGB from data maps) instead of decoding twice.
// An image in a buffer view is not taken here: tinygltf 2.7 passes the
// view's declared byteLength without checking it against its buffer (a
// fuzzer found the over-read), so GltfReader::image() reads it, checked.
bool keep_encoded(tinygltf::Image* image, const int, std::string*, std::string*, int, int,
                  const unsigned char* bytes, int size, void*) {
  if (image->bufferView >= 0) {
    image->image.clear();
    return true;
  }
  image->image.assign(bytes, bytes + size);
  image->width = image->height = 0;
  return true;
}

// The glTF texture-coordinate sets (TEXCOORD_n) a material's maps read, in
// the mesh's two slots: Mesh::uvs and Mesh::uvs1.
struct UvSlots {
  int set[2] = {-1, -1};
  // The slot of TEXCOORD_n, taking a free one; -1 when both hold others.
  int slot_for(int n) {
    for (int s = 0; s < 2; ++s) {
      if (set[s] < 0) set[s] = n;
      if (set[s] == n) return s;
    }
    return -1;
  }
};

// The extensions illum reads, so that a file may require them
// (extensionsRequired, glTF 2.0, 3.12). KHR_mesh_quantization only widens
// the component types an attribute may have, which read_floats takes all.
// The two compressions are decoded before the model is read
// (gltf_compression.h).
constexpr std::string_view kImplementedExtensions[] = {"EXT_meshopt_compression",
                                                       "KHR_draco_mesh_compression",
                                                       "KHR_lights_punctual",
                                                       "KHR_materials_emissive_strength",
                                                       "KHR_materials_pbrSpecularGlossiness",
                                                       "KHR_mesh_quantization",
                                                       "KHR_texture_transform"};

// Why a required extension cannot be read, for the ones users meet.
std::string why_not_read(const std::string& extension) {
  if (extension == "KHR_texture_basisu") return "Basis Universal (KTX2) textures are not decoded";
  if (extension == "EXT_texture_webp") return "WebP textures are not decoded";
  return "illum does not implement it";
}

// Refuses, naming the file, a glTF other than 2.0 and one that requires an
// extension illum does not read: both before anything else is read.
void check_version_and_extensions(const std::string& version,
                                  const std::vector<std::string>& required,
                                  const std::string& name) {
  if (!version.starts_with("2"))
    throw InputError(
        name, "asset.version",
        "glTF " + (version.empty() || version.starts_with("1") ? std::string("1.0") : version) +
            " is not supported; illum reads glTF 2.0");
  for (std::size_t i = 0; i < required.size(); ++i) {
    const std::string& e = required[i];
    if (std::find(std::begin(kImplementedExtensions), std::end(kImplementedExtensions), e) ==
        std::end(kImplementedExtensions))
      throw InputError(name, "extensionsRequired[" + std::to_string(i) + "]",
                       "the file requires the extension " + e + ", which illum does not read (" +
                           why_not_read(e) + ")");
  }
}

// KHR_materials_pbrSpecularGlossiness's parameters at a point.
struct SpecularGlossiness {
  Rgb diffuse, specular;
  float glossiness;
};

// Cook-Torrance's parameters from specular-glossiness ones, by the conversion
// in Khronos's glTF-Sample-Viewer and gltf-pipeline: roughness = 1 -
// glossiness; metallic solved from the perceived brightness of the diffuse
// and specular colours (with dielectric F0 = 0.04); base colour blended from
// both.
struct MetalRough {
  Rgb base;
  float metallic, roughness;

  static MetalRough from_specular_glossiness(Rgb diffuse, Rgb specular, float glossiness) {
    auto brightness = [](Rgb v) {
      return std::sqrt(0.299f * v.x * v.x + 0.587f * v.y * v.y + 0.114f * v.z * v.z);
    };
    constexpr float kDielectric = 0.04f;
    float max_specular = std::max({specular.x, specular.y, specular.z});
    float d = brightness(diffuse), s = brightness(specular);
    float metallic = 0;
    if (s >= kDielectric) {
      float a = kDielectric;
      float b = d * (1 - max_specular) / (1 - kDielectric) + s - 2 * kDielectric;
      float c = kDielectric - s;
      metallic =
          std::clamp((-b + std::sqrt(std::max(b * b - 4 * a * c, 0.0f))) / (2 * a), 0.0f, 1.0f);
    }
    Rgb from_diffuse =
        diffuse * ((1 - max_specular) / (1 - kDielectric) / std::max(1 - metallic, 1e-4f));
    Rgb from_specular = (specular - Rgb{1, 1, 1} * (kDielectric * (1 - metallic))) *
                        (1 / std::max(metallic, 1e-4f));
    return {clamp01(lerp(from_diffuse, from_specular, metallic * metallic)), metallic,
            std::clamp(1 - glossiness, 0.0f, 1.0f)};
  }
};

class GltfReader {
 public:
  // `warnings` are tinygltf's: an external image it could not read is one.
  // `folder` is the glTF file's, where external images are looked for.
  GltfReader(const tinygltf::Model& model, const std::string& name, const ModelLoadContext& context,
             std::string warnings, std::filesystem::path folder)
      : model_(model),
        name_(name),
        max_triangles_(context.max_triangles),
        warnings_(std::move(warnings)),
        memory_(context.memory),
        threads_(context.threads),
        folder_(std::move(folder)) {}

  LoadedModel read() {
    check_version_and_extensions(model_.asset.version, model_.extensionsRequired, name_);
    decode_images_in_parallel();
    for (std::size_t i = 0; i < model_.materials.size(); ++i)
      out_.materials.push_back(material(int(i)));
    std::vector<int> roots = root_nodes();
    // Counted before any instance is made: the hierarchy can multiply a
    // kilobyte into millions.
    subtree_.assign(model_.nodes.size(), std::nullopt);
    Load total;
    for (int n : roots) {
      total.add(count(n, 0));
      check_load(total, "nodes[" + std::to_string(n) + "]");
    }
    if (memory_)
      memory_->charge(total.bytes,
                      "the meshes of the model's " + std::to_string(total.instances) + " instances",
                      name_);
    for (int n : roots) visit(n, Mat4::identity(), 0);
    if (out_.parts.empty()) fail("", "the file has no triangles to draw");
    if (!model_.animations.empty()) out_.rig = rig(roots);
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(const std::string& where, const std::string& message) const {
    throw InputError(name_, where, message);
  }

  std::vector<int> root_nodes() const {
    std::vector<int> roots;
    if (model_.scenes.empty()) {
      // No scene: every root node (a node nobody names as a child).
      std::set<int> children;
      for (const auto& n : model_.nodes) children.insert(n.children.begin(), n.children.end());
      for (int i = 0; i < int(model_.nodes.size()); ++i)
        if (!children.count(i)) roots.push_back(i);
    } else {
      int s = model_.defaultScene >= 0 && model_.defaultScene < int(model_.scenes.size())
                  ? model_.defaultScene
                  : 0;
      roots = model_.scenes[std::size_t(s)].nodes;
    }
    return roots;
  }

  // The node's index checked, and the node put on the path from the root.
  const tinygltf::Node& enter(int index, int depth, const std::string& where) {
    if (index < 0 || index >= int(model_.nodes.size())) fail(where, "no such node");
    if (depth > kMaxNodeDepth || on_path_.count(index))
      fail(where,
           "the node hierarchy has a cycle or is deeper than " + std::to_string(kMaxNodeDepth));
    on_path_.insert(index);
    return model_.nodes[std::size_t(index)];
  }

  void check_load(const Load& load, const std::string& where) const {
    if (load.instances > kMaxInstances)
      fail(where,
           "the node hierarchy makes more than " + std::to_string(kMaxInstances) + " instances");
    if (load.triangles > max_triangles_)
      fail(where, "the model has more than " + std::to_string(max_triangles_) +
                      " triangles over its instances (the limit; see --max-triangles)");
  }

  // The element count of an accessor, or 0 for none.
  std::size_t accessor_count(int accessor) const {
    return accessor >= 0 && accessor < int(model_.accessors.size())
               ? model_.accessors[std::size_t(accessor)].count
               : 0;
  }

  // The triangles a mesh's primitives declare and the bytes of the mesh that
  // mesh() bakes from them (upper bounds: read_floats and read_indices check
  // the accessors later). The bytes follow the vertices, not the triangles:
  // one triangle may come with millions of vertices (zeros, without a
  // buffer), and every instance keeps them all.
  Load mesh_load(int index) const {
    Load load;
    if (index < 0 || index >= int(model_.meshes.size())) return load;
    for (const tinygltf::Primitive& prim : model_.meshes[std::size_t(index)].primitives) {
      auto position = prim.attributes.find("POSITION");
      const std::size_t vertices =
          position != prim.attributes.end() ? accessor_count(position->second) : 0;
      const std::size_t indices = prim.indices >= 0 ? accessor_count(prim.indices) : vertices;
      load.triangles = saturating_add(load.triangles, indices / 3);
      // Positions and normals always; what read_tangents, read_colors and
      // read_uv_sets keep (at most two texture-coordinate sets) when present.
      std::uint64_t per_vertex = 2 * sizeof(Vec3);
      if (prim.attributes.count("TANGENT")) per_vertex += sizeof(Vec4);
      if (prim.attributes.count("COLOR_0")) per_vertex += sizeof(Rgb);
      int uv_sets = 0;
      for (const auto& [name, accessor] : prim.attributes)
        if (name.starts_with("TEXCOORD_")) ++uv_sets;
      per_vertex += std::uint64_t(std::min(uv_sets, 2)) * sizeof(Vec2);
      load.add({0, 0, saturating_product(vertices, per_vertex)});
      load.add({0, 0, saturating_product(indices, sizeof(uint32_t))});
    }
    return load;
  }

  // A subtree's instances, triangles and bytes, each node's counted once however
  // often it is instanced.
  Load count(int index, int depth) {
    if (index >= 0 && index < int(subtree_.size()) && subtree_[std::size_t(index)])
      return *subtree_[std::size_t(index)];
    std::string where = "nodes[" + std::to_string(index) + "]";
    const tinygltf::Node& node = enter(index, depth, where);
    Load load = mesh_load(node.mesh);
    load.instances = 1;
    for (int child : node.children) load.add(count(child, depth + 1));
    check_load(load, where);
    on_path_.erase(index);
    subtree_[std::size_t(index)] = load;
    return load;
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
      r = unit_quaternion_matrix(x / len, y / len, z / len, w / len);
    }
    return t * r * s;
  }

  void visit(int index, const Mat4& parent, int depth) {
    std::string where = "nodes[" + std::to_string(index) + "]";
    const tinygltf::Node& node = enter(index, depth, where);
    node_path_.push_back(index);
    Mat4 world = parent * local(node, where);
    for (int k = 0; k < 16; ++k)
      if (!std::isfinite(world.m[std::size_t(k / 4)][std::size_t(k % 4)]))
        fail(where, "transform is not finite");
    if (node.mesh >= 0) {
      if (node.mesh >= int(model_.meshes.size())) fail(where + ".mesh", "no such mesh");
      mesh(node.mesh, world);
    }
    if (node.camera >= 0) camera(node.camera, world, where + ".camera", node.name);
    auto punctual = node.extensions.find("KHR_lights_punctual");
    if (punctual != node.extensions.end() && punctual->second.Has("light"))
      light(punctual->second.Get("light").GetNumberAsInt(), world,
            where + ".extensions.KHR_lights_punctual.light");
    for (int child : node.children) visit(child, world, depth + 1);
    on_path_.erase(index);
    node_path_.pop_back();
  }

  // The accessor's elements as floats, `components` per element (glTF 2.0,
  // 3.6.2: normalized integers map to [0, 1] or [-1, 1]), with its sparse
  // substitutions applied (3.6.2.3).
  std::vector<float> read_floats(int accessor, int components, const std::string& where) const {
    if (accessor < 0 || accessor >= int(model_.accessors.size())) fail(where, "no such accessor");
    const tinygltf::Accessor& a = model_.accessors[std::size_t(accessor)];
    int found = tinygltf::GetNumComponentsInType(uint32_t(a.type));
    if (found != components)
      fail(where,
           "expected " + std::to_string(components) + " components, got " + std::to_string(found));
    // The declared count is checked against the buffer (or, for an accessor
    // without one, a limit) before anything is allocated for it.
    const uint8_t* base = nullptr;
    std::size_t stride = 0;
    if (a.bufferView >= 0)
      locate(a, where, base, stride);
    else if (a.count > kMaxBufferlessElements)
      fail(where, "count " + std::to_string(a.count) + " without a buffer view is too large");
    std::vector<float> out(a.count * std::size_t(components), 0.0f);
    // Without a buffer view, all zeros (glTF 2.0, 3.6.2.4) but for the sparse ones.
    if (a.bufferView >= 0) read_elements(a, base, stride, a.count, components, where, out.data());
    if (a.sparse.isSparse) apply_sparse(a, components, where + ".sparse", out);
    return out;
  }

  // `count` elements from `base`, `stride` bytes apart, into `out`.
  void read_elements(const tinygltf::Accessor& a, const uint8_t* base, std::size_t stride,
                     std::size_t count, int components, const std::string& where,
                     float* out) const {
    int size = tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType));
    for (std::size_t e = 0; e < count; ++e)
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
            // Only a normalized value is clamped: KHR_mesh_quantization's
            // plain integers (positions) may be below -1.
            v = float(int8_t(*p));
            if (a.normalized) v = std::max(v / 127.0f, -1.0f);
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
            v = float(i);
            if (a.normalized) v = std::max(v / 32767.0f, -1.0f);
            break;
          }
          default:
            fail(where, "unsupported component type " + std::to_string(a.componentType));
        }
        if (!std::isfinite(v)) fail(where, "element " + std::to_string(e) + " is not finite");
        out[e * std::size_t(components) + std::size_t(c)] = v;
      }
  }

  // glTF 2.0, 3.6.2.3: `count` indices (unsigned, increasing) and as many
  // values, tightly packed in the accessor's own type, replace the elements
  // at those indices.
  void apply_sparse(const tinygltf::Accessor& a, int components, const std::string& where,
                    std::vector<float>& out) const {
    if (a.sparse.count < 1) fail(where + ".count", "must be at least 1");
    const std::size_t count = std::size_t(a.sparse.count);
    if (count > a.count) fail(where + ".count", "exceeds the accessor's count");
    const int index_type = a.sparse.indices.componentType;
    std::size_t index_size = index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                             : index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                             : index_type == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                                    : 0;
    if (index_size == 0)
      fail(where + ".indices.componentType", "must be an unsigned byte, short or int");
    const std::size_t element_size =
        std::size_t(tinygltf::GetComponentSizeInBytes(uint32_t(a.componentType)) * components);
    const uint8_t* indices = view_bytes(a.sparse.indices.bufferView, a.sparse.indices.byteOffset,
                                        count, index_size, where + ".indices");
    const uint8_t* values = view_bytes(a.sparse.values.bufferView, a.sparse.values.byteOffset,
                                       count, element_size, where + ".values");
    std::vector<float> replaced(count * std::size_t(components));
    read_elements(a, values, element_size, count, components, where + ".values", replaced.data());
    for (std::size_t k = 0; k < count; ++k) {
      uint32_t i = 0;
      std::memcpy(&i, indices + k * index_size, index_size);  // little-endian (glTF 2.0, 3.6.2.1)
      if (i >= a.count)
        fail(where + ".indices", "index " + std::to_string(i) + " is past the accessor's count");
      std::copy_n(&replaced[k * std::size_t(components)], components,
                  &out[std::size_t(i) * std::size_t(components)]);
    }
  }

  // The address of `count` packed elements of `size` bytes at `offset` in a
  // buffer view, checked to lie within the view and its buffer.
  const uint8_t* view_bytes(int view_index, long long offset, std::size_t count, std::size_t size,
                            const std::string& where) const {
    if (view_index < 0 || view_index >= int(model_.bufferViews.size()))
      fail(where + ".bufferView", "no such buffer view");
    const tinygltf::BufferView& view = model_.bufferViews[std::size_t(view_index)];
    if (view.buffer < 0 || view.buffer >= int(model_.buffers.size()))
      fail(where + ".bufferView", "no such buffer");
    const std::vector<unsigned char>& data = model_.buffers[std::size_t(view.buffer)].data;
    // In this order, so that no sum or product of declared sizes can wrap.
    if (offset < 0 || view.byteOffset > data.size() ||
        view.byteLength > data.size() - view.byteOffset || std::size_t(offset) > view.byteLength ||
        count > (view.byteLength - std::size_t(offset)) / std::max<std::size_t>(size, 1))
      fail(where, "reaches past the end of its buffer view");
    return data.data() + view.byteOffset + std::size_t(offset);
  }

  std::vector<uint32_t> read_indices(int accessor, const std::string& where) const {
    if (accessor < 0 || accessor >= int(model_.accessors.size())) fail(where, "no such accessor");
    const tinygltf::Accessor& a = model_.accessors[std::size_t(accessor)];
    if (a.type != TINYGLTF_TYPE_SCALAR || a.bufferView < 0)
      fail(where, "indices must be scalars in a buffer");
    if (a.sparse.isSparse) fail(where + ".sparse", "sparse indices are not read");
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
      // In this order, so that no product or sum of declared sizes can wrap.
      std::size_t limit = std::min(buffer.data.size(), view.byteOffset + view.byteLength);
      if (view.byteOffset + view.byteLength < view.byteOffset || start < view.byteOffset ||
          start > limit || element_size > limit - start ||
          a.count - 1 > (limit - start - element_size) / stride)
        fail(where, "reaches past the end of its buffer");
    }
    base = buffer.data.data() + start;
  }

  // NORMAL, or the faces' average where it is absent or zero (spec).
  void read_normals(const tinygltf::Primitive& prim, const Transform& to_world,
                    const std::string& where, Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    auto normal = prim.attributes.find("NORMAL");
    if (normal != prim.attributes.end()) {
      std::vector<float> nrm = read_floats(normal->second, 3, where + ".attributes.NORMAL");
      if (nrm.size() != 3 * n) fail(where + ".attributes.NORMAL", "count differs from POSITION");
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
  }

  // TANGENT, dropped (to be generated) where one spans no frame.
  void read_tangents(const tinygltf::Primitive& prim, const Transform& to_world,
                     const std::string& where, Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    auto tangent = prim.attributes.find("TANGENT");
    if (tangent != prim.attributes.end()) {
      std::vector<float> tan = read_floats(tangent->second, 4, where + ".attributes.TANGENT");
      if (tan.size() / 4 != n) fail(where + ".attributes.TANGENT", "count differs from POSITION");
      mesh.tangents.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        Vec3 t = normalize(to_world.vector({tan[4 * i], tan[4 * i + 1], tan[4 * i + 2]}));
        float w = (tan[4 * i + 3] < 0) != to_world.mirrors() ? -1.0f : 1.0f;
        mesh.tangents[i] = {t.x, t.y, t.z, w};
        // A tangent that is zero or along the normal spans no frame (seen
        // in AnimatedMorphCube): generate them all (MikkTSpace) instead.
        Vec3 across = t - mesh.normals[i] * dot(mesh.normals[i], t);
        if (!(dot(across, across) > 1e-4f)) {
          mesh.tangents.clear();
          break;
        }
      }
    }
  }

  void read_colors(const tinygltf::Primitive& prim, const std::string& where, Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    auto color = prim.attributes.find("COLOR_0");
    if (color != prim.attributes.end()) {
      // glTF 2.0, 3.7.2.1: RGB or RGBA, linear; alpha is not used.
      int accessor = color->second;
      int components = accessor >= 0 && accessor < int(model_.accessors.size()) &&
                               model_.accessors[std::size_t(accessor)].type == TINYGLTF_TYPE_VEC4
                           ? 4
                           : 3;
      std::vector<float> c = read_floats(accessor, components, where + ".attributes.COLOR_0");
      if (c.size() / std::size_t(components) != n)
        fail(where + ".attributes.COLOR_0", "count differs from POSITION");
      mesh.colors.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const float* rgb = &c[i * std::size_t(components)];
        mesh.colors[i] = {std::max(rgb[0], 0.0f), std::max(rgb[1], 0.0f), std::max(rgb[2], 0.0f)};
      }
    }
  }

  // The texture-coordinate sets the material's maps read (UvSlots), as uvs
  // and uvs1.
  void read_uv_sets(const tinygltf::Primitive& prim, const UvSlots& slots, const std::string& where,
                    Mesh& mesh) {
    const std::size_t n = mesh.positions.size();
    for (int slot = 0; slot < 2; ++slot) {
      if (slot == 1 && slots.set[1] < 0) break;
      std::string name = "TEXCOORD_" + std::to_string(std::max(slots.set[slot], 0));
      auto uv = prim.attributes.find(name);
      if (uv == prim.attributes.end()) continue;
      std::vector<float> t = read_floats(uv->second, 2, where + ".attributes." + name);
      if (t.size() / 2 != n) fail(where + ".attributes." + name, "count differs from POSITION");
      std::vector<Vec2>& out = slot == 0 ? mesh.uvs : mesh.uvs1;
      out.resize(n);
      // glTF's (0,0) is the image's top left; illum's, as OpenGL's, the bottom left.
      for (std::size_t i = 0; i < n; ++i) out[i] = {t[2 * i], 1 - t[2 * i + 1]};
    }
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
      read_normals(prim, to_world, where, mesh);
      read_tangents(prim, to_world, where, mesh);
      read_colors(prim, where, mesh);
      int material = prim.material;
      if (material >= int(out_.materials.size())) fail(where + ".material", "no such material");
      const UvSlots uv_slots = material >= 0 ? uv_slots_[std::size_t(material)] : UvSlots{};
      read_uv_sets(prim, uv_slots, where, mesh);
      // The world transform is baked in; a mirroring one reverses the winding (glTF 2.0, 3.7.4).
      if (to_world.mirrors())
        for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3)
          std::swap(mesh.indices[i + 1], mesh.indices[i + 2]);
      out_.parts.push_back({std::move(mesh), material});
      if (!model_.animations.empty())
        rig_parts_.push_back(rig_part(prim, where, world, pos, out_.parts.back().mesh));
    }
  }

  // What poses a part (scene/gltf_animation.h): its node path and world at
  // rest, and for a skinned or morphed one its own vertices, the loaded
  // normals turned back into the mesh's space (the inverse of the inverse
  // transpose is the transpose), its joints and weights, its targets.
  GltfPart rig_part(const tinygltf::Primitive& prim, const std::string& where, const Mat4& world,
                    const std::vector<float>& pos, const Mesh& loaded) const {
    GltfPart part;
    part.path = node_path_;
    part.rest_world = world;
    const tinygltf::Node& node = model_.nodes[std::size_t(node_path_.back())];
    const bool skinned = node.skin >= 0 && node.skin < int(model_.skins.size()) &&
                         prim.attributes.count("JOINTS_0") && prim.attributes.count("WEIGHTS_0");
    if (!skinned && prim.targets.empty()) return part;
    const std::size_t n = pos.size() / 3;
    for (std::size_t i = 0; i < n; ++i) {
      part.positions.push_back({pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]});
      Vec3 w = loaded.normals[i];
      part.normals.push_back(
          normalize(Vec3{world(0, 0) * w.x + world(1, 0) * w.y + world(2, 0) * w.z,
                         world(0, 1) * w.x + world(1, 1) * w.y + world(2, 1) * w.z,
                         world(0, 2) * w.x + world(1, 2) * w.y + world(2, 2) * w.z}));
    }
    if (skinned) read_skinning(prim, where, node.skin, n, part);
    for (std::size_t k = 0; k < prim.targets.size(); ++k) {
      std::string at = where + ".targets[" + std::to_string(k) + "]";
      auto read_target = [&](const char* name) {
        std::vector<Vec3> out;
        auto found = prim.targets[k].find(name);
        if (found == prim.targets[k].end()) return out;
        std::vector<float> d = read_floats(found->second, 3, at + "." + name);
        if (d.size() != 3 * n) fail(at + "." + name, "count differs from POSITION");
        for (std::size_t i = 0; i < n; ++i) out.push_back({d[3 * i], d[3 * i + 1], d[3 * i + 2]});
        return out;
      };
      part.morph_positions.push_back(read_target("POSITION"));
      if (part.morph_positions.back().empty()) part.morph_positions.back().assign(n, {0, 0, 0});
      part.morph_normals.push_back(read_target("NORMAL"));
    }
    return part;
  }

  // The file's nodes, skins and animations, for scene_at_frame to pose.
  std::shared_ptr<const GltfRig> rig(const std::vector<int>& roots) const {
    auto rig = std::make_shared<GltfRig>();
    rig->roots = roots;
    for (const tinygltf::Node& n : model_.nodes) {
      GltfNode g;
      if (n.matrix.size() == 16) {
        Mat4 m;
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m(r, c) = float(n.matrix[std::size_t(c * 4 + r)]);
        g.matrix = m;
      }
      if (n.translation.size() == 3)
        g.translation = {float(n.translation[0]), float(n.translation[1]), float(n.translation[2])};
      if (n.rotation.size() == 4)
        g.rotation = {float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]),
                      float(n.rotation[3])};
      if (n.scale.size() == 3) g.scale = {float(n.scale[0]), float(n.scale[1]), float(n.scale[2])};
      const std::vector<double>* weights = &n.weights;
      if (weights->empty() && n.mesh >= 0 && n.mesh < int(model_.meshes.size()))
        weights = &model_.meshes[std::size_t(n.mesh)].weights;
      for (double w : *weights) g.weights.push_back(float(w));
      g.children = n.children;
      rig->nodes.push_back(std::move(g));
    }
    for (std::size_t i = 0; i < model_.skins.size(); ++i) rig->skins.push_back(skin(int(i)));
    for (std::size_t i = 0; i < model_.animations.size(); ++i) rig->clips.push_back(clip(int(i)));
    rig->parts = rig_parts_;
    return rig;
  }

  GltfSkin skin(int index) const {
    const tinygltf::Skin& s = model_.skins[std::size_t(index)];
    std::string where = "skins[" + std::to_string(index) + "]";
    GltfSkin out;
    for (int j : s.joints) {
      if (j < 0 || j >= int(model_.nodes.size())) fail(where + ".joints", "no such node");
      out.joints.push_back(j);
    }
    out.inverse_bind.assign(out.joints.size(), Mat4::identity());
    if (s.inverseBindMatrices >= 0) {
      std::vector<float> m = read_floats(s.inverseBindMatrices, 16, where + ".inverseBindMatrices");
      if (m.size() != 16 * out.joints.size())
        fail(where + ".inverseBindMatrices", "needs one matrix per joint");
      for (std::size_t j = 0; j < out.joints.size(); ++j)
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r)
            out.inverse_bind[j](r, c) = m[16 * j + std::size_t(c * 4 + r)];
    }
    return out;
  }

  // glTF 2.0, 3.11: channels that target a node's path, samplers of key
  // times and values (three per key for CUBICSPLINE).
  GltfClip clip(int index) const {
    const tinygltf::Animation& a = model_.animations[std::size_t(index)];
    std::string where = "animations[" + std::to_string(index) + "]";
    GltfClip out;
    out.name = a.name;
    out.samplers.resize(a.samplers.size());
    std::vector<bool> read(a.samplers.size(), false);
    for (std::size_t c = 0; c < a.channels.size(); ++c) {
      const tinygltf::AnimationChannel& ch = a.channels[c];
      std::string at = where + ".channels[" + std::to_string(c) + "]";
      if (ch.target_node < 0) continue;  // an extension's target
      if (ch.target_node >= int(model_.nodes.size())) fail(at + ".target.node", "no such node");
      GltfChannel g;
      g.node = ch.target_node;
      static const std::map<std::string, GltfChannel::Path> kPaths = {
          {"translation", GltfChannel::Path::translation},
          {"rotation", GltfChannel::Path::rotation},
          {"scale", GltfChannel::Path::scale},
          {"weights", GltfChannel::Path::weights}};
      auto path = kPaths.find(ch.target_path);
      if (path == kPaths.end()) continue;  // "pointer" and other extensions' paths
      g.path = path->second;
      if (ch.sampler < 0 || ch.sampler >= int(a.samplers.size()))
        fail(at + ".sampler", "no such sampler");
      g.sampler = ch.sampler;
      int components = g.path == GltfChannel::Path::rotation  ? 4
                       : g.path == GltfChannel::Path::weights ? morph_target_count(g.node)
                                                              : 3;
      std::size_t si = std::size_t(ch.sampler);
      if (!read[si]) {
        out.samplers[si] = sampler(a.samplers[si], components,
                                   where + ".samplers[" + std::to_string(ch.sampler) + "]");
        read[si] = true;
        if (!out.samplers[si].input.empty())
          out.duration = std::max(out.duration, out.samplers[si].input.back());
      } else if (out.samplers[si].components != components) {
        fail(at, "its sampler is shared with a channel of another kind");
      }
      if (components > 0) out.channels.push_back(g);
    }
    return out;
  }

  int morph_target_count(int node) const {
    int mesh = model_.nodes[std::size_t(node)].mesh;
    if (mesh < 0 || mesh >= int(model_.meshes.size())) return 0;
    const tinygltf::Mesh& m = model_.meshes[std::size_t(mesh)];
    return m.primitives.empty() ? 0 : int(m.primitives[0].targets.size());
  }

  GltfSampler sampler(const tinygltf::AnimationSampler& s, int components,
                      const std::string& where) const {
    GltfSampler out;
    out.components = components;
    if (s.interpolation == "STEP") {
      out.interpolation = GltfInterpolation::step;
    } else if (s.interpolation == "CUBICSPLINE") {
      out.interpolation = GltfInterpolation::cubic_spline;
    } else if (s.interpolation.empty() || s.interpolation == "LINEAR") {
      out.interpolation = GltfInterpolation::linear;
    } else {
      fail(where + ".interpolation", "must be LINEAR, STEP or CUBICSPLINE");
    }
    out.input = read_floats(s.input, 1, where + ".input");
    if (out.input.empty()) fail(where + ".input", "has no keys");
    for (std::size_t i = 1; i < out.input.size(); ++i)
      if (!(out.input[i] > out.input[i - 1])) fail(where + ".input", "key times must increase");
    if (components == 0) return out;
    const tinygltf::Accessor* a = s.output >= 0 && s.output < int(model_.accessors.size())
                                      ? &model_.accessors[std::size_t(s.output)]
                                      : nullptr;
    // Weights are scalars, `components` of them a key; the rest vectors.
    int per_element = a ? tinygltf::GetNumComponentsInType(uint32_t(a->type)) : components;
    out.output = read_floats(s.output, per_element, where + ".output");
    std::size_t per_key =
        std::size_t(components) * (out.interpolation == GltfInterpolation::cubic_spline ? 3 : 1);
    if (out.output.size() != per_key * out.input.size())
      fail(where + ".output", "has " + std::to_string(out.output.size()) + " values for " +
                                  std::to_string(out.input.size()) + " keys of " +
                                  std::to_string(per_key));
    return out;
  }

  // JOINTS_n and WEIGHTS_n, four influences a set, as many sets as given.
  void read_skinning(const tinygltf::Primitive& prim, const std::string& where, int skin,
                     std::size_t n, GltfPart& part) const {
    part.skin = skin;
    const std::size_t joints = model_.skins[std::size_t(skin)].joints.size();
    std::vector<std::pair<std::vector<float>, std::vector<float>>> sets;
    for (int set = 0;; ++set) {
      std::string j = "JOINTS_" + std::to_string(set), w = "WEIGHTS_" + std::to_string(set);
      auto js = prim.attributes.find(j), ws = prim.attributes.find(w);
      if (js == prim.attributes.end() || ws == prim.attributes.end()) break;
      sets.push_back({read_floats(js->second, 4, where + ".attributes." + j),
                      read_floats(ws->second, 4, where + ".attributes." + w)});
      if (sets.back().first.size() != 4 * n || sets.back().second.size() != 4 * n)
        fail(where + ".attributes." + j, "count differs from POSITION");
    }
    const std::size_t k = 4 * sets.size();
    part.influences = int(k);
    part.joints.resize(n * k);
    part.weights.resize(n * k);
    for (std::size_t v = 0; v < n; ++v) {
      float sum = 0;
      for (std::size_t s = 0; s < sets.size(); ++s)
        for (std::size_t c = 0; c < 4; ++c) {
          float joint = sets[s].first[4 * v + c], weight = sets[s].second[4 * v + c];
          if (weight != 0 && !(joint >= 0 && joint < float(joints)))
            fail(where + ".attributes.JOINTS_" + std::to_string(s),
                 "joint " + std::to_string(joint) + " is not one of the skin's " +
                     std::to_string(joints));
          part.joints[v * k + 4 * s + c] = weight != 0 ? uint32_t(joint) : 0;
          part.weights[v * k + 4 * s + c] = weight;
          sum += weight;
        }
      // Weights should sum to 1 (glTF 2.0, 3.7.3.3); exporters' rounding
      // leaves them near it, which would scale the vertex: renormalized.
      if (sum > 0)
        for (std::size_t i = 0; i < k; ++i) part.weights[v * k + i] /= sum;
    }
  }

  // An image a material's map reads, which decode_images_in_parallel
  // decoded (charged already), threw for (thrown now, as it would be now),
  // or not: then decoded here.
  struct Decoded {
    std::shared_ptr<const Texture> texture;
    std::exception_ptr error;
  };

  // The metallic-roughness materials' images (all five maps: the common
  // case), decoded across threads_ before the materials are read: a
  // 2048^2 JPEG takes 60 ms to decode. They are charged to the memory
  // budget first, one after another in the order the materials ask for
  // them, from their headers (so the refusal names the same image); the
  // first image refused, and any the materials ask for otherwise, are left
  // to image(). Which thread decodes which image changes no result.
  void decode_images_in_parallel() {
    struct Job {
      std::pair<int, bool> key;
      std::string name;
      std::pair<const unsigned char*, std::size_t> bytes;
    };
    std::vector<Job> jobs;
    std::set<std::pair<int, bool>> seen;
    bool refused = false;  // then the rest go to image(), in order
    auto want = [&](int texture, bool srgb) {
      if (refused || texture < 0 || texture >= int(model_.textures.size())) return;
      const int source = model_.textures[std::size_t(texture)].source;
      if (source < 0 || source >= int(model_.images.size()) || !seen.insert({source, srgb}).second)
        return;
      const std::string name = name_ + ": images[" + std::to_string(source) + "]";
      try {
        const auto bytes = image_bytes(source, "");
        const TextureHeader header = texture_header(bytes.first, bytes.second, name, srgb);
        if (memory_) reservation(name)(header.width, header.height, header.bytes);
        jobs.push_back({{source, srgb}, name, bytes});
      } catch (const InputError&) {
        refused = true;
      }
    };
    for (const tinygltf::Material& m : model_.materials) {
      want(m.pbrMetallicRoughness.baseColorTexture.index, true);
      want(m.pbrMetallicRoughness.metallicRoughnessTexture.index, false);
      want(m.normalTexture.index, false);
      want(m.emissiveTexture.index, true);
      want(m.occlusionTexture.index, false);
    }
    // Largest file first: the images that hold the most while decoding (a
    // progressive JPEG keeps every coefficient, 6 bytes a texel) run while
    // the fewest finished pyramids are held. The charges above stay in the
    // materials' order.
    std::vector<std::size_t> order(jobs.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return jobs[a].bytes.second > jobs[b].bytes.second;
    });
    std::vector<Decoded> decoded(jobs.size());
    auto decode = [&](std::size_t i, int) {
      const std::size_t k = order[i];
      try {
        const Job& job = jobs[k];
        decoded[k].texture =
            load_texture_from_memory(job.bytes.first, job.bytes.second, job.name, job.key.second);
      } catch (...) {
        decoded[k].error = std::current_exception();
      }
    };
    if (threads_ == 1 || jobs.size() < 2) {
      for (std::size_t k = 0; k < jobs.size(); ++k) decode(k, 0);
    } else {
      const int hardware = int(std::max(1u, std::thread::hardware_concurrency()));
      ThreadPool pool(
          int(std::min<std::size_t>(jobs.size(), std::size_t(threads_ > 0 ? threads_ : hardware))));
      pool.parallel_for(jobs.size(), decode);
    }
    for (std::size_t k = 0; k < jobs.size(); ++k)
      decoded_.emplace(jobs[k].key, std::move(decoded[k]));
  }

  std::shared_ptr<const Texture> image(int source, bool srgb, const std::string& where) {
    if (source < 0 || source >= int(model_.images.size())) fail(where, "texture has no image");
    auto key = std::make_pair(source, srgb);
    auto cached = images_.find(key);
    if (cached != images_.end()) return cached->second;
    if (auto done = decoded_.find(key); done != decoded_.end()) {
      if (done->second.error) std::rethrow_exception(done->second.error);
      images_.emplace(key, done->second.texture);
      return done->second.texture;
    }
    std::string image_name = name_ + ": images[" + std::to_string(source) + "]";
    auto [bytes, size] = image_bytes(source, where);
    auto t = load_texture_from_memory(bytes, size, image_name, srgb, reservation(image_name));
    images_.emplace(key, t);
    return t;
  }

  // The alpha channel of an image (load_alpha_from_memory), or nullptr.
  std::shared_ptr<const Texture> alpha_image(int source, const std::string& where) {
    if (source < 0 || source >= int(model_.images.size())) fail(where, "texture has no image");
    auto cached = alphas_.find(source);
    if (cached != alphas_.end()) return cached->second;
    std::string image_name = name_ + ": images[" + std::to_string(source) + "]";
    auto [bytes, size] = image_bytes(source, where);
    auto t = load_alpha_from_memory(bytes, size, image_name, reservation(image_name));
    alphas_.emplace(source, t);
    return t;
  }

  // An image's encoded bytes: from its file or data URI, or its buffer view.
  std::pair<const unsigned char*, std::size_t> image_bytes(int source, const std::string& where) {
    const tinygltf::Image& image = model_.images[std::size_t(source)];
    const unsigned char* bytes = image.image.data();
    std::size_t size = image.image.size();
    if (image.bufferView >= 0) {
      std::string at = "images[" + std::to_string(source) + "].bufferView";
      if (image.bufferView >= int(model_.bufferViews.size())) fail(at, "no such buffer view");
      const tinygltf::BufferView& view = model_.bufferViews[std::size_t(image.bufferView)];
      if (view.buffer < 0 || view.buffer >= int(model_.buffers.size())) fail(at, "no such buffer");
      const std::vector<unsigned char>& data = model_.buffers[std::size_t(view.buffer)].data;
      if (view.byteOffset > data.size() || view.byteLength > data.size() - view.byteOffset)
        fail(at, "reaches past the end of its buffer");
      bytes = data.data() + view.byteOffset;
      size = view.byteLength;
    }
    if (size == 0) fail(where, no_data(source, image));
    return {bytes, size};
  }

  // Why an image has no bytes: its file missing (named as looked for, in
  // the glTF file's folder), unreadable, or empty.
  std::string no_data(int source, const tinygltf::Image& image) const {
    std::string reason = read_error(image);
    if (reason.empty() && !image.uri.empty() && !image.uri.starts_with("data:"))
      return "image " + std::to_string(source) + "'s file " +
             (folder_ / percent_decoded(image.uri)).string() + " is missing";
    return "image " + std::to_string(source) + " has no data" + reason;
  }

  // A URI's %XX escapes decoded (RFC 3986, 2.1), as tinygltf does before
  // looking for the file.
  static std::string percent_decoded(const std::string& uri) {
    std::string out;
    for (std::size_t i = 0; i < uri.size(); ++i) {
      if (uri[i] == '%' && i + 2 < uri.size() && std::isxdigit(uint8_t(uri[i + 1])) &&
          std::isxdigit(uint8_t(uri[i + 2]))) {
        out += char(std::stoi(uri.substr(i + 1, 2), nullptr, 16));
        i += 2;
      } else {
        out += uri[i];
      }
    }
    return out;
  }

  // An image's decoding charged to the memory budget, from its header.
  TextureReservation reservation(const std::string& image_name) const {
    if (!memory_) return {};
    return [this, image_name](int w, int h, std::uint64_t bytes) {
      memory_->charge(bytes, "a " + std::to_string(w) + " x " + std::to_string(h) + " texture",
                      image_name);
    };
  }

  // Why tinygltf could not read an image's file, as ": reason", or "".
  std::string read_error(const tinygltf::Image& image) const {
    if (image.uri.empty()) return "";
    std::size_t at = warnings_.find("File read error : ");
    for (; at != std::string::npos; at = warnings_.find("File read error : ", at + 1)) {
      std::string line = warnings_.substr(at, warnings_.find('\n', at) - at);
      if (line.find(image.uri) != std::string::npos) return ": " + line;
    }
    return "";
  }

  // glTF 2.0, 5.26: a sampler's filters and wraps. A minification filter
  // without mip-maps gives the magnification filter's nearest or bilinear;
  // any mip-mapped one (or none: "auto") trilinear.
  Sampler sampler(int index, const std::string& where) const {
    Sampler out;
    if (index < 0) return out;
    if (index >= int(model_.samplers.size())) fail(where, "no such sampler");
    const tinygltf::Sampler& s = model_.samplers[std::size_t(index)];
    if (s.minFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ||
        s.minFilter == TINYGLTF_TEXTURE_FILTER_LINEAR)
      out.filter = s.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST ? TextureFilter::nearest
                                                                  : TextureFilter::bilinear;
    auto wrap = [](int mode) {
      return mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE     ? WrapMode::clamp
             : mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT ? WrapMode::mirror
                                                             : WrapMode::repeat;
    };
    out.wrap_u = wrap(s.wrapS);
    out.wrap_v = wrap(s.wrapT);
    return out;
  }

  // KHR_texture_transform: uv' = T(offset) R(rotation) S(scale) uv in glTF's
  // uv space (v down), conjugated by the flip v -> 1 - v into illum's.
  UvTransform uv_transform(const tinygltf::ExtensionMap& extensions, int& tex_coord) const {
    UvTransform out;
    auto it = extensions.find("KHR_texture_transform");
    if (it == extensions.end()) return out;
    const tinygltf::Value& e = it->second;
    auto number = [&](const tinygltf::Value& v, double fallback) {
      return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
    };
    auto pair = [&](const char* key, double fallback, double& x, double& y) {
      x = y = fallback;
      if (!e.Has(key) || !e.Get(key).IsArray() || e.Get(key).ArrayLen() != 2) return;
      x = number(e.Get(key).Get(0), fallback);
      y = number(e.Get(key).Get(1), fallback);
    };
    double ox, oy, sx, sy;
    pair("offset", 0, ox, oy);
    pair("scale", 1, sx, sy);
    double r = e.Has("rotation") ? number(e.Get("rotation"), 0) : 0;
    if (e.Has("texCoord") && e.Get("texCoord").IsInt())
      tex_coord = e.Get("texCoord").GetNumberAsInt();
    double c = std::cos(r), s = std::sin(r);
    // M = R S with R = [[c, s], [-s, c]] (the extension's matrix).
    double m00 = c * sx, m01 = s * sy, m10 = -s * sx, m11 = c * sy;
    out.a[0][0] = float(m00);
    out.a[0][1] = float(-m01);
    out.a[1][0] = float(-m10);
    out.a[1][1] = float(m11);
    out.b = {float(m01 + ox), float(1 - m11 - oy)};
    return out;
  }

  // A texture reference (TextureInfo, NormalTextureInfo) as a map, noting the
  // texture-coordinate set it reads. A map shading draws (`drawn`) on a
  // third set is refused; one it only carries (occlusion) is dropped there,
  // before its image is read: the mesh keeps two sets, and a map it does
  // not draw should not make a model that renders fail to load.
  template <class Info>
  TextureMap texture_map(const Info& info, bool srgb, const std::string& where, UvSlots& slots,
                         bool drawn = true) {
    TextureMap out;
    if (info.index < 0) return out;
    if (info.index >= int(model_.textures.size())) fail(where, "no such texture");
    int tex_coord = info.texCoord;
    out.transform = uv_transform(info.extensions, tex_coord);
    if (tex_coord < 0 || tex_coord > 31) fail(where + ".texCoord", "must be in [0, 31]");
    out.uv_set = slots.slot_for(tex_coord);
    if (out.uv_set < 0 && !drawn) return {};
    if (out.uv_set < 0)
      fail(where + ".texCoord", "a material's maps may read at most two texture-coordinate sets");
    const tinygltf::Texture& texture = model_.textures[std::size_t(info.index)];
    out.image = image(texture.source, srgb, where);
    out.sampler = sampler(texture.sampler, where + ".sampler");
    return out;
  }

  // pbrMetallicRoughness as the spec's Cook-Torrance (glTF 2.0, appendix B),
  // or KHR_materials_pbrSpecularGlossiness converted to it.
  Material material(int index) {
    const tinygltf::Material& m = model_.materials[std::size_t(index)];
    std::string where = "materials[" + std::to_string(index) + "]";
    const auto& pbr = m.pbrMetallicRoughness;
    Rgb base{1, 1, 1};
    if (pbr.baseColorFactor.size() >= 3)
      base = {float(pbr.baseColorFactor[0]), float(pbr.baseColorFactor[1]),
              float(pbr.baseColorFactor[2])};
    MaterialCoefficients c;
    c.metallic = std::clamp(float(pbr.metallicFactor), 0.0f, 1.0f);
    c.roughness = std::clamp(float(pbr.roughnessFactor), 0.0f, 1.0f);
    Material out;
    UvSlots uv_slots;
    out.texture = texture_map(pbr.baseColorTexture, true, where + ".baseColorTexture", uv_slots);
    out.metallic_roughness = texture_map(pbr.metallicRoughnessTexture, false,
                                         where + ".metallicRoughnessTexture", uv_slots);
    // The base colour's alpha: its factor's fourth component, its texture's alpha channel.
    double alpha = pbr.baseColorFactor.size() == 4 ? pbr.baseColorFactor[3] : 1.0;
    int alpha_texture = pbr.baseColorTexture.index;
    auto gloss = m.extensions.find("KHR_materials_pbrSpecularGlossiness");
    if (gloss != m.extensions.end()) {
      const std::string at = where + ".extensions.KHR_materials_pbrSpecularGlossiness";
      specular_glossiness(gloss->second, at, base, c, out, uv_slots);
      alpha = number_at(gloss->second, "diffuseFactor", 3, 1.0);
      auto diffuse = texture_info(gloss->second, "diffuseTexture");
      alpha_texture = diffuse ? diffuse->index : -1;
    }
    if (!is_finite(base) || base.x < 0 || base.y < 0 || base.z < 0)
      fail(where + ".baseColorFactor", "must be finite and >= 0");
    c.base_color = base;
    out.name = m.name.empty() ? where : m.name;
    out.brdf = CookTorrance::from(c);
    out.ka = base;  // spec: Cook-Torrance's ka defaults to base_color
    out.double_sided = m.doubleSided;
    out.normal_map = texture_map(m.normalTexture, false, where + ".normalTexture", uv_slots);
    read_alpha(m, where, alpha, alpha_texture, out);
    read_emission_and_occlusion(m, where, out, uv_slots);
    uv_slots_.push_back(uv_slots);
    return out;
  }

  // glTF 2.0, 3.9.5: alphaMode, alphaCutoff and the base colour's alpha
  // (`alpha`, and the alpha channel of texture `alpha_texture` read through
  // the colour map's coordinates) as the spec's alpha_mode, alpha_cutoff,
  // opacity and its map. An opaque material's alpha is ignored (3.9.5), so
  // its map is not decoded.
  void read_alpha(const tinygltf::Material& m, const std::string& where, double alpha,
                  int alpha_texture, Material& out) {
    if (m.alphaMode == "OPAQUE" || m.alphaMode.empty())
      out.alpha_mode = AlphaMode::opaque;
    else if (m.alphaMode == "MASK")
      out.alpha_mode = AlphaMode::mask;
    else if (m.alphaMode == "BLEND")
      out.alpha_mode = AlphaMode::blend;
    else
      fail(where + ".alphaMode", "must be \"OPAQUE\", \"MASK\" or \"BLEND\"");
    if (!(m.alphaCutoff >= 0) || !std::isfinite(m.alphaCutoff))
      fail(where + ".alphaCutoff", "must be finite and >= 0");
    out.alpha_cutoff = float(m.alphaCutoff);
    if (!std::isfinite(alpha)) fail(where + ".baseColorFactor", "alpha must be finite");
    out.opacity = std::clamp(float(alpha), 0.0f, 1.0f);
    if (out.alpha_mode == AlphaMode::opaque || alpha_texture < 0 || !out.texture) return;
    const tinygltf::Texture& texture = model_.textures[std::size_t(alpha_texture)];
    std::shared_ptr<const Texture> a = alpha_image(texture.source, where);
    if (!a) return;  // an image without alpha is opaque
    out.opacity_map = out.texture;
    out.opacity_map.image = a;
  }

  // emissiveFactor times KHR_materials_emissive_strength's emissiveStrength
  // (the extension's README: it multiplies the factor) as `emission`;
  // emissiveTexture (sRGB) and occlusionTexture (data; its strength, glTF
  // 2.0, 3.9.3) as emission_map and occlusion_map.
  void read_emission_and_occlusion(const tinygltf::Material& m, const std::string& where,
                                   Material& out, UvSlots& uv_slots) {
    Rgb emission{0, 0, 0};
    if (m.emissiveFactor.size() >= 3)
      emission = {float(m.emissiveFactor[0]), float(m.emissiveFactor[1]),
                  float(m.emissiveFactor[2])};
    float strength = 1;
    auto ext = m.extensions.find("KHR_materials_emissive_strength");
    if (ext != m.extensions.end() && ext->second.Has("emissiveStrength"))
      strength = float(ext->second.Get("emissiveStrength").GetNumberAsDouble());
    if (!std::isfinite(strength) || strength < 0)
      fail(where + ".extensions.KHR_materials_emissive_strength.emissiveStrength",
           "must be finite and >= 0");
    if (!is_finite(emission) || emission.x < 0 || emission.y < 0 || emission.z < 0)
      fail(where + ".emissiveFactor", "must be finite and >= 0");
    out.emission = emission * strength;
    out.emission_map = texture_map(m.emissiveTexture, true, where + ".emissiveTexture", uv_slots);
    // Read last, so that every map shading draws has its set first.
    out.occlusion_map =
        texture_map(m.occlusionTexture, false, where + ".occlusionTexture", uv_slots, false);
    if (!std::isfinite(m.occlusionTexture.strength))
      fail(where + ".occlusionTexture.strength", "must be finite");
    out.occlusion_strength = std::clamp(float(m.occlusionTexture.strength), 0.0f, 1.0f);
  }

  // Component `i` of the number array `key` of an extension, or `fallback`.
  static double number_at(const tinygltf::Value& e, const char* key, int i, double fallback) {
    if (!e.Has(key) || !e.Get(key).IsArray() || e.Get(key).ArrayLen() <= std::size_t(i))
      return fallback;
    const tinygltf::Value& v = e.Get(key).Get(i);
    return v.IsNumber() ? v.GetNumberAsDouble() : fallback;
  }

  // A texture reference inside an extension's object (which tinygltf leaves
  // as JSON), or none.
  static std::optional<tinygltf::TextureInfo> texture_info(const tinygltf::Value& e,
                                                           const char* key) {
    if (!e.Has(key) || !e.Get(key).Has("index")) return std::nullopt;
    tinygltf::TextureInfo info;
    const tinygltf::Value& t = e.Get(key);
    info.index = t.Get("index").GetNumberAsInt();
    if (t.Has("texCoord")) info.texCoord = t.Get("texCoord").GetNumberAsInt();
    return info;
  }

  // KHR_materials_pbrSpecularGlossiness as metallic-roughness (see
  // MetalRough::from_specular_glossiness). The diffuse texture is the colour
  // map; with a specularGlossinessTexture, both maps are converted texel by
  // texel (bake_specular_glossiness).
  void specular_glossiness(const tinygltf::Value& e, const std::string& where, Rgb& base,
                           MaterialCoefficients& c, Material& out, UvSlots& uv_slots) {
    auto colour = [&](const char* key) {
      return Rgb{float(number_at(e, key, 0, 1)), float(number_at(e, key, 1, 1)),
                 float(number_at(e, key, 2, 1))};
    };
    Rgb diffuse = colour("diffuseFactor");
    Rgb specular = colour("specularFactor");
    float glossiness =
        e.Has("glossinessFactor") ? float(e.Get("glossinessFactor").GetNumberAsDouble()) : 1.0f;
    if (!is_finite(diffuse) || !is_finite(specular) || !std::isfinite(glossiness))
      fail(where, "factors must be finite");
    out.metallic_roughness = {};
    out.texture = {};
    if (auto info = texture_info(e, "diffuseTexture"))
      out.texture = texture_map(*info, true, where + ".diffuseTexture", uv_slots);
    if (auto info = texture_info(e, "specularGlossinessTexture")) {
      bake_specular_glossiness(*info, where + ".specularGlossinessTexture",
                               {diffuse, specular, glossiness}, out, uv_slots);
      base = {1, 1, 1};  // the maps hold the values
      c.metallic = c.roughness = 1;
      return;
    }
    MetalRough mr = MetalRough::from_specular_glossiness(diffuse, specular, glossiness);
    base = mr.base;
    c.metallic = mr.metallic;
    c.roughness = mr.roughness;
  }

  // specularGlossinessTexture (RGB the specular colour, sRGB; A the
  // glossiness, linear: the extension's README) times its factors, and the
  // diffuse colour map times diffuseFactor sampled at each of its texel
  // centres, converted per texel into a base-colour map and a
  // metallic-roughness map (green roughness, blue metallic) on the
  // specular-glossiness texture's coordinates.
  void bake_specular_glossiness(const tinygltf::TextureInfo& info, const std::string& where,
                                const SpecularGlossiness& factors, Material& out,
                                UvSlots& uv_slots) {
    TextureMap sg = texture_map(info, true, where, uv_slots);
    const TextureMap& diffuse = out.texture;
    if (diffuse && (diffuse.uv_set != sg.uv_set || !(diffuse.transform == sg.transform)))
      fail(where, "must read the diffuseTexture's texture coordinates");
    std::shared_ptr<const Texture> gloss =
        alpha_image(model_.textures[std::size_t(info.index)].source, where);
    const int w = sg.image->width(), h = sg.image->height();
    std::vector<Rgb> base(std::size_t(w) * std::size_t(h)), mr(base.size());
    for (int j = 0; j < h; ++j)
      for (int i = 0; i < w; ++i) {
        // Texel (i, j), row j from the top, at illum's uv (v up the image).
        const Vec2 uv{(float(i) + 0.5f) / float(w), 1 - (float(j) + 0.5f) / float(h)};
        Rgb d = factors.diffuse;
        if (diffuse) d = d * diffuse.image->sample(uv, 0, diffuse.sampler);
        const Rgb s = factors.specular * sg.image->at(0, i, j);
        const float g = factors.glossiness * (gloss ? gloss->at(0, i, j).x : 1.0f);
        const MetalRough t = MetalRough::from_specular_glossiness(d, s, g);
        const std::size_t k = std::size_t(j) * std::size_t(w) + std::size_t(i);
        base[k] = t.base;
        mr[k] = {0, t.roughness, t.metallic};
      }
    out.texture = sg;
    out.texture.image = std::make_shared<const Texture>(w, h, std::move(base));
    out.metallic_roughness = sg;
    out.metallic_roughness.image = std::make_shared<const Texture>(w, h, std::move(mr));
  }

  // glTF 2.0, 3.10: every camera where its first node places it, looking
  // down the node's -z with +y up, for `--camera` to pick (spec, "Additions:
  // framing a model"). Its aspect ratio gives way to the image's; no zfar
  // (an infinite projection) leaves the far plane at 1e5 times the near.
  // What keeps a camera from use is kept as its `problem`, raised only if
  // it is picked: a model renders whatever its unused cameras hold.
  void camera(int index, const Mat4& world, const std::string& where, const std::string& node) {
    if (index >= int(model_.cameras.size())) fail(where, "no such camera");
    for (const ModelCamera& placed : out_.cameras)
      if (placed.index == index) return;
    const tinygltf::Camera& cam = model_.cameras[std::size_t(index)];
    ModelCamera out{index, cam.name, node, cam.type, where, std::nullopt, ""};
    const auto& p = cam.perspective;
    Transform t(world);
    Camera c;
    c.position = t.point({0, 0, 0});
    c.target = c.position + normalize(t.vector({0, 0, -1}));
    c.up = normalize(t.vector({0, 1, 0}));
    c.fov_y = float(p.yfov * 180 / kPi);
    c.near = float(p.znear);
    c.far = p.zfar > p.znear ? float(p.zfar) : c.near * 1e5f;
    if (cam.type != "perspective")
      out.problem = "is " + (cam.type.empty() ? std::string("of no type") : cam.type) +
                    "; illum renders perspective cameras only";
    else if (!(p.yfov > 0 && p.yfov < kPi) || !(p.znear > 0))
      out.problem = "a perspective camera needs yfov in (0, pi) and znear > 0";
    else if (!is_finite(c.target) || !is_finite(c.up) || dot(c.up, c.up) == 0)
      out.problem = "the camera's node transform is degenerate";
    else
      out.camera = c;
    out_.cameras.push_back(std::move(out));
  }

  // KHR_lights_punctual: a light at the node, shining down its -z. Intensity
  // scales the colour as the spec's I_light (candela for point and spot,
  // lux for directional, read as plain multipliers); point and spot lights
  // fall off with 1/d^2 and the range window; the spot's inner and outer
  // cone angles are its inner_cutoff and cutoff.
  void light(int index, const Mat4& world, const std::string& where) {
    if (index < 0 || index >= int(model_.lights.size())) fail(where, "no such light");
    const tinygltf::Light& l = model_.lights[std::size_t(index)];
    Rgb colour{1, 1, 1};
    if (l.color.size() >= 3) colour = {float(l.color[0]), float(l.color[1]), float(l.color[2])};
    Rgb radiance = colour * float(l.intensity);
    if (!is_finite(radiance) || radiance.x < 0 || radiance.y < 0 || radiance.z < 0)
      fail(where, "color and intensity must be finite and >= 0");
    Transform t(world);
    Vec3 position = t.point({0, 0, 0});
    Vec3 direction = normalize(t.vector({0, 0, -1}));
    if (!(dot(direction, direction) > 0)) fail(where, "the light's node transform is degenerate");
    Attenuation inverse_square{0, 0, 1, std::max(float(l.range), 0.0f)};
    Light out;
    if (l.type == "directional") {
      out.kind = DirectionalLight{-direction, radiance};
    } else if (l.type == "point") {
      out.kind = PointLight{position, radiance, inverse_square};
    } else if (l.type == "spot") {
      float outer = float(l.spot.outerConeAngle), inner = float(l.spot.innerConeAngle);
      if (!(outer > 0 && outer <= kPi / 2) || !(inner >= 0 && inner < outer))
        fail(where, "spot cones need 0 <= innerConeAngle < outerConeAngle <= pi/2");
      SpotLight spot;
      spot.position = position;
      spot.axis = direction;
      spot.radiance = radiance;
      spot.attenuation = inverse_square;
      spot.cos_cutoff = std::cos(outer);
      spot.cos_inner_cutoff = std::cos(inner);
      out.kind = spot;
    } else {
      fail(where, "unknown light type \"" + l.type + "\"");
    }
    out_.lights.push_back(out);
  }

  const tinygltf::Model& model_;
  std::string name_;
  std::size_t max_triangles_;
  std::string warnings_;
  MemoryLedger* memory_;
  int threads_;  // for decoding images; <= 0: one per core
  std::filesystem::path folder_;
  std::vector<std::optional<Load>> subtree_;  // per node, once counted
  LoadedModel out_;
  std::set<int> on_path_;
  std::vector<int> node_path_;       // the nodes from the root to the one visited
  std::vector<GltfPart> rig_parts_;  // one per part, when the file animates
  std::map<std::pair<int, bool>, std::shared_ptr<const Texture>> images_;
  std::map<int, std::shared_ptr<const Texture>> alphas_;  // nullptr: no alpha channel
  std::map<std::pair<int, bool>, Decoded> decoded_;       // by decode_images_in_parallel
  std::vector<UvSlots> uv_slots_;                         // per material
};

// tinygltf's own file callbacks open with fopen, which waits forever on a
// FIFO, and read without a bound: buffers and images come through
// read_regular_file instead.
bool file_exists(const std::string& path, void*) {
  // A name with a NUL byte "exists" so that reading it says what is wrong.
  return path.find('\0') != std::string::npos || path_exists(path);
}

// `files` is the load's FileAccess: a buffer or image outside --confine's
// folder is refused like any other file.
bool read_whole_file(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                     void* files) {
  try {
    std::string bytes = static_cast<const FileAccess*>(files)->read(path, "", kMaxModelFileBytes);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    *err = e.what();
    return false;
  }
}

// The JSON of a .glb: its first chunk, when the header and the chunk's
// declared length fit the file (else tinygltf says what is wrong).
std::string_view glb_json_chunk(const std::string& bytes) {
  if (bytes.size() < 20) return {};
  auto u32 = [&](std::size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return std::size_t(v);
  };
  std::size_t length = std::min(u32(12), bytes.size() - 20);
  return std::string_view(bytes).substr(20, length);
}

// When tinygltf refuses a file, refuses it first with a clearer message if
// check_version_and_extensions would: a glTF 1.0 file (a binary glTF of
// version 1, or an asset.version that is a number) or one requiring an
// extension illum does not read.
void explain_refusal(const std::string& bytes, bool binary, const std::string& name) {
  if (binary && bytes.size() >= 8) {
    uint32_t version;
    std::memcpy(&version, bytes.data() + 4, 4);
    if (version == 1) check_version_and_extensions("1.0", {}, name);
  }
  const nlohmann::json doc = nlohmann::json::parse(
      binary ? glb_json_chunk(bytes) : std::string_view(bytes), nullptr, false);
  if (!doc.is_object()) return;
  std::string version = "2.0";  // unknown: tinygltf's message stands
  auto asset = doc.find("asset");
  if (asset != doc.end() && asset->is_object() && asset->contains("version")) {
    const nlohmann::json& v = (*asset)["version"];
    version = v.is_string() ? v.get<std::string>() : v.dump();
  } else if (asset == doc.end() && doc.contains("accessors") && doc["accessors"].is_object()) {
    version = "1.0";  // glTF 1.0 keeps its accessors in an object, 2.0 in an array
  }
  std::vector<std::string> required;
  auto listed = doc.find("extensionsRequired");
  if (listed != doc.end() && listed->is_array())
    for (const nlohmann::json& e : *listed)
      if (e.is_string()) required.push_back(e.get<std::string>());
  check_version_and_extensions(version, required, name);
}

LoadedModel load(const std::filesystem::path& path, const std::string& name, bool binary,
                 const ModelLoadContext& context) {
  std::string bytes = context.files.read(path, name, kMaxModelFileBytes);
  // tinygltf's JSON parser recurses per level: check before it sees the text.
  check_json_nesting(binary ? glb_json_chunk(bytes) : std::string_view(bytes), name);
  if (bytes.size() > std::numeric_limits<unsigned int>::max())
    throw InputError(name, "", "larger than 4 GiB");
  if (bytes.empty()) throw InputError(name, "", "Empty file.");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded, nullptr);
  loader.SetFsCallbacks({file_exists, tinygltf::ExpandFilePath, read_whole_file,
                         tinygltf::WriteWholeFile, const_cast<FileAccess*>(&context.files)});
  tinygltf::Model model;
  std::string err, warn;
  const std::string base_dir = path.parent_path().string();
  bytes = prepared_for_tinygltf(std::move(bytes), binary);
  if (bytes.size() > std::numeric_limits<unsigned int>::max())
    throw InputError(name, "", "larger than 4 GiB");
  const auto length = static_cast<unsigned int>(bytes.size());
  bool ok = binary
                ? loader.LoadBinaryFromMemory(&model, &err, &warn,
                                              reinterpret_cast<const unsigned char*>(bytes.data()),
                                              length, base_dir)
                : loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), length, base_dir);
  if (!ok) {
    // tinygltf's JSON parse catches every std::exception into `err` (which
    // is then exactly its what()): memory running out there is not the
    // file's fault (exit 4, not 1). A message that merely contains the words
    // quotes the file (fuzz_gltf: a version "2.0std::bad_alloc").
    if (err == std::bad_alloc().what()) throw std::bad_alloc();
    explain_refusal(bytes, binary, name);
    std::string first = err.substr(0, err.find('\n'));
    while (!first.empty() && (first.back() == ' ' || first.back() == '\r')) first.pop_back();
    throw InputError(name, "", first.empty() ? "not a readable glTF file" : first);
  }
  // Nothing is decoded for a file that is refused anyway.
  check_version_and_extensions(model.asset.version, model.extensionsRequired, name);
  decode_compressed(model, name, context.memory);
  return GltfReader(model, name, context, warn, path.parent_path()).read();
}

}  // namespace

LoadedModel load_gltf(const std::filesystem::path& path, const std::string& name,
                      const ModelLoadContext& context) {
  return load(path, name, false, context);
}

LoadedModel load_glb(const std::filesystem::path& path, const std::string& name,
                     const ModelLoadContext& context) {
  return load(path, name, true, context);
}

}  // namespace illum
