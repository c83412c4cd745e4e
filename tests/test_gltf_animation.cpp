// glTF animations and skins (glTF 2.0, 3.7.3, 3.11, Appendix C): the
// samplers against values worked by hand, joint matrices on a hand-built
// rig, and the Khronos sample models posed frame by frame.
#include <gtest/gtest.h>

#include <cmath>

#include "illum/animation.h"
#include "scene/animation.h"
#include "scene/gltf_animation.h"
#include "test_support.h"

using namespace illum;

namespace {

GltfSampler sampler_of(std::vector<float> input, std::vector<float> output, int components,
                       GltfInterpolation interpolation) {
  return {std::move(input), std::move(output), components, interpolation};
}

const std::string kModels = ILLUM_REALWORLD_MODELS;

// Two joints: node 0 at the origin, its child node 1 at (1, 0, 0), which
// turns 90 degrees about z from t = 0 to t = 1; node 2 holds the mesh.
GltfRig two_joint_rig() {
  GltfRig rig;
  rig.nodes.resize(3);
  rig.nodes[0].children = {1};
  rig.nodes[1].translation = {1, 0, 0};
  rig.roots = {0, 2};
  rig.skins.push_back({{0, 1}, {Mat4::identity(), translation({-1, 0, 0})}});
  const float h = std::sqrt(0.5f);
  GltfClip clip;
  clip.samplers.push_back(
      sampler_of({0, 1}, {0, 0, 0, 1, 0, 0, h, h}, 4, GltfInterpolation::linear));
  clip.channels.push_back({1, GltfChannel::Path::rotation, 0});
  clip.duration = 1;
  rig.clips.push_back(clip);
  return rig;
}

}  // namespace

TEST(GltfAnimation, LinearAndStepSamplersAsAppendixCSays) {
  GltfSampler linear = sampler_of({0, 2}, {1, 10, 5, 20}, 2, GltfInterpolation::linear);
  EXPECT_FLOAT_EQ(sample(linear, 0.5f, false)[0], 2);  // 1 + (5 - 1) / 4
  EXPECT_FLOAT_EQ(sample(linear, 0.5f, false)[1], 12.5f);
  EXPECT_FLOAT_EQ(sample(linear, -1, false)[0], 1);  // before the first key
  EXPECT_FLOAT_EQ(sample(linear, 3, false)[1], 20);  // after the last
  GltfSampler step = sampler_of({0, 2}, {1, 10, 5, 20}, 2, GltfInterpolation::step);
  EXPECT_FLOAT_EQ(sample(step, 1.99f, false)[0], 1);
  EXPECT_FLOAT_EQ(sample(step, 2, false)[0], 5);
}

TEST(GltfAnimation, CubicSplineUsesEachKeysTangents) {
  // Keys at 0 and 1, each [in-tangent, value, out-tangent]: [0, 0, 1] and
  // [2, 1, 0]. At u = 1/2: 1/2 * 0 + 1/8 * 1 + 1/2 * 1 - 1/8 * 2 = 0.375.
  GltfSampler cubic = sampler_of({0, 1}, {0, 0, 1, 2, 1, 0}, 1, GltfInterpolation::cubic_spline);
  EXPECT_FLOAT_EQ(sample(cubic, 0.5f, false)[0], 0.375f);
  EXPECT_FLOAT_EQ(sample(cubic, 1, false)[0], 1);
  // The segment's length scales the tangents: keys at 0 and 2, u = 1/2 at
  // t = 1: 1/8 * 2 * 1 + 1/2 * 1 - 1/8 * 2 * 2 = 0.25.
  GltfSampler longer = sampler_of({0, 2}, {0, 0, 1, 2, 1, 0}, 1, GltfInterpolation::cubic_spline);
  EXPECT_FLOAT_EQ(sample(longer, 1, false)[0], 0.25f);
}

