// KHR_draco_mesh_compression through libdraco (Debian libdraco-dev) and
// EXT_meshopt_compression through meshoptimizer's decoders (Debian
// libmeshoptimizer-dev): see gltf_compression.h.
#include "scene/gltf_compression.h"

#include <draco/compression/decode.h>
#include <meshoptimizer.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <nlohmann/json.hpp>

#include "illum/error.h"

namespace illum {

namespace {

constexpr const char* kMeshopt = "EXT_meshopt_compression";
constexpr const char* kDraco = "KHR_draco_mesh_compression";
// Where prepared_for_tinygltf keeps a Draco primitive's indices.
constexpr const char* kDracoIndices = "illum_indices";

// Four zero bytes: tinygltf refuses an empty data URI.
constexpr const char* kPlaceholderUri = "data:application/octet-stream;base64,AAAAAA==";

[[noreturn]] void fail(const std::string& name, const std::string& where,
                       const std::string& message) {
  throw InputError(name, where, message);
}

// A JSON field that must hold a whole number >= 0 (absent: `fallback`, or
// refused when `fallback` is negative).
std::size_t whole(const tinygltf::Value& e, const char* key, long long fallback,
                  const std::string& name, const std::string& where) {
  if (!e.Has(key)) {
    if (fallback < 0) fail(name, where + "." + key, "is missing");
    return std::size_t(fallback);
  }
  const tinygltf::Value& v = e.Get(key);
  const double d = v.IsNumber() ? v.GetNumberAsDouble() : -1;
  // 2^53: beyond it a double no longer holds every whole number.
  if (!(d >= 0 && d <= 9007199254740992.0) || d != std::floor(d))
    fail(name, where + "." + key, "must be a whole number >= 0");
  return std::size_t(d);
}

std::string text(const tinygltf::Value& e, const char* key, const char* fallback,
                 const std::string& name, const std::string& where) {
  if (!e.Has(key)) {
    if (!fallback) fail(name, where + "." + key, "is missing");
    return fallback;
  }
  if (!e.Get(key).IsString()) fail(name, where + "." + key, "must be a string");
  return e.Get(key).Get<std::string>();
}

// The declared bytes charged before they are allocated; without a budget,
// nothing is charged.
void charge(MemoryLedger* memory, std::uint64_t bytes, const std::string& what,
            const std::string& name, const std::string& where) {
  if (memory) memory->charge(bytes, what, name, where);
}

// `length` bytes at `offset` of buffer `buffer`, checked to lie in it.
const unsigned char* bytes_in(const tinygltf::Model& model, std::size_t buffer, std::size_t offset,
                              std::size_t length, const std::string& name,
                              const std::string& where) {
  if (buffer >= model.buffers.size()) fail(name, where, "no such buffer");
  const std::vector<unsigned char>& data = model.buffers[buffer].data;
  if (offset > data.size() || length > data.size() - offset)
    fail(name, where, "reaches past the end of its buffer");
  return data.data() + offset;
}

// EXT_meshopt_compression's bufferView object.
struct MeshoptView {
  std::size_t buffer, offset, length, stride, count;
  std::string mode, filter;
};

// The extension's constraints on mode, byteStride, count and filter (its
// README, "Compressing buffer views"), which meshoptimizer's decoders
// assert rather than check.
MeshoptView meshopt_view(const tinygltf::Value& e, const std::string& name,
                         const std::string& where) {
  if (!e.IsObject()) fail(name, where, "must be an object");
  MeshoptView v{whole(e, "buffer", -1, name, where),     whole(e, "byteOffset", 0, name, where),
                whole(e, "byteLength", -1, name, where), whole(e, "byteStride", -1, name, where),
                whole(e, "count", -1, name, where),      text(e, "mode", nullptr, name, where),
                text(e, "filter", "NONE", name, where)};
  if (v.mode == "ATTRIBUTES") {
    if (v.stride == 0 || v.stride % 4 != 0 || v.stride > 256)
      fail(name, where + ".byteStride", "must be a multiple of 4 up to 256 for ATTRIBUTES");
  } else if (v.mode == "TRIANGLES" || v.mode == "INDICES") {
    if (v.stride != 2 && v.stride != 4)
      fail(name, where + ".byteStride", "must be 2 or 4 for " + v.mode);
    if (v.mode == "TRIANGLES" && v.count % 3 != 0)
      fail(name, where + ".count", "must be a multiple of 3 for TRIANGLES");
  } else {
    fail(name, where + ".mode", "must be \"ATTRIBUTES\", \"TRIANGLES\" or \"INDICES\"");
  }
  const bool known = v.filter == "NONE" || v.filter == "OCTAHEDRAL" || v.filter == "QUATERNION" ||
                     v.filter == "EXPONENTIAL";
  if (!known)
    fail(name, where + ".filter",
         "must be \"NONE\", \"OCTAHEDRAL\", \"QUATERNION\" or \"EXPONENTIAL\"");
  if (v.filter != "NONE" && v.mode != "ATTRIBUTES")
    fail(name, where + ".filter", "applies to ATTRIBUTES only");
  if ((v.filter == "OCTAHEDRAL" && v.stride != 4 && v.stride != 8) ||
      (v.filter == "QUATERNION" && v.stride != 8))
    fail(name, where + ".byteStride", "does not suit the " + v.filter + " filter");
  if (v.count > std::numeric_limits<std::size_t>::max() / v.stride)
    fail(name, where + ".count", "times byteStride is too large");
  // No more than the compressed bytes can hold, before anything is
  // allocated: meshoptimizer's index codecs spend a byte per triangle (or
  // index) at least, its vertex codec two header bits per 16 bytes, 1:64
  // (taken as 1:128 to spare any file the format allows).
  const std::size_t most = v.mode == "ATTRIBUTES"  ? v.length / v.stride * 128 + 128
                           : v.mode == "TRIANGLES" ? v.length * 3
                                                   : v.length;
  if (v.count > most)
    fail(name, where + ".count",
         std::to_string(v.count) + " elements cannot come from " + std::to_string(v.length) +
             " compressed bytes");
  return v;
}

// One compressed view decoded into a buffer of its own, which the view
// then names (at offset 0, its byteLength and byteStride as declared).
void decode_meshopt_view(tinygltf::Model& model, std::size_t index, const std::string& name,
                         MemoryLedger* memory) {
  tinygltf::BufferView& view = model.bufferViews[index];
  auto ext = view.extensions.find(kMeshopt);
  if (ext == view.extensions.end()) return;
  const std::string where = "bufferViews[" + std::to_string(index) + "].extensions." + kMeshopt;
  const MeshoptView v = meshopt_view(ext->second, name, where);
  const unsigned char* source = bytes_in(model, v.buffer, v.offset, v.length, name, where);
  const std::size_t size = v.count * v.stride;
  charge(memory, size, "the decoded buffer view", name, where);
  tinygltf::Buffer decoded;
  decoded.data.resize(size);
  if (v.count > 0) {
    unsigned char* out = decoded.data.data();
    const int rc = v.mode == "ATTRIBUTES"
                       ? meshopt_decodeVertexBuffer(out, v.count, v.stride, source, v.length)
                   : v.mode == "TRIANGLES"
                       ? meshopt_decodeIndexBuffer(out, v.count, v.stride, source, v.length)
                       : meshopt_decodeIndexSequence(out, v.count, v.stride, source, v.length);
    if (rc != 0)
      fail(name, where,
           "the compressed data is corrupt (meshoptimizer's decoder says " + std::to_string(rc) +
               ")");
    if (v.filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out, v.count, v.stride);
    if (v.filter == "QUATERNION") meshopt_decodeFilterQuat(out, v.count, v.stride);
    if (v.filter == "EXPONENTIAL") meshopt_decodeFilterExp(out, v.count, v.stride);
  }
  model.buffers.push_back(std::move(decoded));
  view.buffer = int(model.buffers.size() - 1);
  view.byteOffset = 0;
  view.extensions.erase(ext);
}

// The largest value of a Draco integer type, for normalizing it; 0 for a
// type that is not a normalizable integer.
float integer_max(draco::DataType type) {
  switch (type) {
    case draco::DT_INT8:
      return 127;
    case draco::DT_UINT8:
      return 255;
    case draco::DT_INT16:
      return 32767;
    case draco::DT_UINT16:
      return 65535;
    default:
      return 0;
  }
}

// A new buffer holding `size` bytes from `bytes`, and a view of all of it.
int add_buffer_view(tinygltf::Model& model, const void* bytes, std::size_t size) {
  tinygltf::Buffer buffer;
  buffer.data.resize(size);
  if (size > 0) std::memcpy(buffer.data.data(), bytes, size);
  tinygltf::BufferView view;
  view.buffer = int(model.buffers.size());
  view.byteLength = size;
  model.buffers.push_back(std::move(buffer));
  model.bufferViews.push_back(view);
  return int(model.bufferViews.size() - 1);
}

// A new float accessor (and its view and buffer) with `original`'s type
// and bounds, holding `values`.
int add_float_accessor(tinygltf::Model& model, const tinygltf::Accessor& original,
                       const std::vector<float>& values, std::size_t count) {
  tinygltf::Accessor a = original;
  a.bufferView = add_buffer_view(model, values.data(), values.size() * sizeof(float));
  a.byteOffset = 0;
  a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  a.normalized = false;
  a.count = count;
  a.sparse = {};
  model.accessors.push_back(std::move(a));
  return int(model.accessors.size() - 1);
}

int add_index_accessor(tinygltf::Model& model, const std::vector<uint32_t>& indices) {
  tinygltf::Accessor a;
  a.bufferView = add_buffer_view(model, indices.data(), indices.size() * sizeof(uint32_t));
  a.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  a.type = TINYGLTF_TYPE_SCALAR;
  a.count = indices.size();
  model.accessors.push_back(std::move(a));
  return int(model.accessors.size() - 1);
}

// The attribute with Draco id `id` as floats, `components` per point, in
// the accessor `accessor`'s place. An integer attribute that the glTF
// accessor calls normalized is normalized here if Draco did not mark it so.
int draco_attribute(tinygltf::Model& model, const draco::Mesh& mesh, int id, int accessor,
                    const std::string& name, const std::string& where) {
  const draco::PointAttribute* att = mesh.GetAttributeByUniqueId(uint32_t(id));
  if (!att) fail(name, where, "names no attribute of the Draco data");
  if (accessor < 0 || accessor >= int(model.accessors.size()))
    fail(name, where, "the primitive's accessor does not exist");
  const tinygltf::Accessor original = model.accessors[std::size_t(accessor)];
  const int components = tinygltf::GetNumComponentsInType(uint32_t(original.type));
  if (components < 1 || components > 4) fail(name, where, "the accessor's type is not a vector");
  const std::size_t points = mesh.num_points();
  if (!att->is_mapping_identity() && att->indices_map_size() < points)
    fail(name, where, "the Draco attribute does not cover every point");
  std::vector<float> values(points * std::size_t(components), 0.0f);
  const float scale =
      original.normalized && !att->normalized() ? integer_max(att->data_type()) : 0.0f;
  for (std::size_t i = 0; i < points; ++i) {
    const draco::AttributeValueIndex v = att->mapped_index(draco::PointIndex(uint32_t(i)));
    float* out = &values[i * std::size_t(components)];
    if (v.value() >= att->size() || !att->ConvertValue<float>(v, int8_t(components), out))
      fail(name, where, "the Draco attribute's values do not convert");
    for (int c = 0; c < components; ++c) {
      if (scale > 0) out[c] = std::max(out[c] / scale, -1.0f);
      if (!std::isfinite(out[c])) fail(name, where, "a decoded value is not finite");
    }
  }
  return add_float_accessor(model, original, values, points);
}

// The declared sizes of a Draco primitive's attributes and indices, checked
// and charged before libdraco decodes it: the accessors' counts, which the
// decoded mesh must then match.
struct DracoSizes {
  std::size_t points = 0, indices = 0;
};

DracoSizes draco_sizes(const tinygltf::Model& model, const tinygltf::Primitive& prim,
                       const std::string& name, const std::string& where, MemoryLedger* memory) {
  auto count = [&](int accessor) -> std::size_t {
    if (accessor < 0 || accessor >= int(model.accessors.size()))
      fail(name, where, "the primitive's accessor does not exist");
    return model.accessors[std::size_t(accessor)].count;
  };
  auto position = prim.attributes.find("POSITION");
  if (position == prim.attributes.end()) fail(name, where, "the primitive has no POSITION");
  DracoSizes s;
  s.points = count(position->second);
  s.indices = prim.indices >= 0 ? count(prim.indices) : 0;
  // At most four floats per attribute (a VEC4).
  const std::uint64_t per_point = 4 * sizeof(float) * prim.attributes.size();
  const std::uint64_t bytes = saturating_product(s.points, per_point);
  const std::uint64_t index_bytes = saturating_product(s.indices, sizeof(uint32_t));
  charge(memory, bytes > kNoMemoryLimit - index_bytes ? kNoMemoryLimit : bytes + index_bytes,
         "the decoded Draco primitive", name, where);
  return s;
}

// One Draco primitive decoded: its attributes and indices replaced by
// accessors of the decoded values.
void decode_draco_primitive(tinygltf::Model& model, std::size_t m, std::size_t p,
                            const std::string& name, MemoryLedger* memory) {
  auto ext = model.meshes[m].primitives[p].extensions.find(kDraco);
  if (ext == model.meshes[m].primitives[p].extensions.end()) return;
  const std::string where = "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) +
                            "].extensions." + kDraco;
  const tinygltf::Value e = ext->second;
  if (!e.IsObject() || !e.Has("attributes") || !e.Get("attributes").IsObject())
    fail(name, where, "must be an object with \"bufferView\" and \"attributes\"");
  if (e.Has(kDracoIndices))
    model.meshes[m].primitives[p].indices = int(std::min<std::size_t>(
        whole(e, kDracoIndices, -1, name, where), std::size_t(std::numeric_limits<int>::max())));
  const std::size_t view_index = whole(e, "bufferView", -1, name, where);
  if (view_index >= model.bufferViews.size()) fail(name, where + ".bufferView", "no such view");
  const tinygltf::BufferView& view = model.bufferViews[view_index];
  if (view.buffer < 0) fail(name, where + ".bufferView", "no such buffer");
  const unsigned char* bytes =
      bytes_in(model, std::size_t(view.buffer), view.byteOffset, view.byteLength, name, where);
  const DracoSizes sizes = draco_sizes(model, model.meshes[m].primitives[p], name, where, memory);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes), view.byteLength);
  draco::Decoder decoder;
  auto decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok())
    fail(name, where, "the Draco data does not decode: " + decoded.status().error_msg_string());
  const std::unique_ptr<draco::Mesh> mesh = std::move(decoded).value();
  // The decoded mesh may have more points than the accessors declare (the
  // Khronos 2CylinderEngine's first primitive: 2019 for 2012), as other
  // loaders take it: the excess is charged before it is copied.
  const std::size_t faces = mesh->num_faces();
  const std::uint64_t extra_points =
                          mesh->num_points() > sizes.points ? mesh->num_points() - sizes.points : 0,
                      extra_indices = faces * 3 > sizes.indices ? faces * 3 - sizes.indices : 0;
  if (extra_points + extra_indices > 0)
    charge(memory,
           extra_points * 4 * sizeof(float) * model.meshes[m].primitives[p].attributes.size() +
               extra_indices * sizeof(uint32_t),
           "the decoded Draco primitive's points beyond its accessors' count", name, where);
  tinygltf::Primitive& prim = model.meshes[m].primitives[p];
  for (const auto& [attribute, id] : e.Get("attributes").Get<tinygltf::Value::Object>()) {
    auto a = prim.attributes.find(attribute);
    if (a == prim.attributes.end()) continue;  // the extension's README: ignored
    if (!id.IsInt() || id.GetNumberAsInt() < 0)
      fail(name, where + ".attributes." + attribute, "must be a Draco attribute id");
    a->second = draco_attribute(model, *mesh, id.GetNumberAsInt(), a->second, name,
                                where + ".attributes." + attribute);
  }
  std::vector<uint32_t> indices(faces * 3);
  for (std::size_t f = 0; f < faces; ++f) {
    const draco::Mesh::Face& face = mesh->face(draco::FaceIndex(uint32_t(f)));
    for (int k = 0; k < 3; ++k) indices[3 * f + std::size_t(k)] = face[k].value();
  }
  prim.indices = add_index_accessor(model, indices);
  prim.extensions.erase(kDraco);
}

}  // namespace

