// glTF 2.0 import beyond geometry: tangents, samplers, KHR_texture_transform,
// cameras, KHR_lights_punctual, specular-glossiness; on Debian's
// assimp-testmodels and on small files written here.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "illum/error.h"
#include "illum/image.h"
#include "illum/scene_loader.h"
#include "scene/gltf_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = fs::path(ILLUM_ASSIMP_MODELS) / "glTF2";

// RFC 4648 base64, for the data URI of a buffer written by a test.
std::string base64(const std::vector<float>& floats) {
  static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string bytes(floats.size() * 4, '\0');
  std::memcpy(bytes.data(), floats.data(), bytes.size());
  std::string out;
  for (std::size_t i = 0; i < bytes.size(); i += 3) {
    uint32_t n = uint32_t(uint8_t(bytes[i])) << 16;
    if (i + 1 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 1])) << 8;
    if (i + 2 < bytes.size()) n |= uint32_t(uint8_t(bytes[i + 2]));
    out += digits[n >> 18 & 63];
    out += digits[n >> 12 & 63];
    out += i + 1 < bytes.size() ? digits[n >> 6 & 63] : '=';
    out += i + 2 < bytes.size() ? digits[n & 63] : '=';
  }
  return out;
}

// One triangle in the x-y plane at node 0, facing +z, with normals and the
// given tangents (4 per vertex) and `extra` spliced into the top-level
// object (cameras, lights, nodes, extensions).
fs::path write_triangle_gltf(const std::string& name, const std::string& nodes,
                             const std::string& extra,
                             std::vector<float> tangents = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1}) {
  std::vector<float> data = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  data.insert(data.end(), tangents.begin(), tangents.end());
  std::string json = R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 120, "uri": "data:application/octet-stream;base64,)" +
                     base64(data) + R"("}],
    "bufferViews": [{"buffer": 0, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                    {"buffer": 0, "byteOffset": 72, "byteLength": 48}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
                   "min": [0, 0, 0], "max": [1, 1, 0]},
                  {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3"},
                  {"bufferView": 2, "componentType": 5126, "count": 3, "type": "VEC4"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0, "NORMAL": 1, "TANGENT": 2}}]}],
    "scenes": [{"nodes": [0)" +
                     (nodes.empty() ? "" : ", " + nodes) + R"(]}],
    )" + extra + "}";
  fs::path path = test::output_dir() / "gltf" / name;
  fs::create_directories(path.parent_path());
  std::ofstream(path) << json;
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(Gltf, TangentsGoToWorldSpaceAndAMirrorFlipsTheirHandedness) {
  // Node 0 swaps x and y (a mirror): the tangent +x goes to +y and the
  // handedness flips.
  fs::path path = write_triangle_gltf(
      "tangents.gltf", "",
      R"("nodes": [{"mesh": 0, "matrix": [0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]}])",
      {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, -1});
  LoadedModel model = load_gltf(path, "t");
  const Mesh& mesh = model.parts.at(0).mesh;
  ASSERT_EQ(mesh.tangents.size(), 3u);
  test::expect_near(mesh.tangents[0].xyz(), {0, 1, 0});
  EXPECT_EQ(mesh.tangents[0].w, -1);
  EXPECT_EQ(mesh.tangents[2].w, 1);
}

TEST(Gltf, TangentsAlongTheNormalAreDroppedForGeneratedOnes) {
  // AnimatedMorphCube's file gives 8 of its 24 tangents parallel to their
  // normals: no frame, so the loader leaves tangents to MikkTSpace.
  LoadedModel model = load_gltf(
      kModels / "glTF-Sample-Models/AnimatedMorphCube-glTF/AnimatedMorphCube.gltf", "cube");
  ASSERT_FALSE(model.parts.empty());
  EXPECT_TRUE(model.parts[0].mesh.tangents.empty());
  fs::path path = write_triangle_gltf("parallel.gltf", "", R"("nodes": [{"mesh": 0}])",
                                      {0, 0, 1, 1, 1, 0, 0, 1, 1, 0, 0, 1});
  EXPECT_TRUE(load_gltf(path, "p").parts.at(0).mesh.tangents.empty());
}

