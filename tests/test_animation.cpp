// The `animation` block (spec, "Additions: animation"): interpolation
// against values worked by hand, every target moving what it names, the
// frames sharing the loaded meshes, and errors that name the track.
#include <gtest/gtest.h>

#include "illum/animation.h"
#include "illum/error.h"
#include "scene/animation.h"
#include "test_support.h"

using namespace illum;
using test::error_of;
using test::scene_from;

namespace {

std::vector<AnimationKey> keys_1d(std::initializer_list<std::pair<float, float>> keys) {
  std::vector<AnimationKey> out;
  for (auto [t, v] : keys) out.push_back({t, {v, v, v}});
  return out;
}

float at(const std::vector<AnimationKey>& keys, Interpolation i, float t) {
  return interpolate(keys, i, t)[0];
}

// A scene of two objects, two lights (the first ambient) and a material,
// with `tracks` (JSON text of the tracks array) at 10 frames a second.
std::string animated(const std::string& tracks, const std::string& extra = "") {
  return R"({"camera": {"position": [0, 0, 5]},
    "ambient": [0.1, 0.1, 0.1],
    "lights": [{"type": "ambient", "intensity": 0.5},
               {"type": "point", "position": [0, 2, 0], "intensity": 1}],
    "materials": {"red": {"kd": [1, 0, 0], "shininess": 10}},
    "objects": [{"primitive": "sphere", "material": "red",
                 "transform": {"translate": [1, 2, 3], "scale": 2}},
                {"primitive": "cube"}],
    "animation": {"frames": 40, "fps": 10, "tracks": )" +
         tracks + "}" + extra + "}";
}

}  // namespace

TEST(Animation, LinearKeysInterpolateAndHoldTheirEnds) {
  auto keys = keys_1d({{1, 2}, {3, 6}, {4, 0}});
  EXPECT_FLOAT_EQ(at(keys, Interpolation::linear, 0), 2);     // before the first key
  EXPECT_FLOAT_EQ(at(keys, Interpolation::linear, 2), 4);     // halfway from 2 to 6
  EXPECT_FLOAT_EQ(at(keys, Interpolation::linear, 3.5f), 3);  // halfway from 6 to 0
  EXPECT_FLOAT_EQ(at(keys, Interpolation::linear, 9), 0);     // after the last
}

TEST(Animation, StepKeysHoldUntilTheNextKey) {
  auto keys = keys_1d({{0, 1}, {1, 5}, {2, 7}});
  EXPECT_FLOAT_EQ(at(keys, Interpolation::step, 0.99f), 1);
  EXPECT_FLOAT_EQ(at(keys, Interpolation::step, 1), 5);
  EXPECT_FLOAT_EQ(at(keys, Interpolation::step, 1.5f), 5);
  EXPECT_FLOAT_EQ(at(keys, Interpolation::step, 2), 7);
}

TEST(Animation, SmoothKeysAreCatmullRomWithOneSidedEndTangents) {
  // Keys (0, 0), (1, 1), (2, 4): tangents m0 = 1 (one-sided), m1 = (4 - 0) / 2 = 2,
  // m2 = 3 (one-sided). At s = 1/2 of a unit segment the Hermite basis is
  // h00 = h01 = 1/2, h10 = 1/8, h11 = -1/8:
  //   [0, 1]: 0/2 + 1/8 * 1 + 1/2 - 1/8 * 2 = 0.375
  //   [1, 2]: 1/2 + 1/8 * 2 + 4/2 - 1/8 * 3 = 2.375
  auto keys = keys_1d({{0, 0}, {1, 1}, {2, 4}});
  EXPECT_FLOAT_EQ(at(keys, Interpolation::smooth, 0.5f), 0.375f);
  EXPECT_FLOAT_EQ(at(keys, Interpolation::smooth, 1.5f), 2.375f);
  EXPECT_FLOAT_EQ(at(keys, Interpolation::smooth, 1), 1);  // through the keys
  // Uneven times: keys (0, 0), (2, 2), (3, 0); m1 = (0 - 0) / 3 = 0, m0 = 1.
  // On [0, 2] at s = 1/4 (t = 0.5): h00 = 27/32, h10 = 9/64, h01 = 5/32,
  // h11 = -3/64, so 9/64 * 2 * 1 + 5/32 * 2 + 0 = 0.59375.
  auto uneven = keys_1d({{0, 0}, {2, 2}, {3, 0}});
  EXPECT_FLOAT_EQ(at(uneven, Interpolation::smooth, 0.5f), 0.59375f);
  // Two keys: both tangents the chord's, a straight line.
  EXPECT_FLOAT_EQ(at(keys_1d({{0, 0}, {2, 4}}), Interpolation::smooth, 0.5f), 1);
}

