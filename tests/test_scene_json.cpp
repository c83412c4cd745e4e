// The scene format: every key, every default, every error with its path.
#include <gtest/gtest.h>

#include "illum/error.h"
#include "illum/image.h"
#include "scene/primitives.h"
#include "test_support.h"

using namespace illum;
using test::error_of;
using test::scene_from;

namespace {

const char* kOneSphere = R"("objects": [{"primitive": "sphere"}])";

std::string with(const std::string& members) {
  return "{" + members + ", " + kOneSphere + "}";
}

#define EXPECT_ERROR(json, text) EXPECT_EQ(error_of(json), std::string("test.json: ") + (text))

void expect_vec(Vec3 a, Vec3 b) {
  EXPECT_FLOAT_EQ(a.x, b.x);
  EXPECT_FLOAT_EQ(a.y, b.y);
  EXPECT_FLOAT_EQ(a.z, b.z);
}

}  // namespace

TEST(SceneJson, DefaultsAreTheSpecs) {
  Scene s = scene_from(std::string("{") + kOneSphere + "}");
  EXPECT_EQ(s.image.width, 640);
  EXPECT_EQ(s.image.height, 480);
  expect_vec(s.image.background, {0, 0, 0});
  EXPECT_EQ(s.image.encoding, Encoding::srgb);
  EXPECT_EQ(s.image.samples, 1);
  EXPECT_FALSE(s.camera.has_value());  // framed from the bounding box
  EXPECT_EQ(s.shading, ShadingModel::phong);
  expect_vec(s.ambient, {0.1f, 0.1f, 0.1f});
  EXPECT_EQ(s.fog.mode, FogMode::none);
  EXPECT_FALSE(s.lights.has_value());  // the default light
  ASSERT_EQ(s.instances.size(), 1u);
  const Material& m = s.materials[s.instances[0].material];
  ASSERT_TRUE(std::holds_alternative<BlinnPhong>(m.brdf));
  const auto& bp = std::get<BlinnPhong>(m.brdf);
  expect_vec(bp.kd, {0.8f, 0.8f, 0.8f});
  expect_vec(bp.ks, {0, 0, 0});
  EXPECT_EQ(bp.shininess, 32);
  expect_vec(m.ka, {0.8f, 0.8f, 0.8f});
  EXPECT_FALSE(m.double_sided);
}

TEST(SceneJson, EveryTopLevelKeyIsRead) {
  Scene s = scene_from(R"({
    "format": "illum/1",
    "image": {"width": 320, "height": 200, "background": [0.1, 0.2, 0.3], "encoding": "linear", "samples": 16},
    "camera": {"position": [1, 2, 3], "target": [0, 1, 0], "up": [0, 0, 1], "fov_y": 30, "near": 0.2, "far": 40},
    "shading": "gouraud",
    "ambient": [0.2, 0.3, 0.4],
    "fog": {"mode": "exp2", "color": [0.5, 0.6, 0.7], "start": 1, "end": 9, "density": 0.25},
    "lights": [],
    "materials": {},
    "objects": [{"primitive": "cube"}]})");
  EXPECT_EQ(s.image.width, 320);
  EXPECT_EQ(s.image.height, 200);
  expect_vec(s.image.background, {0.1f, 0.2f, 0.3f});
  EXPECT_EQ(s.image.encoding, Encoding::linear);
  EXPECT_EQ(s.image.samples, 16);
  ASSERT_TRUE(s.camera);
  expect_vec(s.camera->position, {1, 2, 3});
  expect_vec(s.camera->target, {0, 1, 0});
  expect_vec(s.camera->up, {0, 0, 1});
  EXPECT_FLOAT_EQ(s.camera->fov_y, 30);
  EXPECT_FLOAT_EQ(s.camera->near, 0.2f);
  EXPECT_FLOAT_EQ(s.camera->far, 40);
  EXPECT_EQ(s.shading, ShadingModel::gouraud);
  expect_vec(s.ambient, {0.2f, 0.3f, 0.4f});
  EXPECT_EQ(s.fog.mode, FogMode::exp2);
  expect_vec(s.fog.color, {0.5f, 0.6f, 0.7f});
  EXPECT_FLOAT_EQ(s.fog.start, 1);
  EXPECT_FLOAT_EQ(s.fog.end, 9);
  EXPECT_FLOAT_EQ(s.fog.density, 0.25f);
  ASSERT_TRUE(s.lights);
  EXPECT_TRUE(s.lights->empty());  // an explicit empty list: no light at all
}