TEST(Gltf, SamplersMapToFiltersAndPerAxisWraps) {
  // BoxTextured: NEAREST_MIPMAP_LINEAR, wrapS mirrored, wrapT clamp.
  LoadedModel box = load_gltf(kModels / "BoxTextured-glTF/BoxTextured.gltf", "box");
  const Sampler& s = box.materials.at(0).texture.sampler;
  EXPECT_EQ(s.filter, TextureFilter::trilinear);
  EXPECT_EQ(s.wrap_u, WrapMode::mirror);
  EXPECT_EQ(s.wrap_v, WrapMode::clamp);
  // TextureTransformTest: LINEAR without mip-maps, clamp both ways.
  LoadedModel arrows =
      load_gltf(kModels / "textureTransform/TextureTransformTest.gltf", "transforms");
  const Sampler& t = arrows.materials.at(0).texture.sampler;
  EXPECT_EQ(t.filter, TextureFilter::bilinear);
  EXPECT_EQ(t.wrap_u, WrapMode::clamp);
  EXPECT_EQ(t.wrap_v, WrapMode::clamp);
}

TEST(Gltf, TextureTransformFollowsTheExtensionInGltfUvSpace) {
  LoadedModel model =
      load_gltf(kModels / "textureTransform/TextureTransformTest.gltf", "transforms");
  // The extension's formula in glTF's uv space (v down), written out here;
  // illum's uv is (u, 1 - v).
  auto expected = [](Vec2 uv_illum, double ox, double oy, double r, double sx, double sy) {
    double u = uv_illum.x, v = 1 - uv_illum.y;
    double su = u * sx, sv = v * sy;
    double ru = std::cos(r) * su + std::sin(r) * sv, rv = -std::sin(r) * su + std::cos(r) * sv;
    return Vec2{float(ru + ox), float(1 - (rv + oy))};
  };
  struct Case {
    std::string name;
    double ox, oy, r, sx, sy;
  };
  std::vector<Case> cases = {{"Offset U", 0.5, 0, 0, 1, 1},
                             {"Offset V", 0, 0.5, 0, 1, 1},
                             {"Rotation", 0, 0, 0.39269908169872414, 1, 1},
                             {"Scale", 0, 0, 0, 1.5, 1.5},
                             {"All", -0.2, -0.1, 0.3, 1.5, 1.5}};
  for (const Case& c : cases) {
    const Material* m = nullptr;
    for (const Material& candidate : model.materials)
      if (candidate.name == c.name) m = &candidate;
    ASSERT_NE(m, nullptr) << c.name;
    for (Vec2 uv : {Vec2{0, 0}, Vec2{1, 0}, Vec2{0.3f, 0.8f}, Vec2{1, 1}}) {
      Vec2 got = m->texture.transform.apply(uv), want = expected(uv, c.ox, c.oy, c.r, c.sx, c.sy);
      EXPECT_NEAR(got.x, want.x, 1e-5) << c.name;
      EXPECT_NEAR(got.y, want.y, 1e-5) << c.name;
    }
  }
}

// Spec, "Additions: framing a model": a glTF camera is used only when asked for.
TEST(Gltf, AModelsOwnCameraIsUsedOnlyWhenAskedFor) {
  const fs::path path = kModels / "cameras/Cameras.gltf";
  Scene framed = model_scene(path);
  EXPECT_FALSE(framed.camera);
  EXPECT_FLOAT_EQ(framed.framing.azimuth, 30);
  EXPECT_FLOAT_EQ(framed.framing.elevation, 20);
  // Cameras.gltf: node 1 holds camera 0 (perspective, yfov 0.7) at (0.5, 0.5, 3).
  ModelView view;
  view.camera = "0";
  Scene scene = model_scene(path, {}, view);
  ASSERT_TRUE(scene.camera);
  test::expect_near(scene.camera->position, {0.5f, 0.5f, 3});
  test::expect_near(scene.camera->target, {0.5f, 0.5f, 2});
  test::expect_near(scene.camera->up, {0, 1, 0});
  EXPECT_NEAR(scene.camera->fov_y, 0.7 * 180 / kPi, 1e-4);
  EXPECT_NEAR(scene.camera->near, 0.01, 1e-6);
  EXPECT_NEAR(scene.camera->far, 100, 1e-4);
  // Camera 1 is orthographic, which illum does not render; there is no 2.
  view.camera = "1";
  std::string ortho = error_of([&] { model_scene(path, {}, view); });
  EXPECT_NE(ortho.find("nodes[2].camera"), std::string::npos) << ortho;
  EXPECT_NE(ortho.find("orthographic"), std::string::npos) << ortho;
  view.camera = "2";
  EXPECT_EQ(error_of([&] { model_scene(path, {}, view); }),
            path.string() + ": no camera 2; its cameras are 0 (perspective), 1 (orthographic)");
}