namespace {

// Each fallback buffer without data given kPlaceholderUri; true if any was.
bool add_placeholders(nlohmann::json& doc) {
  bool changed = false;
  if (!doc.contains("buffers") || !doc["buffers"].is_array()) return false;
  for (nlohmann::json& b : doc["buffers"]) {
    if (!b.is_object() || b.contains("uri")) continue;
    auto ext = b.find("extensions");
    if (ext == b.end() || !ext->is_object() || !ext->contains(kMeshopt)) continue;
    const nlohmann::json& e = (*ext)[kMeshopt];
    if (!e.is_object() || e.value("fallback", nlohmann::json(false)) != true) continue;
    b["uri"] = kPlaceholderUri;
    b["byteLength"] = 4;
    changed = true;
  }
  return changed;
}

// Each Draco primitive's "indices" moved into its extension object (as
// kDracoIndices), whence decode_draco_primitive takes it back; true if any
// was.
bool stash_draco_indices(nlohmann::json& doc) {
  bool changed = false;
  if (!doc.contains("meshes") || !doc["meshes"].is_array()) return false;
  for (nlohmann::json& mesh : doc["meshes"]) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
      continue;
    for (nlohmann::json& prim : mesh["primitives"]) {
      if (!prim.is_object() || !prim.contains("indices") || !prim.contains("extensions")) continue;
      nlohmann::json& ext = prim["extensions"];
      if (!ext.is_object() || !ext.contains(kDraco) || !ext[kDraco].is_object()) continue;
      ext[kDraco][kDracoIndices] = prim["indices"];
      prim.erase("indices");
      changed = true;
    }
  }
  return changed;
}

}  // namespace