TEST(SceneJson, PartialBlocksTakeTheDefaults) {
  Scene s =
      scene_from(with(R"("image": {"width": 100}, "camera": {"fov_y": 50}, "fog": {"end": 50})"));
  EXPECT_EQ(s.image.width, 100);
  EXPECT_EQ(s.image.height, 480);
  expect_vec(s.camera->position, {0, 0, 5});
  EXPECT_FLOAT_EQ(s.camera->far, 100);
  EXPECT_EQ(s.fog.mode, FogMode::linear);  // a fog block without mode is linear
  EXPECT_FLOAT_EQ(s.fog.start, 5);
  EXPECT_FLOAT_EQ(s.fog.density, 1);
  expect_vec(s.fog.color, {0.7f, 0.7f, 0.7f});
}

TEST(SceneJson, Lights) {
  Scene s = scene_from(with(R"("ambient": [0.1, 0.1, 0.1], "lights": [
    {"type": "ambient", "color": [0.2, 0.4, 0.6], "intensity": 0.5},
    {"type": "directional", "direction": [0, -2, 0]},
    {"type": "point", "position": [1, 2, 3], "color": [1, 0.5, 0], "intensity": 2, "attenuation": [1, 0.5, 0.25]},
    {"type": "spot", "position": [0, 5, 0], "direction": [0, -1, 0], "cutoff": 30, "exponent": 8,
     "shadow": {"resolution": 1024, "filter": "none"}},
    {"type": "point", "position": [0, 0, 0], "shadow": {"enabled": false}}])"));
  // Ambient lights add to I_a and are not in the list.
  expect_vec(s.ambient, {0.2f, 0.3f, 0.4f});
  ASSERT_EQ(s.lights->size(), 4u);
  const auto& d = std::get<DirectionalLight>((*s.lights)[0].kind);
  expect_vec(d.to_light, {0, 1, 0});
  expect_vec(d.radiance, {1, 1, 1});
  EXPECT_FALSE((*s.lights)[0].shadow);
  const auto& p = std::get<PointLight>((*s.lights)[1].kind);
  expect_vec(p.position, {1, 2, 3});
  expect_vec(p.radiance, {2, 1, 0});
  EXPECT_FLOAT_EQ(p.attenuation.linear, 0.5f);
  EXPECT_FLOAT_EQ(p.attenuation.quadratic, 0.25f);
  const auto& sp = std::get<SpotLight>((*s.lights)[2].kind);
  EXPECT_FLOAT_EQ(sp.cos_cutoff, std::cos(radians(30)));
  EXPECT_FLOAT_EQ(sp.exponent, 8);
  expect_vec(sp.axis, {0, -1, 0});
  ASSERT_TRUE((*s.lights)[2].shadow);  // a shadow block without enabled is enabled
  EXPECT_EQ((*s.lights)[2].shadow->resolution, 1024);
  EXPECT_EQ((*s.lights)[2].shadow->filter, ShadowSettings::Filter::none);
  EXPECT_FLOAT_EQ((*s.lights)[2].shadow->bias, 0.0005f);
  EXPECT_FLOAT_EQ((*s.lights)[2].shadow->slope_bias, 1.5f);
  EXPECT_EQ((*s.lights)[2].shadow->kernel, 3);
  EXPECT_FALSE((*s.lights)[3].shadow);
}

TEST(SceneJson, SpotDefaults) {
  Scene s = scene_from(
      with(R"("lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0]}])"));
  const auto& sp = std::get<SpotLight>((*s.lights)[0].kind);
  EXPECT_FLOAT_EQ(sp.cos_cutoff, std::cos(radians(45)));
  EXPECT_FLOAT_EQ(sp.exponent, 0);
  EXPECT_FLOAT_EQ(sp.attenuation.constant, 1);
  EXPECT_FLOAT_EQ(sp.attenuation.linear, 0);
}