// A camera is also found by its name, then by its node's, as three.js names them.
TEST(Gltf, ACameraIsFoundByItsNameOrItsNodes) {
  fs::path path = write_triangle_gltf("named_cameras.gltf", "1, 2",
                                      R"("cameras": [
      {"type": "perspective", "name": "wide", "perspective": {"yfov": 1.2, "znear": 0.1}},
      {"type": "perspective", "perspective": {"yfov": 0.4, "znear": 0.1}}],
    "nodes": [{"mesh": 0}, {"translation": [0, 0, 4], "camera": 0},
      {"name": "closeup", "translation": [0, 0, 9], "camera": 1}])");
  ModelView view;
  view.camera = "wide";
  EXPECT_NEAR(model_scene(path, {}, view).camera->fov_y, 1.2 * 180 / kPi, 1e-4);
  view.camera = "closeup";
  test::expect_near(model_scene(path, {}, view).camera->position, {0, 0, 9});
  view.camera = "none";
  EXPECT_EQ(error_of([&] { model_scene(path, {}, view); }),
            path.string() +
                ": no camera named \"none\"; its cameras are 0 \"wide\" (perspective), 1 "
                "(perspective)");
}

TEST(Gltf, PunctualLightsBecomeTheSpecsLights) {
  fs::path path = write_triangle_gltf("lights.gltf", "1, 2, 3",
                                      R"("extensionsUsed": ["KHR_lights_punctual"],
    "extensions": {"KHR_lights_punctual": {"lights": [
      {"type": "directional", "color": [1, 0.5, 0.25], "intensity": 2},
      {"type": "point", "intensity": 3, "range": 10},
      {"type": "spot", "intensity": 4, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.5}}]}},
    "nodes": [{"mesh": 0},
      {"rotation": [-0.7071068, 0, 0, 0.7071068],
       "extensions": {"KHR_lights_punctual": {"light": 0}}},
      {"translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 1}}},
      {"translation": [0, 0, 5], "extensions": {"KHR_lights_punctual": {"light": 2}}}])");
  Scene scene = model_scene(path);
  ASSERT_TRUE(scene.lights);
  ASSERT_EQ(scene.lights->size(), 3u);
  // Directional: the node's -z turned -90 degrees about x points down -y;
  // the light comes from +y.
  const auto& sun = std::get<DirectionalLight>((*scene.lights)[0].kind);
  test::expect_near(sun.to_light, {0, 1, 0}, 1e-5f);
  test::expect_near(sun.radiance, {2, 1, 0.5f});
  const auto& bulb = std::get<PointLight>((*scene.lights)[1].kind);
  test::expect_near(bulb.position, {1, 2, 3});
  // Inverse square with the range window: 3 / d^2 (1 - (d / 10)^4).
  EXPECT_NEAR(bulb.attenuation.factor(2) * 3, 3.0 / 4 * (1 - std::pow(0.2, 4)), 1e-6);
  EXPECT_EQ(bulb.attenuation.factor(10), 0);
  EXPECT_EQ(bulb.attenuation.factor(12), 0);
  const auto& spot = std::get<SpotLight>((*scene.lights)[2].kind);
  test::expect_near(spot.axis, {0, 0, -1});
  // KHR_lights_punctual's smooth edge: full inside the inner cone, 0 outside
  // the outer, t^2 between (t linear in the cosine).
  EXPECT_FLOAT_EQ(spot.falloff(std::cos(0.1f)), 1);
  EXPECT_FLOAT_EQ(spot.falloff(std::cos(0.6f)), 0);
  float c = std::cos(0.35f);
  float t = (c - std::cos(0.5f)) / (std::cos(0.2f) - std::cos(0.5f));
  EXPECT_NEAR(spot.falloff(c), t * t, 1e-5);
}

TEST(Gltf, UnknownLightTypesAndBadConesFailWithTheirPath) {
  fs::path path = write_triangle_gltf("bad_light.gltf", "1",
                                      R"("extensions": {"KHR_lights_punctual": {"lights": [
      {"type": "spot", "spot": {"innerConeAngle": 0.6, "outerConeAngle": 0.5}}]}},
    "nodes": [{"mesh": 0}, {"extensions": {"KHR_lights_punctual": {"light": 0}}}])");
  try {
    model_scene(path);
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nodes[1].extensions.KHR_lights_punctual.light: spot "
                                         "cones need 0 <= innerConeAngle < outerConeAngle"),
              std::string::npos)
        << e.what();
  }
}

