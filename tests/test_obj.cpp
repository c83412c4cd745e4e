// OBJ and MTL loading, on Debian's assimp-testmodels and on small files
// written here for the cases they do not cover.
#include <gtest/gtest.h>

#include <fstream>

#include "illum/error.h"
#include "scene/obj_loader.h"
#include "test_support.h"

using namespace illum;
namespace fs = std::filesystem;

namespace {

fs::path model(const std::string& relative) {
  return fs::path(ILLUM_ASSIMP_MODELS) / relative;
}

std::size_t triangles(const LoadedModel& m) {
  std::size_t n = 0;
  for (const auto& p : m.parts) n += p.mesh.triangle_count();
  return n;
}

std::string load_error(const fs::path& path) {
  try {
    load_obj(path, path.filename().string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

fs::path write(const std::string& name, const std::string& text) {
  fs::path p = test::output_dir() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(Obj, BoxQuadsAreFanTriangulatedWithAveragedNormals) {
  LoadedModel m = load_obj(model("OBJ/box.obj"), "box.obj");
  ASSERT_EQ(m.parts.size(), 1u);
  EXPECT_EQ(m.parts[0].material, -1);  // "usemtl Default" without a library
  const Mesh& mesh = m.parts[0].mesh;
  EXPECT_EQ(mesh.triangle_count(), 12u);
  EXPECT_EQ(mesh.positions.size(), 8u);  // corners shared by position index
  // Every corner's normal is the average of its three faces: the diagonal.
  for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
    Vec3 expected = normalize(mesh.positions[i]);
    EXPECT_NEAR(dot(mesh.normals[i], expected), 1, 1e-5f) << i;
  }
  // Faces are counter-clockwise seen from outside.
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    Vec3 a = mesh.positions[mesh.indices[3 * t]], b = mesh.positions[mesh.indices[3 * t + 1]],
         c = mesh.positions[mesh.indices[3 * t + 2]];
    EXPECT_GT(dot(cross(b - a, c - a), (a + b + c) / 3.0f), 0) << t;
  }
}

TEST(Obj, MaterialsSplitTheMeshAndKeepTheirCoefficients) {
  LoadedModel m = load_obj(model("OBJ/cube_usemtl.obj"), "cube_usemtl.obj");
  ASSERT_EQ(m.materials.size(), 2u);
  ASSERT_EQ(m.parts.size(), 3u);  // mtl3 is not in the library: default material
  EXPECT_EQ(m.parts[0].material, -1);
  EXPECT_EQ(m.parts[0].mesh.triangle_count(), 2u);
  EXPECT_EQ(m.materials[size_t(m.parts[1].material)].name, "mtl");
  EXPECT_EQ(m.parts[1].mesh.triangle_count(), 6u);
  EXPECT_EQ(m.materials[size_t(m.parts[2].material)].name, "mtl2");
  EXPECT_EQ(m.parts[2].mesh.triangle_count(), 4u);
  const Material& mtl = m.materials[0];
  const auto& bp = std::get<BlinnPhong>(mtl.brdf);  // MTL's model is blinn-phong
  EXPECT_FLOAT_EQ(bp.shininess, 200);
  EXPECT_FLOAT_EQ(bp.ks.x, 0.05f);
  EXPECT_FLOAT_EQ(bp.kd.y, 1);
  EXPECT_FLOAT_EQ(mtl.ka.z, 1);
  // The file's normals are used as given: face 1 is "1//2 7//2 5//2", vn 2 = -z.
  const Mesh& first = m.parts[0].mesh;
  for (Vec3 n : first.normals) EXPECT_EQ(n, (Vec3{0, 0, -1}));
}

TEST(Obj, LargePolygonBecomesAFan) {
  LoadedModel m = load_obj(model("OBJ/concave_polygon.obj"), "concave_polygon.obj");
  EXPECT_EQ(triangles(m), 64u);  // one face of 66 corners
}

TEST(Obj, RealModelsLoad) {
  LoadedModel spider = load_obj(model("OBJ/spider.obj"), "spider.obj");
  EXPECT_EQ(triangles(spider), 1368u);  // all its faces are triangles
  EXPECT_GE(spider.materials.size(), 5u);
  bool textured = false;
  for (const Material& mat : spider.materials) textured |= !mat.texture.path.empty();
  EXPECT_TRUE(textured);  // map_Kd is kept for texturing
  for (const auto& part : spider.parts) EXPECT_EQ(part.mesh.uvs.size(), part.mesh.positions.size());
  LoadedModel wuson = load_obj(model("OBJ/WusonOBJ.obj"), "WusonOBJ.obj");
  EXPECT_EQ(triangles(wuson), 3732u);
  for (const auto& part : wuson.parts)
    for (Vec3 n : part.mesh.normals) ASSERT_NEAR(length(n), 1, 1e-4f);
}

TEST(Obj, MissingKaDefaultsToKdAndExplicitKaIsKept) {
  write("ka.mtl",
        "newmtl implicit\nKd 0.2 0.4 0.6\nNs 10\n\nnewmtl explicit\nKa 0 0 0\nKd 0.5 0.5 0.5\n");
  fs::path obj =
      write("ka.obj",
            "mtllib ka.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl implicit\nf 1 2 3\n"
            "usemtl explicit\nf 2 4 3\n");
  LoadedModel m = load_obj(obj, "ka.obj");
  ASSERT_EQ(m.materials.size(), 2u);
  EXPECT_FLOAT_EQ(m.materials[0].ka.y, 0.4f);
  EXPECT_FLOAT_EQ(m.materials[1].ka.x, 0);
}

TEST(Obj, BrokenFilesAreErrorsNamingTheFile) {
  EXPECT_EQ(load_error(model("invalid/empty.obj")), "empty.obj: the file has no faces");
  EXPECT_EQ(load_error(model("OBJ/point_cloud.obj")), "point_cloud.obj: the file has no faces");
  std::string malformed = load_error(model("invalid/malformed.obj"));
  EXPECT_EQ(malformed.rfind("malformed.obj: ", 0), 0u) << malformed;
  EXPECT_NE(malformed.find("line 28"), std::string::npos) << malformed;
  EXPECT_EQ(load_error(write("range.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n")),
            "range.obj: face 1: vertex index out of range");
  EXPECT_EQ(load_error(write("nan.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n")),
            "nan.obj: vertex 2: coordinates must be finite");
  EXPECT_EQ(load_error(test::output_dir() / "does-not-exist.obj"),
            "does-not-exist.obj: cannot open file");
}

TEST(Obj, SceneObjectUsesTheFileOrTheOverrideMaterial) {
  fs::path dir = fs::path(ILLUM_ASSIMP_MODELS) / "OBJ";
  Scene own = parse_scene(R"({"objects": [{"mesh": "cube_usemtl.obj"}]})", "s.json", dir);
  ASSERT_EQ(own.instances.size(), 3u);
  EXPECT_EQ(own.materials[own.instances[0].material].name, "(default)");
  EXPECT_EQ(own.materials[own.instances[1].material].name, "mtl");
  Scene over = parse_scene(R"({"materials": {"red": {"kd": [1, 0, 0]}},
                              "objects": [{"mesh": "cube_usemtl.obj", "material": "red"}]})",
                           "s.json", dir);
  for (const Instance& i : over.instances) EXPECT_EQ(over.materials[i.material].name, "red");
}

TEST(Obj, AMissingMaterialLibraryLoadsWithTheDefaultMaterialAndAWarning) {
  LoadedModel m = load_obj(model("OBJ/cube_mtllib_after_g.obj"), "cube_mtllib_after_g.obj");
  ASSERT_FALSE(m.parts.empty());
  for (const auto& part : m.parts) EXPECT_EQ(part.material, -1);  // the default material
  EXPECT_EQ(triangles(m), 12u);
  ASSERT_EQ(m.warnings.size(), 1u);
  EXPECT_EQ(m.warnings[0],
            "cube_mtllib_after_g.obj: material library 'cube_mtllib_after_g.mat' not found next "
            "to the OBJ; drawn with the default material");
}

TEST(Obj, DissolveTransparencyAndEmissionArriveInTheMaterials) {
  write("alpha.mtl",
        "newmtl solid\nKd 1 0 0\n"
        "newmtl quarter\nKd 1 1 1\nd 0.25\n"
        "newmtl tr\nTr 0.75\n"
        "newmtl mapped\nmap_d alpha.png\nKe 0.5 0.25 1\nmap_Ke glow.png\n");
  fs::path obj = write("alpha.obj",
                       "mtllib alpha.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                       "usemtl solid\nf 1 2 3\nusemtl quarter\nf 1 2 3\n"
                       "usemtl tr\nf 1 2 3\nusemtl mapped\nf 1 2 3\n");
  LoadedModel m = load_obj(obj, "alpha.obj");
  ASSERT_EQ(m.materials.size(), 4u);
  EXPECT_EQ(m.materials[0].alpha_mode, AlphaMode::opaque);
  EXPECT_FLOAT_EQ(m.materials[0].opacity, 1);
  EXPECT_EQ(m.materials[1].alpha_mode, AlphaMode::blend);
  EXPECT_FLOAT_EQ(m.materials[1].opacity, 0.25f);
  EXPECT_FLOAT_EQ(m.materials[2].opacity, 0.25f);  // Tr = 1 - d
  EXPECT_EQ(m.materials[3].alpha_mode, AlphaMode::blend);
  EXPECT_EQ(fs::path(m.materials[3].opacity_map.path), obj.parent_path() / "alpha.png");
  EXPECT_EQ(fs::path(m.materials[3].emission_map.path), obj.parent_path() / "glow.png");
  EXPECT_FLOAT_EQ(m.materials[3].emission.z, 1);
  EXPECT_TRUE(m.warnings.empty());
}