TEST(SceneJson, MaterialsPresetsAndOverrides) {
  // A real image for the texture key, beside the scene.
  std::filesystem::path dir = test::output_dir() / "scene_json";
  std::filesystem::create_directories(dir);
  write_png(dir / "wood.png", Image8{2, 1, {255, 0, 0, 0, 0, 255}});
  write_png(dir / "h.png", Image8{1, 1, {128, 128, 128}});
  write_png(dir / "n.png", Image8{1, 1, {128, 128, 255}});
  Scene s = parse_scene(R"({
    "materials": {
      "metal": {"preset": "metal", "color": [0.9, 0.6, 0.2]},
      "plastic": {"model": "phong", "preset": "plastic", "color": [0.2, 0.3, 0.4], "ks": [0.5, 0.5, 0.5], "shininess": 7},
      "matte": {"model": "lambert", "kd": [0.1, 0.2, 0.3]},
      "dull": {"kd": [0.5, 0.5, 0.5], "ka": [0.1, 0.1, 0.1], "double_sided": true},
      "pbr": {"model": "cook-torrance", "base_color": [0.9, 0.1, 0.1], "roughness": 0.5, "metallic": 1},
      "mapped": {"texture": "wood.png", "bump": "h.png", "bump_scale": 2, "normal_map": "n.png"}
    },
    "objects": [{"primitive": "sphere", "material": "metal"}, {"primitive": "sphere", "material": "plastic"},
                {"primitive": "sphere", "material": "matte"}, {"primitive": "sphere", "material": "dull"},
                {"primitive": "sphere", "material": "pbr"}, {"primitive": "sphere", "material": "mapped"}]})",
                        "test.json", dir);
  auto mat = [&](int i) -> const Material& {
    return s.materials[s.instances[std::size_t(i)].material];
  };
  // Lecture: metal: ka = kd = color, ks white.
  const auto& metal = std::get<BlinnPhong>(mat(0).brdf);
  expect_vec(mat(0).ka, {0.9f, 0.6f, 0.2f});
  expect_vec(metal.kd, {0.9f, 0.6f, 0.2f});
  expect_vec(metal.ks, {1, 1, 1});
  // Plastic: ks = color, but the explicit ks overrides only itself.
  const auto& plastic = std::get<Phong>(mat(1).brdf);
  expect_vec(mat(1).ka, {0.2f, 0.3f, 0.4f});
  expect_vec(plastic.kd, {0.2f, 0.3f, 0.4f});
  expect_vec(plastic.ks, {0.5f, 0.5f, 0.5f});
  EXPECT_FLOAT_EQ(plastic.shininess, 7);
  // ka defaults to kd.
  expect_vec(std::get<Lambert>(mat(2).brdf).kd, {0.1f, 0.2f, 0.3f});
  expect_vec(mat(2).ka, {0.1f, 0.2f, 0.3f});
  expect_vec(mat(3).ka, {0.1f, 0.1f, 0.1f});
  EXPECT_TRUE(mat(3).double_sided);
  // Cook-Torrance: alpha = roughness^2, ka defaults to base_color.
  const auto& pbr = std::get<CookTorrance>(mat(4).brdf);
  EXPECT_FLOAT_EQ(pbr.alpha, 0.25f);
  EXPECT_FLOAT_EQ(pbr.metallic, 1);
  expect_vec(mat(4).ka, {0.9f, 0.1f, 0.1f});
  // Paths resolve against the scene's folder.
  EXPECT_EQ(mat(5).texture.path, (dir / "wood.png").string());
  EXPECT_EQ(mat(5).bump.path, (dir / "h.png").string());
  EXPECT_FLOAT_EQ(mat(5).bump_scale, 2);
  EXPECT_EQ(mat(5).normal_map.path, (dir / "n.png").string());
  // The colour map is loaded, sRGB-decoded: 255 -> 1.
  ASSERT_TRUE(mat(5).texture);
  EXPECT_EQ(mat(5).texture.image->width(), 2);
  EXPECT_FLOAT_EQ(mat(5).texture.image->at(0, 0, 0).x, 1);
  EXPECT_EQ(mat(5).texture.sampler.filter, TextureFilter::trilinear);
  EXPECT_EQ(mat(5).texture.sampler.wrap_u, WrapMode::repeat);
  EXPECT_EQ(mat(5).texture.sampler.wrap_v, WrapMode::repeat);
  // Height and normal maps are data: not sRGB-decoded.
  ASSERT_TRUE(mat(5).bump && mat(5).normal_map);
  EXPECT_FLOAT_EQ(mat(5).bump.image->at(0, 0, 0).x, 128.0f / 255);
  EXPECT_FLOAT_EQ(mat(5).normal_map.image->at(0, 0, 0).z, 1);
}

TEST(SceneJson, EmissionKeys) {
  // Spec, "Additions: transparency, emission": emission is linear RGB
  // (above 1 too: a bright lamp), its map sRGB-decoded like a colour map.
  std::filesystem::path dir = test::output_dir() / "scene_json";
  std::filesystem::create_directories(dir);
  write_png(dir / "glow.png", Image8{1, 1, {255, 0, 0}});
  Scene s = parse_scene(R"({"materials": {
      "plain": {},
      "lamp": {"emission": [2, 0.5, 0], "emission_map": "glow.png", "texture_filter": "nearest"}},
    "objects": [{"primitive": "sphere", "material": "plain"}, {"primitive": "sphere", "material": "lamp"}]})",
                        "test.json", dir);
  const Material& plain = s.materials[s.instances[0].material];
  const Material& lamp = s.materials[s.instances[1].material];
  expect_vec(plain.emission, {0, 0, 0});
  EXPECT_FALSE(plain.emission_map);
  EXPECT_FALSE(plain.emits());
  expect_vec(lamp.emission, {2, 0.5f, 0});
  EXPECT_TRUE(lamp.emits());
  ASSERT_TRUE(lamp.emission_map);
  EXPECT_EQ(lamp.emission_map.path, (dir / "glow.png").string());
  EXPECT_FLOAT_EQ(lamp.emission_map.image->at(0, 0, 0).x, 1);
  EXPECT_EQ(lamp.emission_map.sampler.filter, TextureFilter::nearest);
  EXPECT_ERROR(with(R"("materials": {"m": {"emission": [0, -1, 0]}})"),
               "materials.m.emission: colour components must be >= 0");
  EXPECT_ERROR(with(R"("materials": {"m": {"emission": 1}})"),
               "materials.m.emission: expected an array of 3 numbers");
  EXPECT_ERROR(with(R"("materials": {"m": {"emission_map": ""}})"),
               "materials.m.emission_map: must name a file, not be empty");
}