TEST(GltfAnimation, RotationsSlerpTheShorterWay) {
  const float h = std::sqrt(0.5f);
  // Identity to 90 degrees about y: halfway is 45 degrees, (0, sin 22.5, 0, cos 22.5).
  GltfSampler s = sampler_of({0, 1}, {0, 0, 0, 1, 0, h, 0, h}, 4, GltfInterpolation::linear);
  std::vector<float> q = sample(s, 0.5f, true);
  EXPECT_NEAR(q[0], 0, 1e-6);
  EXPECT_NEAR(q[1], 0.3826834f, 1e-6);
  EXPECT_NEAR(q[3], 0.9238795f, 1e-6);
  // The same end given as -q: the same 45 degrees, not the long way round.
  GltfSampler negated =
      sampler_of({0, 1}, {0, 0, 0, 1, 0, -h, 0, -h}, 4, GltfInterpolation::linear);
  std::vector<float> r = sample(negated, 0.5f, true);
  EXPECT_NEAR(std::abs(r[1]), 0.3826834f, 1e-6);
  EXPECT_NEAR(std::abs(r[3]), 0.9238795f, 1e-6);
}

TEST(GltfAnimation, JointMatricesSkinAVertexByItsWeights) {
  GltfRig rig = two_joint_rig();
  GltfPart part;
  part.path = {2};
  part.skin = 0;
  part.influences = 4;
  part.joints = {0, 1, 0, 0};
  part.weights = {0.5f, 0.5f, 0, 0};
  part.positions = {{2, 0, 0}};
  part.normals = {{0, 0, 1}};
  rig.parts.push_back(part);
  auto loaded = std::make_shared<Mesh>();
  loaded->positions = {{9, 9, 9}};
  loaded->normals = {{1, 0, 0}};
  loaded->indices = {0, 0, 0};
  // At t = 1 joint 1 is T(1,0,0) Rz(90), its matrix that times T(-1,0,0):
  // (2,0,0) -> (1,0,0) -> (0,1,0) -> (1,1,0); joint 0's is the identity.
  // Half each: (1.5, 0.5, 0).
  GltfPose at_one = pose(rig, &rig.clips[0], 1);
  PosedPart posed = pose_part(rig, 0, at_one, loaded);
  ASSERT_NE(posed.mesh, nullptr);
  test::expect_near(posed.mesh->positions[0], {1.5f, 0.5f, 0});
  test::expect_near(posed.mesh->normals[0], {0, 0, 1});
  // At t = 0 both joint matrices are the identity: the bind pose.
  PosedPart rest = pose_part(rig, 0, pose(rig, &rig.clips[0], 0), loaded);
  test::expect_near(rest.mesh->positions[0], {2, 0, 0});
  test::expect_near(loaded->positions[0], {9, 9, 9});  // the loaded mesh is untouched
}

TEST(GltfAnimation, ARigidPartMovesWithItsNode) {
  GltfRig rig = two_joint_rig();
  GltfPart part;
  part.path = {0, 1};
  part.rest_world = translation({1, 0, 0});
  rig.parts.push_back(part);
  PosedPart posed = pose_part(rig, 0, pose(rig, &rig.clips[0], 1), nullptr);
  EXPECT_EQ(posed.mesh, nullptr);
  // The baked point (2, 0, 0) turns 90 degrees about (1, 0, 0): (1, 1, 0).
  test::expect_near(Transform(posed.moved).point({2, 0, 0}), {1, 1, 0});
}

TEST(GltfAnimation, MorphTargetsAddTheirWeightedOffsets) {
  GltfRig rig;
  rig.nodes.resize(1);
  rig.roots = {0};
  GltfClip clip;
  // Two targets; the weights go from (0, 0) to (1, 0.5) over a second.
  clip.samplers.push_back(sampler_of({0, 1}, {0, 0, 1, 0.5f}, 2, GltfInterpolation::linear));
  clip.channels.push_back({0, GltfChannel::Path::weights, 0});
  rig.clips.push_back(clip);
  GltfPart part;
  part.path = {0};
  part.positions = {{1, 0, 0}};
  part.normals = {{0, 1, 0}};
  part.morph_positions = {{{0, 2, 0}}, {{0, 0, 4}}};
  part.morph_normals = {{}, {}};
  rig.parts.push_back(part);
  auto loaded = std::make_shared<Mesh>();
  loaded->positions = {{1, 0, 0}};
  loaded->normals = {{0, 1, 0}};
  // t = 0.5: weights (0.5, 0.25): (1, 0, 0) + 0.5 (0, 2, 0) + 0.25 (0, 0, 4).
  PosedPart posed = pose_part(rig, 0, pose(rig, &rig.clips[0], 0.5f), loaded);
  test::expect_near(posed.mesh->positions[0], {1, 1, 1});
}