TEST(Gltf, SpecularGlossinessConvertsToMetallicRoughness) {
  // specular 0.2 grey, glossiness 1, white diffuse (its texture aside):
  // the published conversion, worked out here: a = 0.04,
  // b = 1 * (1 - 0.2) / 0.96 + 0.2 - 0.08, c = 0.04 - 0.2, metallic the
  // positive root of a m^2 + b m + c.
  LoadedModel model =
      load_gltf(kModels / "BoxTextured-glTF-pbrSpecularGlossiness/BoxTextured.gltf", "sg");
  const Material& m = model.materials.at(0);
  const auto& ct = std::get<CookTorrance>(m.brdf);
  double a = 0.04, b = 0.8 / 0.96 + 0.2 - 0.08, c = 0.04 - 0.2;
  double metallic = (-b + std::sqrt(b * b - 4 * a * c)) / (2 * a);
  EXPECT_NEAR(ct.metallic, metallic, 1e-5);
  EXPECT_NEAR(ct.alpha, 1e-3, 1e-9);  // roughness 0, alpha at its floor
  EXPECT_TRUE(m.texture);
}

TEST(Gltf, MetallicTextureTintsTheHighlightPerPixel) {
  // A metal's highlight takes the base-colour texel's colour under Phong
  // shading (F0 = base colour): a red texel on a white metal gives a red
  // highlight, where a texel scaling only the diffuse part would leave it white.
  fs::path dir = test::output_dir() / "gltf";
  Scene scene = test::scene_from(R"({"image": {"width": 64, "height": 64},
    "camera": {"position": [0, 3, 0.001], "target": [0, 0, 0]},
    "ambient": [0, 0, 0],
    "lights": [{"type": "directional", "direction": [0, -1, 0]}],
    "materials": {"m": {"model": "cook-torrance", "base_color": [1, 1, 1], "metallic": 1,
                         "roughness": 0.3}},
    "objects": [{"primitive": "plane", "material": "m", "transform": {"scale": 4}}]})");
  auto red = std::make_shared<Texture>(1, 1, std::vector<Rgb>{{1, 0, 0}});
  scene.materials.back().texture.image = red;
  LinearImage image = test::render(scene);
  Rgb centre = image.at(32, 32);
  EXPECT_GT(centre.x, 0.2f);
  EXPECT_LT(centre.y, 1e-4f);
  EXPECT_LT(centre.z, 1e-4f);
}

TEST(Gltf, MapsReadTheirOwnTextureCoordinateSets) {
  // boxTexcoords: the base colour reads TEXCOORD_0, the metallic-roughness
  // map TEXCOORD_1, which lands in the mesh's second set.
  LoadedModel model = load_gltf(kModels / "BoxTexcoords-glTF/boxTexcoords.gltf", "box");
  const Material& m = model.materials.at(0);
  EXPECT_EQ(m.texture.uv_set, 0);
  EXPECT_EQ(m.metallic_roughness.uv_set, 1);
  const Mesh& mesh = model.parts.at(0).mesh;
  ASSERT_EQ(mesh.uvs1.size(), mesh.positions.size());
  bool differ = false;
  for (std::size_t i = 0; i < mesh.uvs.size(); ++i)
    differ |= mesh.uvs[i].x != mesh.uvs1[i].x || mesh.uvs[i].y != mesh.uvs1[i].y;
  EXPECT_TRUE(differ);
}

TEST(Gltf, AMissingSecondSetReadsAsZero) {
  // A map that reads set 1 of a mesh with only set 0 finds (0, 0) at every
  // pixel, as glTF's default for a missing attribute: one texel's colour.
  // With vertex colours the mesh keeps its extra varyings, without them it
  // has none: both paths of the fragment stage.
  Scene scene = test::scene_from(R"({"image": {"width": 40, "height": 30},
    "ambient": [1, 1, 1],
    "camera": {"position": [0, 2, 2], "target": [0, 0, 0]},
    "lights": [],
    "materials": {"m": {"model": "lambert", "kd": [0, 0, 0], "ka": [1, 1, 1]}},
    "objects": [{"primitive": "plane", "material": "m", "transform": {"scale": 2}}]})");
  std::vector<Rgb> ramp;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) ramp.push_back({float(i) / 8, float(j) / 8, 0.5f});
  TextureMap& map = scene.materials.back().texture;
  map.image = std::make_shared<Texture>(8, 8, ramp);
  map.sampler.filter = TextureFilter::nearest;
  map.uv_set = 1;
  const Rgb corner = map.image->sample({0, 0}, 0, map.sampler);
  for (bool colours : {false, true}) {
    auto mesh = std::make_shared<Mesh>(*scene.instances[0].mesh);
    ASSERT_TRUE(mesh->uvs1.empty());
    if (colours) mesh->colors.assign(mesh->positions.size(), Rgb{1, 1, 1});
    scene.instances[0].mesh = mesh;
    LinearImage image = test::render(scene);
    int covered = 0;
    for (const Rgb& p : image.pixels) {
      if (p == scene.image.background) continue;
      ++covered;
      ASSERT_NEAR(p.x, corner.x, 1e-6f) << colours;
      ASSERT_NEAR(p.y, corner.y, 1e-6f) << colours;
    }
    EXPECT_GT(covered, 200) << colours;
  }
}