TEST(SceneJson, AlphaKeys) {
  // Spec, "Additions: transparency": opacity times the texture's alpha
  // where it has one, read for mask and blend materials only.
  std::filesystem::path dir = test::output_dir() / "scene_json";
  std::filesystem::create_directories(dir);
  write_png(dir / "rgb.png", Image8{1, 1, {255, 255, 255}});
  Scene s = parse_scene(R"({"materials": {
      "plain": {"texture": "rgb.png"},
      "cut": {"alpha_mode": "mask", "alpha_cutoff": 0.3, "opacity": 0.8, "texture": "rgb.png"},
      "glass": {"alpha_mode": "blend", "opacity": 0.25}},
    "objects": [{"primitive": "sphere", "material": "plain"}, {"primitive": "sphere", "material": "cut"},
                {"primitive": "sphere", "material": "glass"}]})",
                        "test.json", dir);
  auto mat = [&](int i) -> const Material& {
    return s.materials[s.instances[std::size_t(i)].material];
  };
  EXPECT_EQ(mat(0).alpha_mode, AlphaMode::opaque);
  EXPECT_FLOAT_EQ(mat(0).opacity, 1);
  EXPECT_FLOAT_EQ(mat(0).alpha_cutoff, 0.5f);
  EXPECT_EQ(mat(1).alpha_mode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(mat(1).alpha_cutoff, 0.3f);
  EXPECT_FLOAT_EQ(mat(1).opacity, 0.8f);
  // An RGB texture has no alpha: the opacity alone.
  EXPECT_FALSE(mat(1).opacity_map);
  EXPECT_EQ(mat(2).alpha_mode, AlphaMode::blend);
  EXPECT_FLOAT_EQ(mat(2).opacity, 0.25f);
  EXPECT_ERROR(with(R"("materials": {"m": {"alpha_mode": "cutout"}})"),
               "materials.m.alpha_mode: must be \"opaque\", \"mask\" or \"blend\"");
  EXPECT_ERROR(with(R"("materials": {"m": {"opacity": 1.5}})"),
               "materials.m.opacity: must be in [0, 1], got 1.5");
  EXPECT_ERROR(with(R"("materials": {"m": {"alpha_cutoff": -0.5}})"),
               "materials.m.alpha_cutoff: must be >= 0, got -0.5");
}

// Tangents are generated once per mesh for normal-mapped materials. A
// primitive's mesh is freed once its tangent copy is made, so the next
// primitive may be allocated at the same address: it must still get its own
// mesh (a torus drawn in place of its floor was how this showed).
TEST(SceneJson, EachNormalMappedPrimitiveKeepsItsOwnMesh) {
  std::filesystem::path dir = test::output_dir() / "scene_json";
  std::filesystem::create_directories(dir);
  write_png(dir / "n.png", Image8{1, 1, {128, 128, 255}});
  Scene s = parse_scene(R"({
    "materials": {"mapped": {"normal_map": "n.png"}},
    "objects": [{"primitive": "torus", "segments": 12, "rings": 6, "material": "mapped"},
                {"primitive": "plane", "material": "mapped"},
                {"primitive": "sphere", "segments": 8, "rings": 4, "material": "mapped"},
                {"primitive": "torus", "segments": 12, "rings": 6, "material": "mapped"}]})",
                        "test.json", dir);
  ASSERT_EQ(s.instances.size(), 4u);
  const Mesh expected[4] = {make_torus(1, 0.4f, 12, 6), make_plane(1, 1), make_sphere(1, 8, 4),
                            make_torus(1, 0.4f, 12, 6)};
  for (std::size_t i = 0; i < 4; ++i) {
    const Mesh& mesh = *s.instances[i].mesh;
    EXPECT_FALSE(mesh.tangents.empty()) << i;
    EXPECT_EQ(mesh.triangle_count(), expected[i].triangle_count()) << i;
  }
}

TEST(SceneJson, CookTorranceRoughnessHasAFloor) {
  Scene s = scene_from(R"({"materials": {"m": {"model": "cook-torrance", "roughness": 0}},
                          "objects": [{"primitive": "sphere", "material": "m"}]})");
  EXPECT_FLOAT_EQ(std::get<CookTorrance>(s.materials[s.instances[0].material].brdf).alpha, 1e-3f);
}