TEST(Animation, FramesAndRateAreTheBlocks) {
  Scene scene = scene_from(animated("[]"));
  EXPECT_EQ(frame_count(scene), 40);
  EXPECT_FLOAT_EQ(frames_per_second(scene), 10);
  Scene still = scene_from(R"({"objects": [{"primitive": "cube"}]})");
  EXPECT_EQ(frame_count(still), 1);
  EXPECT_EQ(still.animation, nullptr);
}

TEST(Animation, TheCameraMovesAtFrameOverFps) {
  Scene scene = scene_from(animated(R"([
    {"target": "camera.position", "keys": [[0, [0, 0, 5]], [2, [4, 0, 5]]]},
    {"target": "camera.fov_y", "interpolation": "step", "keys": [[0, 45], [1, 30]]}])"));
  Scene f5 = scene_at_frame(scene, 5);  // t = 0.5 s
  test::expect_near(f5.camera->position, {1, 0, 5});
  EXPECT_FLOAT_EQ(f5.camera->fov_y, 45);
  Scene f10 = scene_at_frame(scene, 10);
  test::expect_near(f10.camera->position, {2, 0, 5});
  EXPECT_FLOAT_EQ(f10.camera->fov_y, 30);
  // The base scene is untouched.
  test::expect_near(scene.camera->position, {0, 0, 5});
}

TEST(Animation, LightsMoveTheirKeysAndAnAmbientLightItsColour) {
  Scene scene = scene_from(animated(R"([
    {"target": "lights[1].position", "keys": [[0, [0, 2, 0]], [1, [2, 2, 0]]]},
    {"target": "lights[1].intensity", "keys": [[0, 1], [1, 3]]},
    {"target": "lights[0].intensity", "keys": [[0, 0.5], [1, 1.5]]}])"));
  Scene f = scene_at_frame(scene, 5);
  ASSERT_EQ(f.lights->size(), 1u);
  const auto& point = std::get<PointLight>((*f.lights)[0].kind);
  test::expect_near(point.position, {1, 2, 0});
  test::expect_near(point.radiance, {2, 2, 2});
  // I_a: the top-level 0.1 plus the ambient light's 1.0 at t = 0.5.
  test::expect_near(f.ambient, {1.1f, 1.1f, 1.1f});
  test::expect_near(scene.ambient, {0.6f, 0.6f, 0.6f});
}

TEST(Animation, ObjectTransformsAreRebuiltFromTheirParts) {
  Scene scene = scene_from(animated(R"([
    {"target": "objects[0].transform.rotate", "keys": [[0, [0, 0, 0]], [2, [0, 180, 0]]]}])"));
  Scene f = scene_at_frame(scene, 10);  // t = 1: 90 degrees about y
  // T (1, 2, 3) * Ry(90) * S(2): the object's +x goes to -z, twice as long.
  Vec3 p = f.instances[0].world_from_object.point({1, 0, 0});
  test::expect_near(p, {1, 2, 1}, 1e-5f);
  // The cube does not move; both keep their loaded meshes.
  EXPECT_EQ(f.instances[1].world_from_object.matrix().m,
            scene.instances[1].world_from_object.matrix().m);
  EXPECT_EQ(f.instances[0].mesh.get(), scene.instances[0].mesh.get());
  EXPECT_EQ(f.instances[1].mesh.get(), scene.instances[1].mesh.get());
}

