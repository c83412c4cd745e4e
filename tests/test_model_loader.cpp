// The model-format registry: which loader a file reaches, by its extension
// in any case and by the magic bytes a format declares.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "core/file_names.h"
#include "illum/error.h"
#include "illum/scene_loader.h"
#include "scene/gltf_loader.h"
#include "scene/model_loader.h"
#include "scene/obj_loader.h"
#include "scene/ply_stl_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

fs::path write_file(const std::string& name, const std::string& bytes) {
  fs::path p = test::output_dir() / "model_loader" / name;
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

TEST(ModelLoader, LowerCaseExtension) {
  EXPECT_EQ(lower_case_extension("models/Box.OBJ"), ".obj");
  EXPECT_EQ(lower_case_extension("a.b/Scene.Json"), ".json");
  EXPECT_EQ(lower_case_extension("folder.d/README"), "");
  EXPECT_EQ(lower_case_extension(".hidden"), "");
}

TEST(ModelLoader, EachExtensionReachesItsLoader) {
  fs::path obj = write_file("Box.OBJ", "v 0 0 0\n");
  fs::path gltf = write_file("box.gltf", "{}");
  fs::path glb = write_file("box.GLB", "glTF\x02");
  ASSERT_NE(find_model_format(obj), nullptr);
  ASSERT_NE(find_model_format(gltf), nullptr);
  ASSERT_NE(find_model_format(glb), nullptr);
  EXPECT_EQ(find_model_format(obj)->load, &load_obj);
  EXPECT_EQ(find_model_format(gltf)->load, &load_gltf);
  EXPECT_EQ(find_model_format(glb)->load, &load_glb);
  EXPECT_EQ(find_model_format(write_file("box.fbx", "")), nullptr);
  EXPECT_TRUE(is_model_file("x/Y.GlTf"));
  EXPECT_FALSE(is_model_file("x/y.mtl"));
  EXPECT_EQ(model_extension_list(), ".obj, .gltf, .glb, .ply, .stl");
}

// Without an extension, a regular file's first bytes decide; what no
// format takes is a scene, as a pipe always is (model_loader.h).
TEST(ModelLoader, AFileWithoutAnExtensionIsToldByItsFirstBytes) {
  std::string binary_stl(80, 's');
  binary_stl += std::string("\x01\0\0\0", 4) + std::string(50, '\0');
  struct Case {
    const char* file;
    std::string bytes;
    LoadedModel (*load)(const fs::path&, const std::string&, const ModelLoadContext&);
  };
  const Case cases[] = {
      {"sniff-glb", "glTF\x02\0\0\0", &load_glb},
      {"sniff-ply", "ply\r\nformat ascii 1.0\n", &load_ply},
      {"sniff-obj", "# exported\n\nmtllib a.mtl\nv 0 0 0\n", &load_obj},
      {"sniff-ascii-stl", "  solid part\n facet normal 0 0 1\n", &load_stl},
      {"sniff-binary-stl", binary_stl, &load_stl},
  };
  for (const Case& c : cases) {
    fs::path path = write_file(c.file, c.bytes);
    const ModelFormat* format = find_model_format(path);
    ASSERT_NE(format, nullptr) << c.file;
    EXPECT_EQ(format->load, c.load) << c.file;
    EXPECT_TRUE(is_model_file(path)) << c.file;
  }
  for (const char* scene : {R"({"format": "illum/1"})", "plywood", "solidity"}) {
    fs::path path = write_file("sniff-scene", scene);
    EXPECT_EQ(find_model_format(path), nullptr) << scene;
    EXPECT_FALSE(is_model_file(path)) << scene;
  }
}

TEST(ModelLoader, AFileWithoutItsMagicStillReachesItsFormatsLoader) {
  // A .glb that is really JSON is the binary loader's to refuse, as before
  // the registry: one message naming the file.
  fs::path fake = write_file("fake.glb", R"({"asset": {"version": "2.0"}})");
  ASSERT_NE(find_model_format(fake), nullptr);
  EXPECT_EQ(find_model_format(fake)->load, &load_glb);
  try {
    model_scene(fake);
    FAIL() << "loaded";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()), fake.string() + ": Invalid magic.");
  }
}

TEST(ModelLoader, FormatsAreWellFormed) {
  std::set<std::pair<std::string, std::string>> seen;  // extension and magic
  for (const ModelFormat& f : model_formats()) {
    EXPECT_FALSE(f.name.empty());
    EXPECT_NE(f.load, nullptr) << f.name;
    ASSERT_FALSE(f.extensions.empty()) << f.name;
    for (const std::string& ext : f.extensions) {
      EXPECT_EQ(lower_case_extension("x" + ext), ext) << f.name;  // lower case, with its dot
      // Two formats with one extension are told apart by magic alone.
      EXPECT_TRUE(seen.insert({ext, f.magic}).second) << f.name << " " << ext;
    }
  }
}

}  // namespace
}  // namespace illum
