// PLY and STL (scene/ply_reader.h, scene/stl_reader.h): every PLY and STL of
// Debian's assimp-testmodels loads or is refused with one message, the
// vertex properties arrive in either byte order, and the limits are charged
// from the header before the body is parsed.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/memory_budget.h"
#include "illum/error.h"
#include "illum/image.h"
#include "illum/scene_loader.h"
#include "scene/model_loader.h"
#include "scene/ply_stl_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = ILLUM_ASSIMP_MODELS;

#define REQUIRE_MODELS() ILLUM_REQUIRE_FOLDER(kModels)

fs::path write_file(const std::string& name, const std::string& bytes) {
  fs::path p = test::output_dir() / "ply_stl" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::size_t triangles_of(const LoadedModel& model) {
  std::size_t n = 0;
  for (const LoadedModel::Part& p : model.parts) n += p.mesh.triangle_count();
  return n;
}

template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// A unit quad (one 4-corner face) as a binary little-endian PLY.
std::string binary_quad_ply() {
  std::string ply =
      "ply\nformat binary_little_endian 1.0\ncomment a quad\nelement vertex 4\n"
      "property float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& c : corners)
    for (float v : c) put(ply, v);
  put(ply, std::uint8_t(4));
  for (int i : {0, 1, 2, 3}) put(ply, std::int32_t(i));
  return ply;
}

// A binary STL of one triangle whose 80-byte header begins "solid", as
// SolidWorks and others write them.
std::string binary_triangle_stl() {
  std::string stl = "solid but binary";
  stl.resize(80, ' ');
  put(stl, std::uint32_t(1));
  const float facet[12] = {0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0};  // stale zero normal, 3 corners
  for (float v : facet) put(stl, v);
  put(stl, std::uint16_t(0));
  return stl;
}

float coverage(const LinearImage& image) {
  int lit = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) {
      Rgb c = image.at(x, y);
      if (c.x + c.y + c.z > 3e-3f) ++lit;
    }
  return float(lit) / float(image.width * image.height);
}

TEST(PlyStl, ExtensionsAndMagicReachTheLoaders) {
  fs::path ply = write_file("Scan.PLY", binary_quad_ply());
  fs::path stl = write_file("part.STL", binary_triangle_stl());
  ASSERT_NE(find_model_format(ply), nullptr);
  ASSERT_NE(find_model_format(stl), nullptr);
  EXPECT_EQ(find_model_format(ply)->load, &load_ply);
  EXPECT_EQ(find_model_format(stl)->load, &load_stl);
  // A .ply that is not one reaches the PLY loader, which says so.
  fs::path fake = write_file("fake.ply", "{\"objects\": []}");
  EXPECT_EQ(error_of([&] { load_scene_or_model(fake); }),
            fake.string() + ": not a PLY file: it does not begin with a \"ply\" line");
  fs::path junk = write_file("junk.stl", "not a model at all");
  EXPECT_NE(error_of([&] { load_scene_or_model(junk); }).find("not an STL file"),
            std::string::npos);
}

TEST(PlyStl, UnsupportedFormatsAreRefusedByName) {
  for (const char* ext : {".fbx", ".dae", ".3ds", ".off", ".blend", ".xyz"}) {
    fs::path path = write_file(std::string("model") + ext, "solid\n");
    EXPECT_EQ(error_of([&] { load_scene_or_model(path); }),
              path.string() + ": unsupported format " + ext +
                  "; illum reads .json, .obj, .gltf, .glb, .ply, .stl");
  }
}