TEST(SceneJson, CookTorranceDistributionAndLightExtensions) {
  Scene s = scene_from(R"({"materials": {
      "g": {"model": "cook-torrance"},
      "b": {"model": "cook-torrance", "distribution": "beckmann"}},
    "lights": [{"type": "spot", "position": [0, 0, 0], "direction": [0, 0, -1],
                "cutoff": 30, "inner_cutoff": 20, "range": 8},
               {"type": "point", "position": [0, 1, 0]}],
    "objects": [{"primitive": "sphere", "material": "g"}, {"primitive": "cube", "material": "b"}]})");
  EXPECT_EQ(std::get<CookTorrance>(s.materials[s.instances[0].material].brdf).distribution,
            Microfacet::ggx);
  EXPECT_EQ(std::get<CookTorrance>(s.materials[s.instances[1].material].brdf).distribution,
            Microfacet::beckmann);
  const auto& spot = std::get<SpotLight>((*s.lights)[0].kind);
  EXPECT_FLOAT_EQ(spot.cos_inner_cutoff, std::cos(radians(20)));
  EXPECT_FLOAT_EQ(spot.attenuation.range, 8);
  const auto& point = std::get<PointLight>((*s.lights)[1].kind);
  EXPECT_EQ(point.attenuation.range, 0);  // unbounded by default
  EXPECT_EQ(point.attenuation.factor(1000), 1);
}

TEST(SceneJson, TransformIsTRzRyRxS) {
  Scene s = scene_from(R"({"objects": [{"primitive": "cube",
      "transform": {"translate": [1, 2, 3], "rotate": [90, 90, 0], "scale": [2, 3, 4]}}]})");
  const Transform& t = s.instances[0].world_from_object;
  // x axis: scaled by 2, Rx leaves it, Ry(90) sends +x to -z.
  Vec3 p = t.point({1, 0, 0});
  EXPECT_NEAR(p.x, 1, 1e-5f);
  EXPECT_NEAR(p.y, 2, 1e-5f);
  EXPECT_NEAR(p.z, 3 - 2, 1e-5f);
  // y axis: scaled by 3, Rx(90) sends +y to +z, Ry(90) sends +z to +x.
  Vec3 q = t.point({0, 1, 0});
  EXPECT_NEAR(q.x, 1 + 3, 1e-5f);
  EXPECT_NEAR(q.y, 2, 1e-5f);
  EXPECT_NEAR(q.z, 3, 1e-5f);
  Scene u = scene_from(R"({"objects": [{"primitive": "cube", "transform": {"scale": 2}}]})");
  EXPECT_NEAR(u.instances[0].world_from_object.point({1, 1, 1}).z, 2, 1e-6f);
}

TEST(SceneJson, MirroringTransformKeepsFacesCounterClockwise) {
  Scene s =
      scene_from(R"({"objects": [{"primitive": "sphere", "transform": {"scale": [-1, 1, 1]}}]})");
  const Instance& inst = s.instances[0];
  const Mesh& m = *inst.mesh;
  for (std::size_t t = 0; t < m.triangle_count(); t += 37) {
    Vec3 a = inst.world_from_object.point(m.positions[m.indices[3 * t]]);
    Vec3 b = inst.world_from_object.point(m.positions[m.indices[3 * t + 1]]);
    Vec3 c = inst.world_from_object.point(m.positions[m.indices[3 * t + 2]]);
    EXPECT_GT(dot(cross(b - a, c - a), a), 0) << t;  // outward on a sphere at the origin
  }
}

TEST(SceneJson, PrimitiveKeys) {
  Scene s = scene_from(R"({"objects": [
    {"primitive": "sphere", "radius": 2, "segments": 8, "rings": 4},
    {"primitive": "cube", "size": 2},
    {"primitive": "plane", "size": 3, "subdivisions": 2},
    {"primitive": "torus", "radius": 2, "tube": 0.5, "segments": 10, "rings": 6},
    {"primitive": "cylinder", "radius": 1, "height": 2, "segments": 9}]})");
  ASSERT_EQ(s.instances.size(), 5u);
  EXPECT_EQ(s.instances[0].mesh->triangle_count(), 2u * 8 * 3);
  EXPECT_EQ(s.instances[1].mesh->triangle_count(), 12u);
  EXPECT_EQ(s.instances[2].mesh->triangle_count(), 8u);
  EXPECT_EQ(s.instances[3].mesh->triangle_count(), 2u * 10 * 6);
  EXPECT_EQ(s.instances[4].mesh->triangle_count(), 9u * 4);
}