TEST(Gltf, ASecondSetIsSampledWhereTheMapSaysSo) {
  // A textured plane whose map reads set 1 renders as the same plane with
  // set 1 moved into set 0.
  Scene scene = test::scene_from(R"({"image": {"width": 40, "height": 30},
    "camera": {"position": [0, 2, 2], "target": [0, 0, 0]},
    "materials": {"m": {"model": "lambert", "kd": [1, 1, 1]}},
    "objects": [{"primitive": "plane", "material": "m", "transform": {"scale": 2}}]})");
  std::vector<Rgb> checker;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i)
      checker.push_back((i + j) % 2 ? Rgb{1, 0.2f, 0.1f} : Rgb{0.1f, 0.3f, 1});
  scene.materials.back().texture.image = std::make_shared<Texture>(8, 8, checker);
  Scene moved = scene;
  auto two_sets = std::make_shared<Mesh>(*scene.instances[0].mesh);
  two_sets->uvs1 = two_sets->uvs;
  for (Vec2& uv : two_sets->uvs1) uv = {uv.y * 0.7f + 0.1f, uv.x * 1.3f};
  auto one_set = std::make_shared<Mesh>(*two_sets);
  one_set->uvs = two_sets->uvs1;
  one_set->uvs1.clear();
  scene.instances[0].mesh = two_sets;
  scene.materials.back().texture.uv_set = 1;
  moved.instances[0].mesh = one_set;
  LinearImage a = test::render(scene), b = test::render(moved), c;
  float worst = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      Rgb d = a.at(x, y) - b.at(x, y);
      worst = std::max({worst, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
    }
  EXPECT_LT(worst, 1e-6f);
  // And set 0 gives another picture: the test can fail.
  scene.materials.back().texture.uv_set = 0;
  c = test::render(scene);
  float changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x)
      changed = std::max(changed, std::abs((a.at(x, y) - c.at(x, y)).x));
  EXPECT_GT(changed, 0.1f);
}

TEST(VertexColors, ScaleTheDiffuseColourInEveryShadingModel) {
  // Uniform vertex colours c on a white Lambert plane give the image of k_d =
  // k_a = c (GL_COLOR_MATERIAL with GL_AMBIENT_AND_DIFFUSE).
  auto scene_with = [](const char* kd) {
    return test::scene_from(std::string(R"({"image": {"width": 48, "height": 32},
      "camera": {"position": [0, 2, 2], "target": [0, 0, 0]},
      "lights": [{"type": "point", "position": [0.5, 1, 0.5]}],
      "materials": {"m": {"model": "lambert", "kd": )") +
                            kd + R"(}},
      "objects": [{"primitive": "plane", "material": "m", "transform": {"scale": 2}}]})");
  };
  for (const char* shading : {"flat", "gouraud", "phong"}) {
    Scene colored = scene_with("[1, 1, 1]"), reference = scene_with("[1, 0.5, 0.25]");
    colored.shading = reference.shading = shading == std::string("flat") ? ShadingModel::flat
                                          : shading == std::string("gouraud")
                                              ? ShadingModel::gouraud
                                              : ShadingModel::phong;
    reference.materials.back().ka = {1, 0.5f, 0.25f};
    auto mesh = std::make_shared<Mesh>(*colored.instances[0].mesh);
    mesh->colors.assign(mesh->positions.size(), {1, 0.5f, 0.25f});
    colored.instances[0].mesh = mesh;
    LinearImage a = test::render(colored), b = test::render(reference);
    float worst = 0, sum = 0;
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x) {
        Rgb d = a.at(x, y) - b.at(x, y);
        worst = std::max({worst, std::abs(d.x), std::abs(d.y), std::abs(d.z)});
        sum += b.at(x, y).y;
      }
    EXPECT_LT(worst, 1e-5f) << shading;
    EXPECT_GT(sum, 10) << shading;  // the plane is lit and in view
  }
}