TEST(PlyStl, PlyNormalsColoursAndUvsArrive) {
  fs::path path = write_file(
      "attributes.ply",
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty float u\n"
      "property float v\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 2 255 0 128 0 0\n1 0 0 0 1 0 0 255 0 1 0\n0 1 0 1 0 0 0 0 255 0 1\n"
      "3 0 1 2\n");
  LoadedModel model = load_ply(path, "attributes.ply");
  ASSERT_EQ(model.parts.size(), 1u);
  const Mesh& mesh = model.parts[0].mesh;
  ASSERT_EQ(mesh.positions.size(), 3u);
  ASSERT_EQ(mesh.colors.size(), 3u);
  ASSERT_EQ(mesh.normals.size(), 3u);
  ASSERT_EQ(mesh.uvs.size(), 3u);
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2}));
  // The file's normals, made unit length; 8-bit colours decoded from sRGB.
  EXPECT_FLOAT_EQ(mesh.normals[0].z, 1.0f);
  EXPECT_FLOAT_EQ(mesh.normals[1].y, 1.0f);
  EXPECT_FLOAT_EQ(mesh.normals[2].x, 1.0f);
  EXPECT_NEAR(mesh.colors[0].x, 1.0f, 1e-6f);
  EXPECT_NEAR(mesh.colors[0].z, linear_from_srgb(128 / 255.0f), 1e-4f);
  EXPECT_NEAR(mesh.colors[1].y, 1.0f, 1e-6f);
  EXPECT_FLOAT_EQ(mesh.uvs[1].x, 1.0f);
  EXPECT_FLOAT_EQ(mesh.uvs[2].y, 1.0f);
}

TEST(PlyStl, BinaryPlyQuadIsFanTriangulatedWithAveragedNormals) {
  fs::path path = write_file("quad.ply", binary_quad_ply());
  LoadedModel model = load_ply(path, "quad.ply");
  ASSERT_EQ(model.parts.size(), 1u);
  const Mesh& mesh = model.parts[0].mesh;
  EXPECT_EQ(mesh.positions.size(), 4u);  // shared, as the file has them
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_TRUE(mesh.colors.empty());
  for (Vec3 n : mesh.normals) EXPECT_FLOAT_EQ(n.z, 1.0f);
}

TEST(PlyStl, ATruncatedBinaryPlyIsRefusedNamingTheFile) {
  std::string whole = binary_quad_ply();
  fs::path path = write_file("truncated.ply", whole.substr(0, whole.size() - 20));
  std::string message = error_of([&] { load_scene_or_model(path); });
  EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
}