TEST(Animation, MaterialKeysMoveAndTheRestOfTheMaterialStays) {
  Scene scene = scene_from(animated(R"([
    {"target": "materials.red.kd", "keys": [[0, [1, 0, 0]], [1, [0, 0, 1]]]}])"));
  Scene f = scene_at_frame(scene, 5);
  const auto& brdf = std::get<BlinnPhong>(f.materials[1].brdf);
  test::expect_near(brdf.kd, {0.5f, 0, 0.5f});
  EXPECT_FLOAT_EQ(brdf.shininess, 10);
  test::expect_near(f.materials[1].ka, {0.5f, 0, 0.5f});  // ka defaults to kd
  EXPECT_EQ(f.materials[1].name, "red");
}

TEST(Animation, ErrorsNameTheTrack) {
  auto error = [](const std::string& tracks) { return error_of(animated(tracks)); };
  EXPECT_EQ(error(R"([{"target": "camera.position", "keys": [[0, [0, 0, 5]]]},
                      {"target": "lights[1].intensity", "keys": [[0, 1]]},
                      {"target": "lights[3].intensity", "keys": [[0, 1]]}])"),
            "test.json: animation.tracks[2].target: no light 3");
  EXPECT_EQ(error(R"([{"target": "objects[2].transform.translate", "keys": [[0, [0, 0, 0]]]}])"),
            "test.json: animation.tracks[0].target: no object 2");
  EXPECT_EQ(error(R"([{"target": "materials.blue.kd", "keys": [[0, [0, 0, 1]]]}])"),
            "test.json: animation.tracks[0].target: no material named \"blue\"");
  EXPECT_EQ(error(R"([{"target": "materials.red.model", "keys": [[0, 1]]}])"),
            "test.json: animation.tracks[0].target: \"model\" is not a numeric or colour key "
            "of a material");
  EXPECT_EQ(error(R"([{"target": "camera.position", "keys": [[0, 5]]}])"),
            "test.json: animation.tracks[0].keys[0][1]: position takes 3 numbers, not 5");
  EXPECT_EQ(error(R"([{"target": "lights[1].intensity", "keys": [[0, [1, 1, 1]]]}])"),
            "test.json: animation.tracks[0].keys[0][1]: intensity takes a number, not [1,1,1]");
  EXPECT_EQ(error(R"([{"target": "camera.up", "keys": [[1, [0, 1, 0]], [1, [1, 0, 0]]]}])"),
            "test.json: animation.tracks[0].keys[1][0]: key times must increase");
  EXPECT_EQ(error(R"([{"target": "camera.fov_y", "keys": [[0, 200]]}])"),
            "test.json: animation.tracks[0].keys[0][1]: fov_y must be in (0, 180)");
  EXPECT_EQ(error(R"([{"target": "lights[1].direction", "keys": [[0, [0, -1, 0]]]}])"),
            "test.json: animation.tracks[0].keys[0][1]: lights[1].direction: unknown key");
  EXPECT_EQ(error(R"([{"target": "materials.red.shininess", "keys": [[0, 2000]]}])"),
            "test.json: animation.tracks[0].keys[0][1]: materials.red.shininess: must be in "
            "[0, 1000], got 2000");
  EXPECT_EQ(error(R"([{"target": "objects[0].transform.scale", "keys": [[0, -1]]}])"),
            "test.json: animation.tracks[0].keys[0][1]: scale must mirror as the object's own "
            "transform does, or not");
  EXPECT_EQ(error(R"([{"target": "camera.zoom", "keys": [[0, 1]]}])"),
            "test.json: animation.tracks[0].target: the camera has no animated key \"zoom\" "
            "(position, target, up, fov_y)");
  EXPECT_EQ(
      error(
          R"([{"target": "camera.position", "interpolation": "cubic", "keys": [[0, [0, 0, 5]]]}])"),
      "test.json: animation.tracks[0].interpolation: must be \"linear\", \"step\" or "
      "\"smooth\"");
  EXPECT_EQ(error(R"([{"target": "camera.position", "keys": [[0, [0, 0, 5]]], "kyes": 1}])"),
            "test.json: animation.tracks[0].kyes: unknown key");
  EXPECT_EQ(error_of(animated("[]", R"(, "x": 1)")).substr(0, 10), "test.json:");
}

