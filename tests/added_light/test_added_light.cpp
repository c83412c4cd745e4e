// A light type added by its own files and the registration alone (the beam
// of illum/light/beam.h, in this folder): the library built with it parses
// it, lights with it under every shading model, and casts its shadows.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "../test_support.h"
#include "illum/error.h"
#include "illum/image.h"
#include "light/light_registry.h"
#include "render/frame.h"

using namespace illum;

namespace {

// A white Lambert floor of side 4 seen from straight above, lit only by a
// beam straight down of radius 1 through the origin.
std::string beam_scene(const std::string& shading, const std::string& extra_objects = "",
                       const std::string& beam = R"("direction": [0, -1, 0], "radius": 1)") {
  return R"({"image": {"width": 200, "height": 200, "encoding": "linear"}, "shading": ")" +
         shading + R"(",
    "camera": {"position": [0, 5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y": 45},
    "ambient": [0, 0, 0],
    "lights": [{"type": "beam", )" +
         beam + R"(}],
    "materials": {"white": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [{"primitive": "plane", "size": 4, "subdivisions": 100, "material": "white"})" +
         extra_objects + "]}";
}

// The pixel where world point p lands.
Vec3 pixel_at(const Scene& scene, const LinearImage& img, Vec3 p) {
  Frame frame = make_frame(scene, img.width, img.height, 1, scene.shading);
  Vec4 c = frame.raster.clip_from_world * Vec4{p.x, p.y, p.z, 1};
  return img.at(int((c.x / c.w + 1) / 2 * float(img.width)),
                int((1 - c.y / c.w) / 2 * float(img.height)));
}

}  // namespace

TEST(AddedLight, TheRegistryKnowsIt) {
  EXPECT_EQ(light_type_names(), "directional, point, spot, beam");
  Scene scene = test::scene_from(beam_scene("phong"));
  ASSERT_EQ(scene.lights->size(), 1u);
  EXPECT_EQ((*scene.lights)[0].type(), "beam");
  const auto& beam = std::get<BeamLight>((*scene.lights)[0].kind);
  EXPECT_EQ(beam.to_light, (Vec3{0, 1, 0}));
  EXPECT_FLOAT_EQ(beam.radius, 1);
  try {
    test::scene_from(beam_scene("phong", "", R"("radius": 1)"));
    ADD_FAILURE() << "a beam without a direction loaded";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "test.json: lights[0]: a beam light needs a direction");
  }
}

// The lit disc has the beam's radius, at the equation's value, whatever
// the shading model evaluates it at (per pixel, per vertex, per face).
TEST(AddedLight, LightsTheDiscItCoversUnderEveryShadingModel) {
  for (const char* shading : {"phong", "gouraud", "flat"}) {
    Scene scene = test::scene_from(beam_scene(shading));
    LinearImage img = test::render(scene);
    write_png(test::output_dir() / (std::string("added_light_") + shading + ".png"),
              encode(img, Encoding::srgb));
    EXPECT_NEAR(pixel_at(scene, img, {0, 0, 0}).x, 1, 1e-5f) << shading;
    EXPECT_NEAR(pixel_at(scene, img, {0.6f, 0, 0.6f}).x, 1, 1e-5f) << shading;
    EXPECT_EQ(pixel_at(scene, img, {1.3f, 0, 0}).x, 0) << shading;
    EXPECT_EQ(pixel_at(scene, img, {0, 0, -1.6f}).x, 0) << shading;
    // Its area: pi r^2 in the floor's pixels (4 world units across
    // 2 * 5 * tan(22.5) of view at the floor).
    const float pixels_per_unit = 200 / (2 * 5 * std::tan(radians(22.5f)));
    const float expected = kPi * pixels_per_unit * pixels_per_unit;
    int lit = 0;
    for (const Rgb& p : img.pixels) lit += p.x > 0.5f;
    EXPECT_NEAR(float(lit) / expected, 1, 0.05f) << shading << ": " << lit << " lit pixels";
  }
}

// Its shadow map is the one its coverage asks for (parallel rays): a cube
// in an oblique beam darkens the floor where the rays pass through it.
TEST(AddedLight, CastsShadowsAlongItsRays) {
  const std::string cube =
      R"(, {"primitive": "cube", "size": 0.5, "material": "white", "transform": {"translate": [0, 0.5, 0]}})";
  const std::string beam = R"("direction": [1, -1, 0], "radius": 1.5, "shadow": {})";
  Scene scene = test::scene_from(beam_scene("phong", cube, beam));
  LinearImage img = test::render(scene);
  write_png(test::output_dir() / "added_light_shadow.png", encode(img, Encoding::srgb));
  const float lit = std::sqrt(0.5f);  // n.s of the floor under rays at 45 degrees
  EXPECT_NEAR(pixel_at(scene, img, {-0.75f, 0, 0}).x, lit, 1e-3f);
  EXPECT_NEAR(pixel_at(scene, img, {0.75f, 0, 0}).x, 0, 1e-3f);  // behind the cube
  // The light moves as a whole: shifted 1 along z, the shadow and the disc go too.
  Light moved = (*scene.lights)[0];
  moved.move([](Vec3 p) { return p + Vec3{0, 0, 1}; }, [](Vec3 d) { return d; });
  EXPECT_EQ(std::get<BeamLight>(moved.kind).through, (Vec3{0, 0, 1}));
}