// The quad of binary_quad_ply, big-endian, with an element before the
// vertices and properties the reader passes over: a list in the vertex
// element, a per-face double.
TEST(PlyStl, BigEndianPlyWithElementsAndPropertiesToSkip) {
  auto big = [](std::string& out, auto value) {
    char bytes[sizeof value];
    std::memcpy(bytes, &value, sizeof value);
    for (std::size_t i = sizeof value; i-- > 0;) out.push_back(bytes[i]);
  };
  std::string ply =
      "ply\nformat binary_big_endian 1.0\nelement camera 1\nproperty short lens\n"
      "element vertex 4\nproperty double x\nproperty float y\nproperty list uchar short "
      "extra\nproperty float z\nelement face 1\nproperty list uchar uint vertex_indices\n"
      "property double quality\nend_header\n";
  big(ply, std::int16_t(35));
  const float corners[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
  for (const auto& c : corners) {
    big(ply, double(c[0]));
    big(ply, c[1]);
    big(ply, std::uint8_t(2));
    big(ply, std::int16_t(7));
    big(ply, std::int16_t(-7));
    big(ply, c[2]);
  }
  big(ply, std::uint8_t(4));
  for (std::uint32_t i : {0u, 1u, 2u, 3u}) big(ply, i);
  big(ply, 0.5);
  LoadedModel model = load_ply(write_file("big.ply", ply), "big.ply");
  ASSERT_EQ(model.parts.size(), 1u);
  const Mesh& mesh = model.parts[0].mesh;
  ASSERT_EQ(mesh.positions.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(mesh.positions[std::size_t(i)].x, corners[i][0]);
    EXPECT_EQ(mesh.positions[std::size_t(i)].y, corners[i][1]);
  }
  EXPECT_EQ(mesh.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
}

// What the header or body gets wrong is said with its line (ASCII) or its
// element (binary), in one line naming the file.
TEST(PlyStl, MalformedPlyIsRefusedWithWhereAndWhy) {
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  struct Case {
    const char* file;
    std::string bytes;
    const char* says;
  };
  const Case cases[] = {
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\nend_header\n",
       "line 4: unknown property type \"flaot\""},
      {"format.ply", "ply\nformat binary 1.0\nend_header\n", "line 2: unknown format"},
      {"noformat.ply", "ply\nelement face 1\nend_header\n", "has no format line"},
      {"orphan.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
       "a property comes before any element"},
      {"word.ply", header + "0 0 0\n1 0 x\n0 1 0\n3 0 1 2\n", "line 11: \"x\" is not a number"},
      {"short.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "the file ends inside face 0"},
      {"index.ply", header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n",
       "line 13: vertex index 3 out of range"},
      {"nan.ply", header + "0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n",
       "vertex 1: coordinates must be finite"},
      // The first vertex element is the one read, however many follow.
      {"second.ply",
       "ply\nformat ascii 1.0\nelement vertex 0\nproperty float x\nelement vertex 3\n"
       "property float x\nproperty float y\nproperty float z\nelement face 1\n"
       "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
       "line 15: vertex index 0 out of range"},
      {"count.ply",
       "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
       "element face 1\nproperty list uchar int vertex_indices\nend_header\n",
       "declares 4000000000 vertex elements, more than the file's remaining 0 bytes"},
  };
  for (const Case& c : cases) {
    fs::path path = write_file(c.file, c.bytes);
    std::string message = error_of([&] { load_scene_or_model(path); });
    EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(c.says), std::string::npos) << c.file << ": " << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

// Found by fuzz/fuzz_ply.cpp in assimp 5.2, which looped on the first and
// leaked the mesh of the second: both are refused at once here. An element
// of no properties and 2^64 - 1 instances is not counted through either.
TEST(PlyStl, InputsThatHungOrLeakedInAssimpAreRefusedAtOnce) {
  const std::string cube =
      "ply\nformat ascii 1.0\nelement vertex 8\nproperty float32 x\nproperty floa\xcc\xcd y\n"
      "property float32 z\nelement face 6\nproperty list uint8 int32 vertex_index\nend_header\n"
      "0 0 0\n0 0 1\n0 1 1\n0 1 0\n1 0 0\n1 0 1\n1 1 1\n1 1 0\n4 0 1 2 3\n";
  std::string message = error_of([&] { load_scene_or_model(write_file("hang.ply", cube)); });
  EXPECT_NE(message.find("line 5: unknown property type \"floa\\xCC\\xCD\""), std::string::npos)
      << message;
  const std::string empty_element =
      "ply\nformat binary_little_endian 1.0\nelement nothing 18446744073709551615\n"
      "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string body;
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) put(body, v);
  put(body, std::uint8_t(3));
  for (int i : {0, 1, 2}) put(body, std::int32_t(i));
  LoadedModel model = load_ply(write_file("empty.ply", empty_element + body), "empty.ply");
  EXPECT_EQ(triangles_of(model), 1u);
}

TEST(PlyStl, TooManyTrianglesAreRefusedBeforeTheBodyIsRead) {
  // The header claims a million faces and the body holds none: a refusal
  // about the count shows the body was not parsed first.
  fs::path path =
      write_file("huge.ply",
                 "ply\nformat binary_little_endian 1.0\nelement vertex 3000000\nproperty float x\n"
                 "property float y\nproperty float z\nelement face 1000000\n"
                 "property list uchar int vertex_indices\nend_header\n");
  LoadLimits limits;
  limits.max_triangles = 1000;
  EXPECT_EQ(
      error_of([&] { load_scene_or_model(path, limits); }),
      path.string() + ": has 1000000 triangles, over the limit of 1000 (see --max-triangles)");
  LoadLimits memory;
  memory.max_memory = 1 << 20;
  EXPECT_NE(error_of([&] { load_scene_or_model(path, memory); }).find("--max-memory"),
            std::string::npos);
  // The same for a binary STL, from its count.
  ModelLoadContext context;
  context.max_triangles = 0;
  fs::path stl = write_file("one.stl", binary_triangle_stl());
  EXPECT_NE(error_of([&] { load_stl(stl, "one.stl", context); }).find("over the limit of 0"),
            std::string::npos);
}

TEST(PlyStl, StlFacetsAreFlatAndABinaryHeaderMayBeginSolid) {
  LoadedModel binary = load_stl(write_file("binary.stl", binary_triangle_stl()), "binary.stl");
  ASSERT_EQ(binary.parts.size(), 1u);
  const Mesh& mesh = binary.parts[0].mesh;
  ASSERT_EQ(mesh.positions.size(), 3u);
  // The stored normal is zero: the corners' winding gives +z.
  for (Vec3 n : mesh.normals) EXPECT_FLOAT_EQ(n.z, 1.0f);
  fs::path ascii = write_file("two.stl",
                              "solid two\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                              "   vertex 1 0 0\n   vertex 1 1 0\n  endloop\n endfacet\n"
                              " facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n"
                              "   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n endfacet\n"
                              "endsolid two\n");
  LoadedModel two = load_stl(ascii, "two.stl");
  ASSERT_EQ(two.parts.size(), 1u);
  EXPECT_EQ(two.parts[0].mesh.triangle_count(), 2u);
  EXPECT_EQ(two.parts[0].mesh.positions.size(), 6u);  // no vertex shared: flat
}

// Every PLY and STL of assimp-testmodels: loaded with its triangles, or
// refused with one line naming the file and why.
TEST(PlyStl, EveryAssimpTestModelLoadsOrSaysWhy) {
  REQUIRE_MODELS();
  struct Case {
    const char* file;
    std::size_t triangles;  // 0: refused
    const char* message;    // part of the refusal
  };
  const Case cases[] = {
      {"PLY/Wuson.ply", 3732, ""},
      {"PLY/cube.ply", 12, ""},
      {"PLY/cube_binary.ply", 12, ""},
      {"PLY/cube_uv.ply", 12, ""},
      {"PLY/float-color.ply", 1, ""},
      // Its header declares the face list under the vertex element, with no
      // face element: there are no faces (assimp's issue 623).
      {"PLY/issue623.ply", 0, "the file has no faces"},
      {"PLY/points.ply", 0, "the file has no faces"},  // a point cloud
      {"PLY/pond.0.ply", 0, "the file has no faces"},  // a point cloud, with NaNs
      {"STL/3DSMaxExport.STL", 2000, ""},
      {"STL/Spider_ascii.stl", 1368, ""},
      {"STL/Spider_binary.stl", 1368, ""},
      {"STL/Wuson.stl", 3732, ""},
      // An ASCII STL without an extension: told by its "solid".
      {"STL/formatDetection", 1, ""},
      {"STL/sphereWithHole.stl", 285, ""},
      {"STL/triangle.stl", 1, ""},
      {"STL/triangle_with_empty_solid.stl", 1, ""},
      {"STL/triangle_with_two_solids.stl", 2, ""},
  };
  std::size_t seen = 0;
  for (const char* folder : {"PLY", "STL"})
    for (const fs::directory_entry& e : fs::directory_iterator(kModels / folder))
      if (e.is_regular_file()) ++seen;
  EXPECT_EQ(seen, std::size(cases)) << "a file was added or removed: list it below";
  for (const Case& c : cases) {
    fs::path path = kModels / c.file;
    ASSERT_TRUE(fs::exists(path)) << path;
    if (c.triangles > 0) {
      LoadedModel model = find_model_format(path)->load(path, c.file, {});
      EXPECT_EQ(triangles_of(model), c.triangles) << c.file;
    } else {
      std::string message = error_of([&] { load_scene_or_model(path); });
      EXPECT_EQ(message.rfind(path.string() + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(c.message), std::string::npos) << c.file << ": " << message;
      EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    }
  }
}

TEST(PlyStl, CubesAndSpheresRenderWithPlausibleCoverage) {
  REQUIRE_MODELS();
  for (const char* file : {"PLY/cube.ply", "PLY/cube_binary.ply", "PLY/Wuson.ply",
                           "STL/sphereWithHole.stl", "STL/Spider_binary.stl", "STL/Wuson.stl"}) {
    Scene scene = load_scene_or_model(kModels / file);
    RenderOptions options;
    options.width = 160;
    options.height = 120;
    LinearImage image = test::render(scene, 2, options);
    std::string name = fs::path(file).filename().string();
    fs::create_directories(test::output_dir() / "ply_stl");
    write_png(test::output_dir() / "ply_stl" / (name + ".png"), encode(image, Encoding::srgb));
    // Framed, a model fills a good part of the image and not all of it.
    float covered = coverage(image);
    EXPECT_GT(covered, 0.02f) << file;
    EXPECT_LT(covered, 0.95f) << file;
  }
}

}  // namespace
}  // namespace illum