std::string gltf_error(const fs::path& path) {
  try {
    path.extension() == ".glb" ? load_glb(path, path.filename().string())
                               : load_gltf(path, path.filename().string());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// write_triangle_gltf's triangle with material 0 given by `material`.
fs::path write_material_gltf(const std::string& name, const std::string& material,
                             const std::string& extra = "") {
  fs::path path = write_triangle_gltf(
      name, "", R"("nodes": [{"mesh": 0}], "materials": [)" + material + "]" + extra);
  std::ifstream in(path);
  std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  json.replace(json.find(R"("attributes")"), 0, R"("material": 0, )");
  std::ofstream(path) << json;
  return path;
}

TEST(Gltf, ARequiredExtensionIllumDoesNotReadIsRefusedByName) {
  auto requiring = [](const std::string& name, const std::string& extension) {
    return write_triangle_gltf(name, "",
                               R"("nodes": [{"mesh": 0}], "extensionsUsed": [")" + extension +
                                   R"("], "extensionsRequired": ["KHR_texture_transform", ")" +
                                   extension + R"("])");
  };
  EXPECT_EQ(gltf_error(requiring("basisu.gltf", "KHR_texture_basisu")),
            "basisu.gltf: extensionsRequired[1]: the file requires the extension "
            "KHR_texture_basisu, which illum does not read (Basis Universal (KTX2) textures are "
            "not decoded)");
  EXPECT_EQ(gltf_error(requiring("webp.gltf", "EXT_texture_webp")),
            "webp.gltf: extensionsRequired[1]: the file requires the extension EXT_texture_webp, "
            "which illum does not read (WebP textures are not decoded)");
  EXPECT_EQ(gltf_error(requiring("unknown.gltf", "VENDOR_made_up")),
            "unknown.gltf: extensionsRequired[1]: the file requires the extension "
            "VENDOR_made_up, which illum does not read (illum does not implement it)");
  // Extensions illum reads may be required.
  EXPECT_EQ(gltf_error(requiring("requires_lights.gltf", "KHR_lights_punctual")), "(no error)");
  // The two compressions are decoded (test_gltf_compression.cpp): a file
  // may require them and compress nothing.
  EXPECT_EQ(gltf_error(requiring("requires_meshopt.gltf", "EXT_meshopt_compression")),
            "(no error)");
  EXPECT_EQ(gltf_error(requiring("requires_draco.gltf", "KHR_draco_mesh_compression")),
            "(no error)");
}

// Found by fuzz_gltf: tinygltf's message quoted the file, whose text said
// "std::bad_alloc", and that was taken for memory running out (exit 4).
TEST(Gltf, AFileThatSaysBadAllocIsStillTheFilesFault) {
  fs::path path = test::output_dir() / "gltf" / "says-bad-alloc.gltf";
  fs::create_directories(path.parent_path());
  // The NUL makes nlohmann's error quote the string it was reading.
  std::ofstream(path, std::ios::binary)
      << std::string(R"({"asset": {"version": "2.0std::bad_alloc)") + '\0' + R"("}, "scene": 0})";
  std::string message;
  EXPECT_NO_THROW(message = error_of([&] { load_gltf(path, "says-bad-alloc.gltf"); }));
  EXPECT_EQ(message.rfind("says-bad-alloc.gltf: ", 0), 0u) << message;
}

TEST(Gltf, Version1IsRefusedSayingWhichVersionIsRead) {
  const fs::path v1 = fs::path(ILLUM_ASSIMP_MODELS) / "glTF";
  const std::string message = "asset.version: glTF 1.0 is not supported; illum reads glTF 2.0";
  // asset.version "1.0"; the number 1 (tinygltf refuses it first); binary glTF version 1.
  EXPECT_EQ(gltf_error(v1 / "BoxTextured-glTF/BoxTextured.gltf"), "BoxTextured.gltf: " + message);
  EXPECT_EQ(gltf_error(v1 / "CesiumMilkTruck/CesiumMilkTruck.gltf"),
            "CesiumMilkTruck.gltf: " + message);
  EXPECT_EQ(gltf_error(v1 / "BoxTextured-glTF-Binary/BoxTextured.glb"),
            "BoxTextured.glb: " + message);
}

TEST(Gltf, AMissingImageFileIsNamedAsLookedFor) {
  fs::path path = write_material_gltf(
      "missing-image.gltf", R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})",
      R"(, "images": [{"uri": "no%20such.png"}], "textures": [{"source": 0}])");
  EXPECT_EQ(gltf_error(path), "missing-image.gltf: materials[0].baseColorTexture: image 0's file " +
                                  (path.parent_path() / "no such.png").string() + " is missing");
}

