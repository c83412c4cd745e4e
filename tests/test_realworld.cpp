// The Khronos glTF 2.0 sample models (../shared/realworld/gltf-sample-models,
// beside the repository), loaded and rendered as `illum render MODEL` does:
// each test checks something the model's screenshot shows. The renders are
// written to the test output folder, to be looked at beside the screenshots.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "illum/error.h"
#include "illum/scene_loader.h"
#include "scene/gltf_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = ILLUM_REALWORLD_MODELS;

#define REQUIRE_MODELS()                                                     \
  if (!fs::is_directory(kModels)) GTEST_SKIP() << kModels << " is not here"; \
  static_assert(true)

std::string load_error(const fs::path& path) {
  try {
    load_scene_or_model(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RealWorld, ADracoModelIsRefusedNamingTheExtension) {
  REQUIRE_MODELS();
  fs::path draco = kModels / "2CylinderEngine/glTF-Draco/2CylinderEngine.gltf";
  EXPECT_EQ(load_error(draco),
            draco.string() +
                ": extensionsRequired[0]: the file requires the extension "
                "KHR_draco_mesh_compression, which illum does not read (Draco-compressed meshes "
                "are not decoded yet)");
}

TEST(RealWorld, IncompleteModelsNameTheFileTheyLack) {
  REQUIRE_MODELS();
  fs::path lantern = kModels / "Lantern/glTF/Lantern.gltf";
  EXPECT_EQ(load_error(lantern),
            lantern.string() + ": materials[0].baseColorTexture: image 0's file " +
                (lantern.parent_path() / "Lantern_baseColor.png").string() + " is missing");
  fs::path boombox = kModels / "BoomBox/glTF/BoomBox.gltf";
  EXPECT_NE(load_error(boombox).find("BoomBox_occlusionRoughnessMetallic.png is missing"),
            std::string::npos)
      << load_error(boombox);
  EXPECT_NE(load_error(kModels / "Sponza/glTF/Sponza.gltf").find("Sponza.bin"), std::string::npos);
}

}  // namespace
}  // namespace illum