TEST(Animation, AValueOutOfRangeAtAFrameNamesTheFrame) {
  // Each key is a valid camera; halfway between them the camera sits on
  // its target, which a camera block may not say.
  Scene scene = scene_from(animated(R"([
    {"target": "camera.position", "keys": [[0, [0, 0, 5]], [2, [0, 0, -5]]]}])"));
  try {
    scene_at_frame(scene, 10);  // t = 1: the position is the target
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.json: animation: at frame 10 (t = 1 s): camera.target: must differ from "
              "position");
  }
}

TEST(Animation, AStaticLightsShadowMapIsKeptWhileOnlyTheCameraMoves) {
  // A point light's cube map (6 views) over a camera orbit: rendered in the
  // first frame, kept in the next; the images are those of a renderer that
  // made every map afresh. Then the sphere moves: made again.
  Scene scene = scene_from(R"({"image": {"width": 48, "height": 32},
    "camera": {"position": [0, 1, 5]},
    "lights": [{"type": "point", "position": [1, 3, 1], "shadow": {"resolution": 128}}],
    "objects": [{"primitive": "sphere", "transform": {"translate": [0, 0.2, 0]}},
                {"primitive": "plane", "size": 6, "transform": {"translate": [0, -1, 0]}}],
    "animation": {"frames": 8, "fps": 1, "tracks": [
      {"target": "camera.position", "keys": [[0, [0, 1, 5]], [3, [5, 1, 0]]]},
      {"target": "objects[0].transform.translate", "keys": [[3, [0, 0.2, 0]], [5, [1, 0.2, 0]]]}]}})");
  Renderer sequence(2);
  std::vector<std::size_t> reused, kept;
  for (int f = 0; f < 6; ++f) {
    Scene at = scene_at_frame(scene, f);
    RenderStats stats;
    LinearImage image;
    sequence.render(at, {}, image, &stats);
    EXPECT_EQ(stats.shadow_views, 6u);
    reused.push_back(stats.shadow_views_reused);
    kept.push_back(stats.vertex_blocks_kept);
    Renderer alone(1);
    EXPECT_EQ(alone.render(at).pixels, image.pixels) << "frame " << f;
  }
  // Frames 1-3: only the camera moved. 4, 5: the sphere did.
  EXPECT_EQ(reused, (std::vector<std::size_t>{0, 6, 6, 6, 0, 0}));
  // The world-space vertices: none kept in frame 0; then the sphere's and
  // the plane's while neither moves, the plane's alone while the sphere does.
  EXPECT_EQ(kept[0], 0u);
  EXPECT_GT(kept[1], kept[4]);
  EXPECT_GT(kept[4], 0u);
  EXPECT_EQ(kept[1], kept[2]);
  // Without reuse (benchmarks): every frame renders its maps again.
  RenderOptions fresh;
  fresh.reuse_unchanged = false;
  for (int f = 1; f < 3; ++f) {
    RenderStats stats;
    const LinearImage image = sequence.render(scene_at_frame(scene, f), fresh, &stats);
    EXPECT_EQ(stats.shadow_views_reused, 0u);
    EXPECT_EQ(Renderer(1).render(scene_at_frame(scene, f)).pixels, image.pixels);
  }
}