// Three texture-coordinate sets in one material: the base colour reads
// TEXCOORD_0, the emission TEXCOORD_1 and `third` names what reads
// TEXCOORD_2. The triangle has no TEXCOORD attributes; only the slots matter.
fs::path write_three_set_gltf(const std::string& name, const std::string& third) {
  fs::path dir = test::output_dir() / "gltf";
  fs::create_directories(dir);
  write_png(dir / "grey.png", Image8{1, 1, {128, 128, 128}});
  return write_material_gltf(name,
                             R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}},
      "emissiveFactor": [1, 1, 1], "emissiveTexture": {"index": 0, "texCoord": 1}, )" +
                                 third + "}",
                             R"(, "images": [{"uri": "grey.png"}, {"uri": "absent.png"}],
      "textures": [{"source": 0}, {"source": 1}])");
}

TEST(Gltf, AnOcclusionMapOnAThirdSetIsDroppedAndTheModelLoads) {
  // Occlusion is carried, not drawn: on a set beyond the two a mesh keeps,
  // it is dropped before its image (here a missing file) is read.
  fs::path path = write_three_set_gltf("three-sets-occlusion.gltf",
                                       R"("occlusionTexture": {"index": 1, "texCoord": 2})");
  LoadedModel model = load_gltf(path, "three");
  const Material& m = model.materials.at(0);
  EXPECT_EQ(m.texture.uv_set, 0);
  ASSERT_TRUE(m.emission_map);
  EXPECT_EQ(m.emission_map.uv_set, 1);
  EXPECT_FALSE(m.occlusion_map);
  // On a set the drawn maps already hold, it is kept.
  path = write_three_set_gltf("two-sets-occlusion.gltf",
                              R"("occlusionTexture": {"index": 0, "texCoord": 1})");
  const Material kept = load_gltf(path, "two").materials.at(0);
  ASSERT_TRUE(kept.occlusion_map);
  EXPECT_EQ(kept.occlusion_map.uv_set, 1);
}

TEST(Gltf, ADrawnMapOnAThirdSetIsStillRefused) {
  // The normal map (read before the emission) takes the second slot with
  // TEXCOORD_2, so the emission's TEXCOORD_1 finds none: both are drawn.
  fs::path path = write_three_set_gltf("three-sets-normal.gltf",
                                       R"("normalTexture": {"index": 0, "texCoord": 2})");
  EXPECT_EQ(gltf_error(path),
            "three-sets-normal.gltf: materials[0].emissiveTexture.texCoord: a material's maps may "
            "read at most two texture-coordinate sets");
}

TEST(Gltf, SparseValuesReplaceElementsOfAnAccessorWithoutABufferView) {
  // POSITION has no buffer view (zeros, glTF 2.0 3.6.2.4) but three sparse
  // values: the triangle (0,0,0) (1,0,0) (0,1,0) in bytes 0-36, replacing
  // elements 0, 1, 2 (uint16, bytes 36-42).
  std::vector<float> data = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  data.push_back(std::bit_cast<float>(uint32_t(0) | uint32_t(1) << 16));
  data.push_back(std::bit_cast<float>(uint32_t(2)));
  auto write = [&](int sparse_count) {
    fs::path path = test::output_dir() / "gltf" / "sparse.gltf";
    fs::create_directories(path.parent_path());
    std::ofstream(path) << R"({"asset": {"version": "2.0"},
      "buffers": [{"byteLength": 44, "uri": "data:application/octet-stream;base64,)" +
                               base64(data) + R"("}],
      "bufferViews": [{"buffer": 0, "byteLength": 36},
                      {"buffer": 0, "byteOffset": 36, "byteLength": 6}],
      "accessors": [{"componentType": 5126, "count": 3, "type": "VEC3",
                     "sparse": {"count": )" +
                               std::to_string(sparse_count) +
                               R"(, "indices": {"bufferView": 1, "componentType": 5123},
                                "values": {"bufferView": 0}}}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
    return path;
  };
  LoadedModel model = load_gltf(write(3), "sparse.gltf");
  ASSERT_EQ(model.parts.size(), 1u);
  const Mesh& mesh = model.parts[0].mesh;
  ASSERT_EQ(mesh.positions.size(), 3u);
  test::expect_near(mesh.positions[1], {1, 0, 0});
  test::expect_near(mesh.positions[2], {0, 1, 0});
  // More sparse values than elements is an error at its path.
  EXPECT_EQ(gltf_error(write(4)),
            "sparse.gltf: meshes[0].primitives[0].attributes.POSITION.sparse.count: exceeds the "
            "accessor's count");
}