std::string prepared_for_tinygltf(std::string bytes, bool binary) {
  if (bytes.find(kMeshopt) == std::string::npos && bytes.find(kDraco) == std::string::npos)
    return bytes;
  auto u32 = [&](std::size_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return std::size_t(v);
  };
  std::string_view json_text = bytes;
  std::size_t json_end = bytes.size();
  if (binary) {
    // glTF 2.0, 4.4: a 12-byte header, then the JSON chunk's length and type.
    if (bytes.size() < 20 || u32(16) != 0x4E4F534A || u32(12) > bytes.size() - 20) return bytes;
    json_text = std::string_view(bytes).substr(20, u32(12));
    json_end = 20 + u32(12);
  }
  nlohmann::json doc = nlohmann::json::parse(json_text, nullptr, false);
  if (!doc.is_object()) return bytes;
  const bool placeholders = add_placeholders(doc);
  if (!stash_draco_indices(doc) && !placeholders) return bytes;
  std::string json = doc.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (!binary) return json;
  json.resize((json.size() + 3) / 4 * 4, ' ');  // chunks are 4-byte aligned (4.4.3.1)
  const std::size_t total = 20 + json.size() + (bytes.size() - json_end);
  if (total > std::numeric_limits<uint32_t>::max()) return bytes;
  std::string out = bytes.substr(0, 20);
  const uint32_t words[] = {uint32_t(total), uint32_t(json.size())};
  std::memcpy(out.data() + 8, &words[0], 4);
  std::memcpy(out.data() + 12, &words[1], 4);
  out += json;
  out.append(bytes, json_end, std::string::npos);
  return out;
}

void decode_compressed(tinygltf::Model& model, const std::string& name, MemoryLedger* memory) {
  // Views first: a Draco primitive's data could lie in a compressed view.
  for (std::size_t v = 0; v < model.bufferViews.size(); ++v)
    decode_meshopt_view(model, v, name, memory);
  for (std::size_t m = 0; m < model.meshes.size(); ++m)
    for (std::size_t p = 0; p < model.meshes[m].primitives.size(); ++p)
      decode_draco_primitive(model, m, p, name, memory);
}

}  // namespace illum