TEST(SceneJson, DefaultCameraFramesTheBoundingBox) {
  Scene s = scene_from(
      R"({"objects": [{"primitive": "cube", "size": 2, "transform": {"translate": [1, 2, 3]}}]})");
  Camera c = resolve_camera(s, 640, 480);
  float r = std::sqrt(3.0f);               // half the diagonal of a 2-cube
  float d = r / std::sin(radians(22.5f));  // fov_y is the smaller of the two at 4:3
  expect_vec(c.target, {1, 2, 3});
  EXPECT_NEAR(c.position.x, 1, 1e-5f);
  EXPECT_NEAR(c.position.y, 2, 1e-5f);
  EXPECT_NEAR(c.position.z, 3 + d, 1e-4f);
  EXPECT_NEAR(c.near, std::max((d - r) / 2, d / 1000), 1e-5f);
  EXPECT_NEAR(c.far, 1.5f * (d + r), 1e-4f);
  // In a portrait image fov_x is the smaller and sets the distance.
  Camera p = resolve_camera(s, 300, 600);
  float half_fov_x = std::atan(std::tan(radians(22.5f)) * 0.5f);
  EXPECT_NEAR(p.position.z, 3 + r / std::sin(half_fov_x), 1e-3f);
}

TEST(SceneJson, DefaultLightComesFromTheCamerasUpperLeftBehind) {
  Scene s = scene_from(
      R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0]}, "objects": [{"primitive": "cube"}]})");
  std::vector<Light> lights = resolve_lights(s, *s.camera);
  ASSERT_EQ(lights.size(), 1u);
  const auto& d = std::get<DirectionalLight>(lights[0].kind);
  // right = +x, up = +y, forward = -z: s = normalize(-1, 1, 1).
  float k = 1 / std::sqrt(3.0f);
  expect_vec(d.to_light, {-k, k, k});
  expect_vec(d.radiance, {1, 1, 1});
}

TEST(SceneJson, UnknownKeysAreErrorsWithTheirPath) {
  EXPECT_ERROR(
      R"({"objects": [{"primitive": "cube"}, {"primitive": "cube"}, {"primitive": "cube", "materail": "x"}]})",
      "objects[2].materail: unknown key");
  EXPECT_ERROR(with(R"("imag": {})"), "imag: unknown key");
  EXPECT_ERROR(with(R"("image": {"widht": 3})"), "image.widht: unknown key");
  EXPECT_ERROR(
      with(
          R"("lights": [{"type": "directional", "direction": [0, -1, 0], "position": [0, 1, 0]}])"),
      "lights[0].position: unknown key");
  EXPECT_ERROR(with(R"("lights": [{"type": "point", "position": [0, 1, 0], "cutoff": 10}])"),
               "lights[0].cutoff: unknown key");
  EXPECT_ERROR(R"({"materials": {"m": {"kd": [1, 1, 1], "shinyness": 3}}, "objects": []})",
               "materials.m.shinyness: unknown key");
  EXPECT_ERROR(R"({"objects": [{"primitive": "cube", "transform": {"rotation": [0, 0, 0]}}]})",
               "objects[0].transform.rotation: unknown key");
  EXPECT_ERROR(R"({"objects": [{"primitive": "cube", "radius": 2}]})",
               "objects[0].radius: unknown key");
  EXPECT_ERROR(with(R"("fog": {"mode": "linear", "dens": 1})"), "fog.dens: unknown key");
  EXPECT_ERROR(
      with(
          R"("lights": [{"type": "spot", "position": [0, 1, 0], "direction": [0, -1, 0], "shadow": {"bais": 1}}])"),
      "lights[0].shadow.bais: unknown key");
}

TEST(SceneJson, DuplicateKeysAreErrorsWithTheirPath) {
  // nlohmann keeps the last of two equal keys: each of these would render.
  EXPECT_ERROR(R"({"objects": [{"primitive": "cube"}, {"primitive": "cube"},
                   {"primitive": "cube", "material": "a", "material": "b"}]})",
               "objects[2].material: duplicate key");
  EXPECT_ERROR(with(R"("ambient": [0, 0, 0], "ambient": [1, 1, 1])"), "ambient: duplicate key");
  EXPECT_ERROR(R"({"materials": {"m": {"kd": [1, 0, 0]}, "m": {"kd": [0, 1, 0]}}, "objects": []})",
               "materials.m: duplicate key");
  EXPECT_ERROR(R"({"materials": {"m": {"kd": [1, 0, 0], "kd": [0, 1, 0]}}, "objects": []})",
               "materials.m.kd: duplicate key");
  // Array indices count every kind of element before the object.
  EXPECT_ERROR(R"({"objects": [{"primitive": "cube", "transform": {"scale": [1, [2], {"a": 1}],
                   "rotate": [0, 0, 0], "rotate": [0, 0, 0]}}]})",
               "objects[0].transform.rotate: duplicate key");
  EXPECT_ERROR(R"({"lights": [1, [], {}, {"type": "point", "type": "spot"}], "objects": []})",
               "lights[3].type: duplicate key");
  // The same key in different objects is no duplicate.
  EXPECT_NO_THROW(scene_from(R"({"objects": [{"primitive": "cube", "transform": {"scale": 2}},
                                             {"primitive": "cube", "transform": {"scale": 2}}]})"));
}