TEST(Gltf, EmissionAndAlphaArriveInTheMaterial) {
  fs::path path = write_material_gltf("emissive.gltf", R"({
      "emissiveFactor": [0.5, 0.25, 1],
      "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}},
      "pbrMetallicRoughness": {"baseColorFactor": [1, 1, 1, 0.3]},
      "alphaMode": "MASK", "alphaCutoff": 0.125})");
  LoadedModel model = load_gltf(path, "emissive.gltf");
  const Material& m = model.materials.at(0);
  test::expect_near(m.emission, {2, 1, 4});
  EXPECT_FLOAT_EQ(m.opacity, 0.3f);
  EXPECT_EQ(m.alpha_mode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(m.alpha_cutoff, 0.125f);
  // Defaults: opaque, cutoff 0.5, no emission.
  LoadedModel plain = load_gltf(write_material_gltf("plain.gltf", "{}"), "plain.gltf");
  EXPECT_EQ(plain.materials.at(0).alpha_mode, AlphaMode::opaque);
  EXPECT_FLOAT_EQ(plain.materials.at(0).alpha_cutoff, 0.5f);
  EXPECT_FLOAT_EQ(plain.materials.at(0).opacity, 1);
  test::expect_near(plain.materials.at(0).emission, {0, 0, 0});
  EXPECT_EQ(gltf_error(write_material_gltf("clear.gltf", R"({"alphaMode": "CLEAR"})")),
            "clear.gltf: materials[0].alphaMode: must be \"OPAQUE\", \"MASK\" or \"BLEND\"");
}

// One triangle (indices 0, 1, 2) of `vertices` zero vertices (an accessor
// without a buffer), at each leaf of `levels` levels of nodes that name their
// child twice: 2^levels instances.
fs::path write_vertex_heavy_gltf(const std::string& name, int vertices, int levels) {
  std::string nodes;
  for (int i = 0; i < levels; ++i)
    nodes += "{\"children\": [" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]}, ";
  fs::path path = test::output_dir() / "gltf" / name;
  fs::create_directories(path.parent_path());
  // The indices 0, 1, 2 as unsigned bytes: "AAEC" in base64.
  std::ofstream(path) << R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 3, "uri": "data:application/octet-stream;base64,AAEC"}],
    "bufferViews": [{"buffer": 0, "byteLength": 3}],
    "accessors": [{"componentType": 5126, "count": )"
                      << vertices << R"(, "type": "VEC3"},
                  {"bufferView": 0, "componentType": 5121, "count": 3, "type": "SCALAR"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "indices": 1}]}],
    "nodes": [)" << nodes
                      << R"({"mesh": 0}], "scenes": [{"nodes": [0]}]})";
  return path;
}

// Each instance bakes all of its mesh's vertices, however few triangles use
// them: the budget is charged for the vertices (fuzz_gltf_instancing found
// 16 instances of one triangle taking 1.5 GiB under a 64 MiB budget).
TEST(Gltf, EveryInstancesVerticesAreChargedBeforeTheyAreMade) {
  fs::path heavy = write_vertex_heavy_gltf("vertex_heavy.gltf", 1 << 22, 4);
  MemoryLedger budget(std::uint64_t(64) << 20);
  ModelLoadContext context;
  context.memory = &budget;
  try {
    load_gltf(heavy, "vertex_heavy.gltf", context);
    ADD_FAILURE() << "16 instances of 4194304 vertices loaded under 64 MiB";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("the meshes of the model's 31 instances needs 1.5 GiB"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(budget.used(), 0u);  // refused before anything was made

  // Admitted, the charge covers what the meshes take.
  fs::path light = write_vertex_heavy_gltf("vertex_light.gltf", 1000, 3);
  MemoryLedger ledger(kNoMemoryLimit);
  context.memory = &ledger;
  LoadedModel model = load_gltf(light, "vertex_light.gltf", context);
  ASSERT_EQ(model.parts.size(), 8u);
  std::uint64_t made = 0;
  for (const LoadedModel::Part& part : model.parts) made += mesh_bytes(part.mesh);
  EXPECT_GE(ledger.used(), made);
  EXPECT_GT(made, 8u * 1000u * sizeof(Vec3));  // every vertex of every instance
}

}  // namespace
}  // namespace illum