TEST(GltfAnimation, CesiumManWalksFrameByFrameOnItsLoadedMeshes) {
  std::string file = kModels + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  ILLUM_REQUIRE_FOLDER(kModels + "/CesiumMan");
  Scene scene = load_scene_or_model(file);
  ASSERT_NE(scene.animation, nullptr);
  // Its one animation lasts about 2 s: 60 frames at 30 fps.
  EXPECT_EQ(frame_count(scene), 60);
  Scene a = scene_at_frame(scene, 0), b = scene_at_frame(scene, 15);
  ASSERT_EQ(a.instances.size(), scene.instances.size());
  const Mesh& loaded = *scene.instances[0].mesh;
  const Mesh& at0 = *a.instances[0].mesh;
  const Mesh& at15 = *b.instances[0].mesh;
  ASSERT_EQ(at0.positions.size(), loaded.positions.size());
  EXPECT_NE(&at0, &loaded);
  EXPECT_EQ(at0.indices, loaded.indices);
  float moved = 0;
  for (std::size_t v = 0; v < at0.positions.size(); ++v) {
    moved = std::max(moved, length(at15.positions[v] - at0.positions[v]));
    ASSERT_TRUE(std::isfinite(at15.positions[v].x)) << v;
  }
  // A walking step moves a foot by a good part of the figure's height.
  Scene::Bounds box = scene.world_bounds();
  EXPECT_GT(moved, 0.1f * length(box.hi - box.lo));
  EXPECT_LT(moved, length(box.hi - box.lo));
  // The texture is the loaded one.
  ASSERT_EQ(a.materials.size(), scene.materials.size());
  for (std::size_t m = 0; m < a.materials.size(); ++m)
    EXPECT_EQ(a.materials[m].texture.image, scene.materials[m].texture.image);
}

TEST(GltfAnimation, AnimatedMorphCubeAndBrainStemPose) {
  ILLUM_REQUIRE_FOLDER(kModels + "/AnimatedMorphCube");
  Scene cube =
      load_scene_or_model(kModels + "/AnimatedMorphCube/glTF-Binary/AnimatedMorphCube.glb");
  ASSERT_NE(cube.animation, nullptr);
  Scene c0 = scene_at_frame(cube, 0), c30 = scene_at_frame(cube, 30);
  EXPECT_NE(c0.instances[0].mesh->positions, c30.instances[0].mesh->positions);
  Scene brain = load_scene_or_model(kModels + "/BrainStem/glTF-Binary/BrainStem.glb");
  ASSERT_NE(brain.animation, nullptr);
  Scene b = scene_at_frame(brain, 100);
  for (const Instance& i : b.instances)
    for (Vec3 p : i.mesh->positions) ASSERT_TRUE(std::isfinite(p.x + p.y + p.z));
}

TEST(GltfAnimation, TheObjectPicksItsAnimationOrTheRestPose) {
  ILLUM_REQUIRE_FOLDER(kModels + "/CesiumMan");
  std::string mesh = kModels + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  auto scene_with = [&](const std::string& key) {
    return test::scene_from(R"({"objects": [{"mesh": ")" + mesh + "\"" + key + "}]}");
  };
  EXPECT_EQ(scene_with(R"(, "gltf_animation": null)").animation, nullptr);
  EXPECT_EQ(frame_count(scene_with(R"(, "gltf_animation": 0)")), 60);
  try {
    scene_with(R"(, "gltf_animation": 3)");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.json: objects[0].gltf_animation: no animation 3; its animations are 0");
  }
  try {
    test::scene_from(R"({"objects": [{"primitive": "cube", "gltf_animation": 0}]})");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "test.json: objects[0].gltf_animation: only a glTF mesh has animations");
  }
}

TEST(GltfAnimation, AFrameRateGivesTheClipsAsManyFrames) {
  ILLUM_REQUIRE_FOLDER(kModels + "/CesiumMan");
  Scene scene = load_scene_or_model(kModels + "/CesiumMan/glTF-Binary/CesiumMan.glb");
  Scene at_60 = with_frame_rate(scene, 60);
  EXPECT_EQ(frame_count(at_60), 2 * frame_count(scene));
  // Frame 30 at 60 fps is frame 15 at 30: the same time, the same pose.
  EXPECT_EQ(scene_at_frame(at_60, 30).instances[0].mesh->positions,
            scene_at_frame(scene, 15).instances[0].mesh->positions);
  EXPECT_EQ(frame_count(scene), 60);  // the scene itself is untouched
}