TEST(SceneJson, InvalidValuesAreErrorsWithTheirPath) {
  EXPECT_ERROR(R"({"format": "illum/2", "objects": []})", "format: must be \"illum/1\"");
  EXPECT_ERROR(R"({"image": {}})", "(top level): a scene needs \"objects\"");
  EXPECT_ERROR(with(R"("image": {"width": 0})"), "image.width: must be an integer in [1, 16384]");
  EXPECT_ERROR(with(R"("image": {"width": 10.5})"), "image.width: expected an integer");
  EXPECT_ERROR(with(R"("image": {"samples": 2})"), "image.samples: must be 1, 4 or 16");
  EXPECT_ERROR(with(R"("image": {"encoding": "gamma"})"),
               "image.encoding: must be \"srgb\" or \"linear\"");
  EXPECT_ERROR(with(R"("image": {"background": [0, 0]})"),
               "image.background: expected an array of 3 numbers");
  EXPECT_ERROR(with(R"("image": {"background": [0, -1, 0]})"),
               "image.background: colour components must be >= 0");
  EXPECT_ERROR(with(R"("shading": "smooth")"),
               "shading: must be \"flat\", \"gouraud\" or \"phong\"");
  EXPECT_ERROR(with(R"("camera": {"near": 0})"), "camera.near: must be > 0");
  EXPECT_ERROR(with(R"("camera": {"near": 2, "far": 1})"), "camera.far: must be greater than near");
  EXPECT_ERROR(with(R"("camera": {"position": [0, 0, 0]})"),
               "camera.target: must differ from position");
  EXPECT_ERROR(with(R"("camera": {"up": [0, 0, 1]})"),
               "camera.up: must not be parallel to the viewing direction");
  EXPECT_ERROR(with(R"("ambient": "white")"), "ambient: expected an array of 3 numbers");
  EXPECT_ERROR(with(R"("fog": {"mode": "fast"})"),
               "fog.mode: must be \"linear\", \"exp\" or \"exp2\"");
  // Linear fog runs from start to end: reversed or empty, it is an error.
  EXPECT_ERROR(with(R"("fog": {"start": 3, "end": 3})"),
               "fog.end: must be greater than start (3), got 3");
  EXPECT_ERROR(with(R"("fog": {"mode": "linear", "start": 20, "end": 5})"),
               "fog.end: must be greater than start (20), got 5");
  EXPECT_ERROR(with(R"("fog": {"end": 2})"), "fog.end: must be greater than start (5), got 2");
  // exp and exp2 read neither key, so their order is free.
  EXPECT_EQ(scene_from(with(R"("fog": {"mode": "exp", "start": 20, "end": 5})")).fog.mode,
            FogMode::exp);
  EXPECT_ERROR(with(R"("lights": [{"color": [1, 1, 1]}])"),
               "lights[0]: a light needs a type (ambient, directional, point, spot)");
  EXPECT_ERROR(with(R"("lights": [{"type": "area"}])"),
               "lights[0].type: unknown light type \"area\" (ambient, directional, point, spot)");
  EXPECT_ERROR(with(R"("lights": [{"type": "directional"}])"),
               "lights[0]: a directional light needs a direction");
  EXPECT_ERROR(with(R"("lights": [{"type": "directional", "direction": [0, 0, 0]}])"),
               "lights[0].direction: must not be the zero vector");
  EXPECT_ERROR(with(R"("lights": [{"type": "point"}])"),
               "lights[0]: a point light needs a position");
  EXPECT_ERROR(with(R"("lights": [{"type": "spot", "position": [0, 0, 0]}])"),
               "lights[0]: a spot light needs a direction");
  EXPECT_ERROR(
      with(
          R"("lights": [{"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0], "cutoff": 95}])"),
      "lights[0].cutoff: must be in (0, 90], got 95");
  EXPECT_ERROR(
      with(
          R"("lights": [{"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0], "cutoff": 0}])"),
      "lights[0].cutoff: must be in (0, 90], got 0");
  // One message on either side of the range, and for a value just outside it.
  EXPECT_ERROR(
      with(
          R"("lights": [{"type": "spot", "position": [0, 0, 0], "direction": [0, -1, 0], "cutoff": -5}])"),
      "lights[0].cutoff: must be in (0, 90], got -5");
  EXPECT_ERROR(with(R"("lights": [{"type": "point", "position": [0, 0, 0], "intensity": -1}])"),
               "lights[0].intensity: must be >= 0, got -1");
  EXPECT_ERROR(
      with(R"("lights": [{"type": "point", "position": [0, 0, 0], "attenuation": [0, 0, 0]}])"),
      "lights[0].attenuation: coefficients must not all be 0");
  EXPECT_ERROR(
      with(R"("lights": [{"type": "point", "position": [0, 0, 0], "shadow": {"filter": "vsm"}}])"),
      "lights[0].shadow.filter: must be \"none\" or \"pcf\"");
  EXPECT_ERROR(R"({"materials": {"m": {"model": "oren-nayar"}}, "objects": []})",
               "materials.m.model: unknown model \"oren-nayar\" (lambert, phong, blinn-phong, "
               "cook-torrance)");
  EXPECT_ERROR(R"({"materials": {"m": {"preset": "wood"}}, "objects": []})",
               "materials.m.preset: must be \"metal\" or \"plastic\"");
  EXPECT_ERROR(R"({"materials": {"m": {"color": [1, 0, 0]}}, "objects": []})",
               "materials.m.color: only meaningful with a preset");
  EXPECT_ERROR(R"({"materials": {"m": {"shininess": 2000}}, "objects": []})",
               "materials.m.shininess: must be in [0, 1000], got 2000");
  EXPECT_ERROR(R"({"materials": {"m": {"kd": [1, 1, 1e999]}}, "objects": []})",
               "line 1, column 35: invalid JSON: number out of range");
  EXPECT_ERROR(R"({"materials": {"m": {"kd": [1, 1, 1e300]}}, "objects": []})",
               "materials.m.kd[2]: number out of range");
  EXPECT_ERROR(R"({"objects": [{"primitive": "cube", "material": "nope"}]})",
               "objects[0].material: no material named \"nope\"");
  EXPECT_ERROR(
      R"({"objects": [{"primitive": "cone"}]})",
      "objects[0].primitive: unknown primitive \"cone\" (sphere, cube, plane, torus, cylinder)");
  EXPECT_ERROR(R"({"objects": [{}]})", "objects[0]: an object needs \"mesh\" or \"primitive\"");
  EXPECT_ERROR(R"({"objects": [{"primitive": "sphere", "segments": 2}]})",
               "objects[0].segments: must be an integer in [3, 4096]");
  EXPECT_ERROR(R"({"objects": [{"primitive": "sphere", "radius": 0}]})",
               "objects[0].radius: must be > 0");
  EXPECT_ERROR(R"({"objects": [{"primitive": "cube", "transform": {"scale": 0}}]})",
               "objects[0].transform.scale: must not be zero");
  EXPECT_ERROR(R"({"materials": {"m": {"texture": "none.png"}}, "objects": []})",
               "materials.m.texture: ./none.png: cannot open file");
  EXPECT_ERROR(R"({"materials": {"m": {"texture_filter": "aniso"}}, "objects": []})",
               "materials.m.texture_filter: must be \"nearest\", \"bilinear\" or \"trilinear\"");
  EXPECT_ERROR(R"({"materials": {"m": {"distribution": "phong"}}, "objects": []})",
               "materials.m.distribution: must be \"ggx\" or \"beckmann\"");
  EXPECT_ERROR(R"({"lights": [{"type": "spot", "position": [0, 0, 0], "direction": [0, 0, 1],
                               "cutoff": 30, "inner_cutoff": 30}], "objects": []})",
               "lights[0].inner_cutoff: must be less than cutoff");
  EXPECT_ERROR(R"({"lights": [{"type": "point", "position": [0, 0, 0], "range": -1}],
                   "objects": []})",
               "lights[0].range: must be >= 0, got -1");
  EXPECT_ERROR(R"({"materials": {"m": {"texture_wrap": "tile"}}, "objects": []})",
               "materials.m.texture_wrap: must be \"repeat\", \"clamp\" or \"mirror\"");
  EXPECT_ERROR(R"({"objects": [{"mesh": "missing.obj"}]})",
               "objects[0].mesh: cannot open \"./missing.obj\"");
  EXPECT_ERROR(R"({"objects": [{"mesh": "model.fbx"}]})",
               "objects[0].mesh: unsupported format .fbx; illum reads .obj, .gltf, .glb, .ply, "
               ".stl");
  EXPECT_ERROR(R"({"objects": 3})", "objects: expected an array");
  EXPECT_ERROR(R"([1, 2])", "(top level): expected an object, got array");
}

TEST(SceneJson, SyntaxErrorsNameTheLine) {
  std::string e = error_of("{\n  \"objects\": [\n    {\"primitive\": \"cube\",}\n  ]\n}");
  EXPECT_EQ(e.rfind("test.json: line 3, column ", 0), 0u) << e;
  EXPECT_NE(e.find("invalid JSON"), std::string::npos) << e;
  EXPECT_EQ(error_of("").rfind("test.json: line 1, column 1: invalid JSON", 0), 0u) << error_of("");
}
