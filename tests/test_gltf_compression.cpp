// Compressed glTF geometry (KHR_draco_mesh_compression through libdraco,
// EXT_meshopt_compression and KHR_mesh_quantization as gltfpack writes
// them): the decoded models match their uncompressed originals within the
// quantization, and corrupt compressed data is one line naming the file and
// the JSON path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "illum/error.h"
#include "scene/gltf_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;
using test::expect_near;

const fs::path kModels = ILLUM_REALWORLD_MODELS;
const fs::path kSeeds = ILLUM_GLTF_SEEDS;

LoadedModel load(const fs::path& path, const ModelLoadContext& context = {}) {
  return path.extension() == ".glb" ? load_glb(path, path.filename().string(), context)
                                    : load_gltf(path, path.filename().string(), context);
}

std::string load_error(const fs::path& path, const ModelLoadContext& context = {}) {
  try {
    load(path, context);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::size_t triangles(const LoadedModel& m) {
  std::size_t n = 0;
  for (const auto& part : m.parts) n += part.mesh.indices.size() / 3;
  return n;
}

// The triangles with three different corners: a degenerate one draws nothing.
std::size_t drawable_triangles(const LoadedModel& m) {
  std::size_t n = 0;
  for (const auto& part : m.parts) {
    const Mesh& mesh = part.mesh;
    for (std::size_t i = 0; i + 2 < mesh.indices.size(); i += 3) {
      const Vec3 a = mesh.positions[mesh.indices[i]], b = mesh.positions[mesh.indices[i + 1]],
                 c = mesh.positions[mesh.indices[i + 2]];
      auto same = [](Vec3 p, Vec3 q) { return p.x == q.x && p.y == q.y && p.z == q.z; };
      if (!same(a, b) && !same(b, c) && !same(a, c)) ++n;
    }
  }
  return n;
}

std::vector<Vec3> positions(const LoadedModel& m) {
  std::vector<Vec3> out;
  for (const auto& part : m.parts)
    out.insert(out.end(), part.mesh.positions.begin(), part.mesh.positions.end());
  return out;
}

struct Box {
  Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
  float extent() const { return std::max({hi.x - lo.x, hi.y - lo.y, hi.z - lo.z}); }
};

Box bounds(const std::vector<Vec3>& points) {
  Box b;
  for (Vec3 p : points) {
    b.lo = {std::min(b.lo.x, p.x), std::min(b.lo.y, p.y), std::min(b.lo.z, p.z)};
    b.hi = {std::max(b.hi.x, p.x), std::max(b.hi.y, p.y), std::max(b.hi.z, p.z)};
  }
  return b;
}

// The largest distance from a point of `a` to its nearest point of `b`.
float farthest_from(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  float worst = 0;
  for (Vec3 p : a) {
    float nearest = std::numeric_limits<float>::max();
    for (Vec3 q : b) nearest = std::min(nearest, dot(p - q, p - q));
    worst = std::max(worst, nearest);
  }
  return std::sqrt(worst);
}

std::string read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A copy of the .glb `from` at `to` with `what` replaced by `with` in its
// JSON chunk (the container's lengths made to fit).
void edit_glb(const fs::path& from, const fs::path& to, const std::string& what,
              const std::string& with) {
  std::string glb = read(from);
  uint32_t length;
  std::memcpy(&length, glb.data() + 12, 4);
  std::string json = glb.substr(20, length);
  const std::size_t at = json.find(what);
  ASSERT_NE(at, std::string::npos) << what << " is not in " << from;
  json.replace(at, what.size(), with);
  json.resize((json.size() + 3) / 4 * 4, ' ');
  std::string out = glb.substr(0, 20) + json + glb.substr(20 + length);
  const uint32_t total = uint32_t(out.size()), json_length = uint32_t(json.size());
  std::memcpy(out.data() + 8, &total, 4);
  std::memcpy(out.data() + 12, &json_length, 4);
  std::ofstream(to, std::ios::binary) << out;
}

// A copy of `from` at `to` with `count` bytes from `offset` set to `byte`.
void overwrite(const fs::path& from, const fs::path& to, std::size_t offset, std::size_t count,
               char byte) {
  std::string bytes = read(from);
  ASSERT_LE(offset + count, bytes.size());
  std::fill_n(bytes.begin() + long(offset), count, byte);
  std::ofstream(to, std::ios::binary) << bytes;
}

TEST(GltfCompression, TheDracoEngineMatchesItsBinaryVersion) {
  ILLUM_REQUIRE_FOLDER(kModels);
  const LoadedModel draco = load(kModels / "2CylinderEngine/glTF-Draco/2CylinderEngine.gltf");
  const LoadedModel plain = load(kModels / "2CylinderEngine/glTF-Binary/2CylinderEngine.glb");
  // The Draco encoder dropped the degenerate triangles (two corners the
  // same: 11160 of the binary's 121496 over the instances); every other one
  // is there.
  EXPECT_EQ(triangles(plain), 121496u);
  EXPECT_EQ(triangles(draco), drawable_triangles(plain));
  const Box d = bounds(positions(draco)), p = bounds(positions(plain));
  // Draco quantizes each primitive's positions to 2^q steps over its own
  // box (gltf-pipeline's default q is 14; the smallest this file's meshes
  // could use is 11): 2^-11 of the model's extent bounds the error.
  const float eps = p.extent() / 2048;
  expect_near(d.lo, p.lo, eps);
  expect_near(d.hi, p.hi, eps);
}

// gltfpack -cc: meshopt-compressed views (with the OCTAHEDRAL filter on
// normals), KHR_mesh_quantization's 14-bit integer positions dequantized by
// the node's scale and translation.
TEST(GltfCompression, AModelPackedByGltfpackKeepsItsTrianglesAndPositions) {
  ILLUM_REQUIRE_FOLDER(kModels);
  const fs::path original = kModels / "Duck/glTF-Binary/Duck.glb";
  const fs::path packed = test::output_dir() / "Duck-meshopt.glb";
  fs::remove(packed);
  auto run = test::run_command("gltfpack -i " + original.string() + " -o " + packed.string() +
                               " -cc 2>&1");
  ASSERT_EQ(run.status, 0) << run.out;
  ASSERT_NE(read(packed).find("\"extensionsRequired\":[\"KHR_mesh_quantization\","
                              "\"EXT_meshopt_compression\"]"),
            std::string::npos);
  const LoadedModel a = load(original), b = load(packed);
  EXPECT_EQ(triangles(b), triangles(a));
  const std::vector<Vec3> pa = positions(a), pb = positions(b);
  // 14 bits over the largest extent: each coordinate within half a step
  // of extent / (2^14 - 1), a point within sqrt(3) half steps.
  const float eps = bounds(pa).extent() / 16383 * 0.5f * std::sqrt(3.0f) * 1.01f;
  EXPECT_LE(farthest_from(pb, pa), eps);
  EXPECT_LE(farthest_from(pa, pb), eps);
  // And far from zero: the positions are the duck's, not a point.
  EXPECT_GT(bounds(pb).extent(), 0.5f * bounds(pa).extent());
}

// A skinned, animated model: its animation's views use the QUATERNION and
// EXPONENTIAL filters, which are decoded with the rest.
TEST(GltfCompression, EveryFilterOfAnAnimatedModelDecodes) {
  ILLUM_REQUIRE_FOLDER(kModels);
  const fs::path original = kModels / "CesiumMan/glTF-Binary/CesiumMan.glb";
  const fs::path packed = test::output_dir() / "CesiumMan-meshopt.glb";
  fs::remove(packed);
  auto run = test::run_command("gltfpack -i " + original.string() + " -o " + packed.string() +
                               " -cc 2>&1");
  ASSERT_EQ(run.status, 0) << run.out;
  const std::string glb = read(packed);
  for (const char* filter : {"OCTAHEDRAL", "QUATERNION", "EXPONENTIAL"})
    EXPECT_NE(glb.find(std::string("\"filter\":\"") + filter + "\""), std::string::npos) << filter;
  EXPECT_EQ(triangles(load(packed)), triangles(load(original)));
}

// The seeds of fuzz/seeds/gltf: a cube (24 vertices, 12 triangles, with
// normals, uvs and colours) by draco_transcoder and by gltfpack -cc.
TEST(GltfCompression, TheSeedCubesDecodeWithEveryAttribute) {
  for (const char* seed : {"cube-draco.glb", "cube-meshopt.glb"}) {
    SCOPED_TRACE(seed);
    const LoadedModel m = load(kSeeds / seed);
    ASSERT_EQ(m.parts.size(), 1u);
    const Mesh& mesh = m.parts[0].mesh;
    EXPECT_EQ(triangles(m), 12u);
    EXPECT_EQ(mesh.positions.size(), 24u);
    ASSERT_EQ(mesh.colors.size(), 24u);
    const Box b = bounds(mesh.positions);
    expect_near(b.lo, {-0.5f, -0.5f, -0.5f}, 1e-3f);
    expect_near(b.hi, {0.5f, 0.5f, 0.5f}, 1e-3f);
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
      // Each face's normal points out of it: along the position's largest axis.
      const Vec3 p = mesh.positions[i], n = mesh.normals[i];
      EXPECT_NEAR(dot(n, p), 0.5f, 0.02f) << i;
      // The cube's colours are (u, v, 0.5) with u, v in {0, 1}.
      EXPECT_NEAR(mesh.colors[i].z, 0.5f, 0.01f) << i;
    }
  }
}

TEST(GltfCompression, CorruptDracoDataIsOneLineNamingThePrimitive) {
  const fs::path seed = kSeeds / "cube-draco.glb";
  const std::string where =
      ": meshes[0].primitives[0].extensions.KHR_draco_mesh_compression: the Draco data does not "
      "decode: ";
  // Truncated: the view ends 156 bytes early.
  const fs::path truncated = test::output_dir() / "draco-truncated.glb";
  edit_glb(seed, truncated, "\"byteLength\":256}],\"buffers\"", "\"byteLength\":100}],\"buffers\"");
  std::string message = load_error(truncated);
  EXPECT_EQ(message.rfind("draco-truncated.glb" + where, 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos);
  // Overwritten: the "DRACO" magic and what follows it.
  const std::size_t bin = read(seed).find("DRACO");
  ASSERT_NE(bin, std::string::npos);
  const fs::path garbled = test::output_dir() / "draco-garbled.glb";
  overwrite(seed, garbled, bin, 64, '\x7f');
  message = load_error(garbled);
  EXPECT_EQ(message.rfind("draco-garbled.glb" + where, 0), 0u) << message;
}

TEST(GltfCompression, CorruptMeshoptDataIsOneLineNamingTheView) {
  const fs::path seed = kSeeds / "cube-meshopt.glb";
  // The positions' view, cut from 113 compressed bytes to 100.
  const fs::path truncated = test::output_dir() / "meshopt-truncated.glb";
  edit_glb(seed, truncated, "\"byteLength\":113", "\"byteLength\":100");
  EXPECT_EQ(load_error(truncated),
            "meshopt-truncated.glb: bufferViews[0].extensions.EXT_meshopt_compression: the "
            "compressed data is corrupt (meshoptimizer's decoder says -2)");
  // A mode the extension does not define, and a filter on indices.
  const fs::path mode = test::output_dir() / "meshopt-mode.glb";
  edit_glb(seed, mode, "\"mode\":\"ATTRIBUTES\"", "\"mode\":\"VERTICES\"");
  EXPECT_EQ(load_error(mode),
            "meshopt-mode.glb: bufferViews[0].extensions.EXT_meshopt_compression.mode: must be "
            "\"ATTRIBUTES\", \"TRIANGLES\" or \"INDICES\"");
  const fs::path filter = test::output_dir() / "meshopt-filter.glb";
  edit_glb(seed, filter, "\"mode\":\"TRIANGLES\"",
           "\"mode\":\"TRIANGLES\",\"filter\":\"OCTAHEDRAL\"");
  EXPECT_EQ(load_error(filter),
            "meshopt-filter.glb: bufferViews[3].extensions.EXT_meshopt_compression.filter: "
            "applies to ATTRIBUTES only");
}

// A declared count of a billion vertices from 113 compressed bytes cannot
// be, and is refused before anything is allocated for it; a plausible one
// is charged to the budget before it is allocated.
TEST(GltfCompression, DecodedSizesAreChargedBeforeTheyAreAllocated) {
  const fs::path huge = test::output_dir() / "meshopt-huge.glb";
  edit_glb(kSeeds / "cube-meshopt.glb", huge, "\"mode\":\"ATTRIBUTES\",\"count\":24",
           "\"mode\":\"ATTRIBUTES\",\"count\":1000000000");
  EXPECT_EQ(load_error(huge),
            "meshopt-huge.glb: bufferViews[0].extensions.EXT_meshopt_compression.count: "
            "1000000000 elements cannot come from 113 compressed bytes");
  MemoryLedger budget(100);
  ModelLoadContext context;
  context.memory = &budget;
  EXPECT_EQ(load_error(kSeeds / "cube-meshopt.glb", context),
            "cube-meshopt.glb: bufferViews[0].extensions.EXT_meshopt_compression: the decoded "
            "buffer view needs 192 bytes, over the memory budget of 100 bytes (see --max-memory)");
  MemoryLedger big(std::uint64_t(256) << 20);
  context.memory = &big;
  const fs::path draco = test::output_dir() / "draco-huge.glb";
  edit_glb(kSeeds / "cube-draco.glb", draco, "\"count\":24,\"max\"", "\"count\":999999999,\"max\"");
  const std::string draco_message = load_error(draco, context);
  EXPECT_EQ(draco_message.rfind("draco-huge.glb: meshes[0].primitives[0].extensions."
                                "KHR_draco_mesh_compression: the decoded Draco primitive needs ",
                                0),
            0u)
      << draco_message;
}

}  // namespace
}  // namespace illum
