// The Khronos glTF 2.0 sample models (../shared/realworld/gltf-sample-models,
// beside the repository), loaded and rendered as `illum render MODEL` does:
// each test checks something the model's screenshot shows. The renders are
// written to the test output folder, to be looked at beside the screenshots.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <string>

#include "illum/error.h"
#include "illum/image.h"
#include "illum/scene_loader.h"
#include "scene/gltf_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = ILLUM_REALWORLD_MODELS;

#define REQUIRE_MODELS() ILLUM_REQUIRE_FOLDER(kModels)

std::string load_error(const fs::path& path) {
  try {
    load_scene_or_model(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Seen head-on, down -z (azimuth and elevation 0): for the checks that
// measure a model's extent or its left and right halves as its screenshot
// shows them, not as the framed view's perspective skews them.
const ModelView kHeadOn{Framing{0, 0}, false, std::nullopt};

// The model rendered as `illum render MODEL` would (framed from 30 degrees
// azimuth and 20 up, unless `view` says otherwise), at a small size,
// written out as NAME.png to be looked at.
LinearImage render_model(const fs::path& path, const std::string& name, int width = 320,
                         int height = 240, const ModelView& view = {}) {
  Scene scene = load_scene_or_model(path, {}, view);
  RenderOptions options;
  options.width = width;
  options.height = height;
  LinearImage image = test::render(scene, 2, options);
  fs::create_directories(test::output_dir() / "realworld");
  write_png(test::output_dir() / "realworld" / (name + ".png"), encode(image, Encoding::srgb));
  return image;
}

float luminance(Rgb c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

// The box of the pixels brighter than the background (black).
struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
PixelBox lit_box(const LinearImage& image) {
  PixelBox b;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (luminance(image.at(x, y)) > 1e-3f) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      }
  return b;
}

// The mean luminance of the pixels in columns [x0, x1): a dark object
// lowers it however many of its pixels are lit.
float mean_luminance(const LinearImage& image, int x0, int x1) {
  double sum = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = x0; x < x1; ++x) sum += luminance(image.at(x, y));
  return float(sum / (double(x1 - x0) * image.height));
}

// Draco-compressed (KHR_draco_mesh_compression), framed as `illum render
// MODEL` frames it (30 degrees azimuth, 20 elevation): its triangles against its binary twin's are
// test_gltf_compression's; here it renders, filling the frame as the twin.
TEST(RealWorld, TheDracoEngineRendersAsItsBinaryTwin) {
  REQUIRE_MODELS();
  const PixelBox draco = lit_box(render_model(
      kModels / "2CylinderEngine/glTF-Draco/2CylinderEngine.gltf", "2CylinderEngine-Draco"));
  const PixelBox plain = lit_box(
      render_model(kModels / "2CylinderEngine/glTF-Binary/2CylinderEngine.glb", "2CylinderEngine"));
  EXPECT_GT(draco.x1 - draco.x0, 100);
  EXPECT_NEAR(draco.x0, plain.x0, 2);
  EXPECT_NEAR(draco.x1, plain.x1, 2);
  EXPECT_NEAR(draco.y0, plain.y0, 2);
  EXPECT_NEAR(draco.y1, plain.y1, 2);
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

TEST(RealWorld, SparseAccessorsRaiseThePeaks) {
  REQUIRE_MODELS();
  fs::path path = kModels / "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf";
  // Base positions: a 6 x 1 strip; the sparse values move vertices 8, 10
  // and 12 to (1, 2), (3, 3) and (5, 4).
  LoadedModel model = load_gltf(path, "sparse");
  float top = 0;
  for (const auto& part : model.parts)
    for (Vec3 p : part.mesh.positions) top = std::max(top, p.y);
  EXPECT_FLOAT_EQ(top, 4);
  // Rendered, the strip is two thirds as tall as it is wide, not one sixth.
  PixelBox box = lit_box(render_model(path, "SimpleSparseAccessor", 320, 240, kHeadOn));
  ASSERT_GT(box.x1, box.x0);
  float aspect = float(box.y1 - box.y0 + 1) / float(box.x1 - box.x0 + 1);
  EXPECT_GT(aspect, 0.5f) << "the peaks are missing";
  EXPECT_LT(aspect, 0.8f);
}

TEST(RealWorld, TheSpecularGlossinessBottleIsAsBrightAsItsMetalRoughTwin) {
  REQUIRE_MODELS();
  // Two water bottles side by side, metal-rough at x = -0.08 (left, seen
  // down -z) and specular-glossiness at +0.08 (right): the model's README
  // says they must look almost exactly the same.
  LinearImage image =
      render_model(kModels / "SpecGlossVsMetalRough/glTF/SpecGlossVsMetalRough.gltf",
                   "SpecGlossVsMetalRough", 480, 360, kHeadOn);
  float metal_rough = mean_luminance(image, 0, image.width / 2);
  float spec_gloss = mean_luminance(image, image.width / 2, image.width);
  ASSERT_GT(metal_rough, 0.005f);
  EXPECT_NEAR(spec_gloss / metal_rough, 1, 0.2) << spec_gloss << " vs " << metal_rough;
}

TEST(RealWorld, AlphaModesAndCutoffsArriveInTheMaterials) {
  REQUIRE_MODELS();
  LoadedModel model =
      load_glb(kModels / "AlphaBlendModeTest/glTF-Binary/AlphaBlendModeTest.glb", "alpha");
  std::map<std::string, const Material*> by_name;
  for (const Material& m : model.materials) by_name[m.name] = &m;
  ASSERT_TRUE(by_name.count("MatBlend") && by_name.count("MatCutoff25") &&
              by_name.count("MatOpaque"));
  EXPECT_EQ(by_name["MatBlend"]->alpha_mode, AlphaMode::blend);
  EXPECT_TRUE(by_name["MatBlend"]->opacity_map);  // the base colour texture's alpha
  EXPECT_EQ(by_name["MatCutoff25"]->alpha_mode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(by_name["MatCutoff25"]->alpha_cutoff, 0.25f);
  EXPECT_EQ(by_name["MatOpaque"]->alpha_mode, AlphaMode::opaque);
  EXPECT_FALSE(by_name["MatOpaque"]->opacity_map);  // opaque: alpha ignored, not decoded
}

TEST(RealWorld, EmissionAndOcclusionMapsArriveInTheMaterials) {
  REQUIRE_MODELS();
  LoadedModel helmet = load_gltf(kModels / "DamagedHelmet/glTF/DamagedHelmet.gltf", "helmet");
  ASSERT_EQ(helmet.materials.size(), 1u);
  const Material& m = helmet.materials[0];
  EXPECT_TRUE(m.emission_map);
  EXPECT_TRUE(m.occlusion_map);
  test::expect_near(m.emission, {1, 1, 1});
  // MultiUVTest's emissive logo reads the second texture-coordinate set.
  LoadedModel multi = load_glb(kModels / "MultiUVTest/glTF-Binary/MultiUVTest.glb", "multi");
  ASSERT_FALSE(multi.materials.empty());
  EXPECT_TRUE(multi.materials[0].emission_map);
  EXPECT_EQ(multi.materials[0].emission_map.uv_set, 1);
}

}  // namespace
}  // namespace illum
