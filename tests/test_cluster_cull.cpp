// Back-face culling of clusters before vertex processing
// (src/cull/cluster_cull.h): it may only drop what setup would drop. A
// renderer builds a mesh's clusters in the second frame that draws it, so
// the first frame of every scene is the reference for the second.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cull/cluster_cull.h"
#include "illum/image.h"
#include "illum/render.h"
#include "illum/scene_loader.h"
#include "setup/triangle_setup.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

struct TwoFrames {
  LinearImage first, second;
  RenderStats first_stats, second_stats;
};

TwoFrames render_twice(const Scene& scene, int width = 160, int height = 120) {
  Renderer renderer(2);
  RenderOptions options;
  options.width = width;
  options.height = height;
  TwoFrames f;
  renderer.render(scene, options, f.first, &f.first_stats);
  renderer.render(scene, options, f.second, &f.second_stats);
  return f;
}

void expect_same_pixels(const LinearImage& a, const LinearImage& b, const std::string& what) {
  ASSERT_EQ(a.width, b.width) << what;
  ASSERT_EQ(a.height, b.height) << what;
  std::size_t differing = 0;
  for (std::size_t i = 0; i < a.pixels.size(); ++i)
    differing += !(a.pixels[i].x == b.pixels[i].x && a.pixels[i].y == b.pixels[i].y &&
                   a.pixels[i].z == b.pixels[i].z);
  EXPECT_EQ(differing, 0u) << what;
}

std::string torus_scene(const std::string& camera, const std::string& material_extra = "",
                        const std::string& transform = "") {
  return R"({"image": {"width": 160, "height": 120}, "shading": "gouraud",
    "camera": )" +
         camera + R"(,
    "lights": [{"type": "point", "position": [2, 3, 4]}],
    "materials": {"m": {"kd": [0.8, 0.5, 0.3], "ks": [0.5, 0.5, 0.5],
                        "shininess": 40)" +
         material_extra + R"(}},
    "objects": [{"primitive": "torus", "radius": 1, "tube": 0.4, "segments": 200, "rings": 100,
                 "material": "m")" +
         transform + "}]}";
}

const char* kOutside = R"({"position": [0.5, 1.2, 3.2], "target": [0, 0, 0], "fov_y": 45})";

TEST(ClusterCull, TheSecondFrameOfAClosedMeshCullsClustersAndMatchesTheFirst) {
  const TwoFrames f = render_twice(test::scene_from(torus_scene(kOutside)));
  EXPECT_EQ(f.first_stats.triangles_culled_in_clusters, 0u);  // clusters not built yet
  // About half of a torus faces away; clusters near the silhouette stay.
  EXPECT_GT(f.second_stats.triangles_culled_in_clusters, f.second_stats.triangles_submitted / 4);
  EXPECT_LT(f.second_stats.triangles_culled_in_clusters, f.second_stats.triangles_submitted / 2);
  EXPECT_EQ(f.first_stats.triangles_rasterized, f.second_stats.triangles_rasterized);
  expect_same_pixels(f.first, f.second, "torus");
  fs::create_directories(test::output_dir() / "cluster_cull");
  write_png(test::output_dir() / "cluster_cull" / "torus_second_frame.png",
            encode(f.second, Encoding::srgb));
}

TEST(ClusterCull, FromInsideTheTubeTheWallsAroundTheEyeAreCulled) {
  // The eye inside the tube sees every nearby face from behind; through
  // them, the front of the far side of the ring.
  const TwoFrames f = render_twice(test::scene_from(
      torus_scene(R"({"position": [1, 0, 0], "target": [0, 1, 0], "fov_y": 60, "near": 0.01})")));
  EXPECT_GT(f.second_stats.triangles_culled_in_clusters, 0u);
  EXPECT_GT(f.second_stats.triangles_rasterized, 0u);
  EXPECT_EQ(f.first_stats.triangles_rasterized, f.second_stats.triangles_rasterized);
  expect_same_pixels(f.first, f.second, "inside the torus");
}

TEST(ClusterCull, DoubleSidedMaterialsAndMirroringTransformsAreNotCulled) {
  const TwoFrames two_sided =
      render_twice(test::scene_from(torus_scene(kOutside, R"(, "double_sided": true)")));
  EXPECT_EQ(two_sided.second_stats.triangles_culled_in_clusters, 0u);
  expect_same_pixels(two_sided.first, two_sided.second, "double-sided torus");
  const TwoFrames mirrored = render_twice(
      test::scene_from(torus_scene(kOutside, "", R"(, "transform": {"scale": [-1, 1, 1]})")));
  EXPECT_EQ(mirrored.second_stats.triangles_culled_in_clusters, 0u);
  expect_same_pixels(mirrored.first, mirrored.second, "mirrored torus");
}

// The invariant itself, triangle by triangle: from eyes all around a
// non-uniformly scaled torus, every triangle of every cluster that
// faces_away() culls is one that setup culls too (its snapped screen area
// says back face), wherever all three of its vertices are on screen.
TEST(ClusterCull, EveryTriangleOfACulledClusterIsABackFaceOnScreen) {
  ThreadPool pool(2);
  const Scene scene = test::scene_from(torus_scene(
      kOutside, "", R"(, "transform": {"scale": [1.5, 0.7, 1], "rotate": [20, 30, 0]})"));
  const Instance& instance = scene.instances.at(0);
  const Mesh& mesh = *instance.mesh;
  const MeshClusters clusters = build_clusters(mesh, pool);
  const Mat4 object_from_world = transpose(instance.world_from_object.normal_matrix());
  std::size_t checked = 0, culled_clusters = 0;
  for (int view = 0; view < 12; ++view) {
    const float angle = float(view) * 0.5236f, height = float(view % 3) - 1;
    Camera camera;
    camera.position = {4 * std::cos(angle), 2 * height, 4 * std::sin(angle)};
    const Mat4 clip_from_world = perspective(camera.fov_y, 4.0f / 3, camera.near, camera.far) *
                                 look_at(camera.position, camera.target, camera.up);
    const Vec3 eye = camera.position;
    const Vec3 object_eye = (object_from_world * Vec4{eye.x, eye.y, eye.z, 1}).xyz();
    const Viewport viewport{640, 480};
    for (std::size_t c = 0; c < clusters.bounds.size(); ++c) {
      if (!faces_away(clusters.bounds[c], object_eye)) continue;
      ++culled_clusters;
      for (std::size_t t = c * kClusterTriangles;
           t < std::min(mesh.triangle_count(), (c + 1) * kClusterTriangles); ++t) {
        ScreenVertex v[3];
        bool on_screen = true;
        for (int k = 0; k < 3; ++k) {
          const Vec3 p = instance.world_from_object.point(mesh.positions[mesh.indices[3 * t + k]]);
          const Vec4 clip = clip_from_world * Vec4{p.x, p.y, p.z, 1};
          on_screen = on_screen && clip.w > 0 && std::abs(clip.x) < clip.w &&
                      std::abs(clip.y) < clip.w && std::abs(clip.z) < clip.w;
          v[k] = to_screen(clip, viewport);
        }
        if (!on_screen) continue;
        ++checked;
        EXPECT_TRUE(culled_by_area(twice_signed_area(v[0], v[1], v[2]), false))
            << "view " << view << ", triangle " << t;
      }
    }
  }
  EXPECT_GT(culled_clusters, 1000u);
  EXPECT_GT(checked, 20000u);
}

// Every conformance scene and a few real models, each drawn twice by one
// renderer: the culled second frame is the first, pixel for pixel.
TEST(ClusterCull, EveryConformanceSceneAndModelDrawsTheSameSecondFrame) {
  std::vector<fs::path> files;
  for (const fs::path& dir :
       {fs::path(ILLUM_CONFORMANCE_SCENES), fs::path(ILLUM_CONFORMANCE_SCENES) / "shadows"})
    for (const auto& entry : fs::directory_iterator(dir))
      if (entry.path().extension() == ".json") files.push_back(entry.path());
  const fs::path models = ILLUM_REALWORLD_MODELS;
  for (const char* model :
       {"Duck/glTF-Binary/Duck.glb", "DamagedHelmet/glTF-Binary/DamagedHelmet.glb",
        "2CylinderEngine/glTF-Binary/2CylinderEngine.glb", "BrainStem/glTF-Binary/BrainStem.glb"})
    if (fs::exists(models / model)) files.push_back(models / model);
  ASSERT_GT(files.size(), 12u);
  std::size_t culled = 0;
  for (const fs::path& file : files) {
    const TwoFrames f = render_twice(load_scene_or_model(file));
    culled += f.second_stats.triangles_culled_in_clusters;
    EXPECT_EQ(f.first_stats.triangles_rasterized, f.second_stats.triangles_rasterized) << file;
    expect_same_pixels(f.first, f.second, file.string());
  }
  EXPECT_GT(culled, 0u);
}

// The shadow pass culls too, each view against its frustum and, but for
// double-sided materials, the back faces seen from the light: its second
// frame (clusters built) makes the depth maps of its first, and the same
// picture. Each frame renders the maps again (reuse_unchanged off).
struct ShadowFrames {
  std::vector<NamedLinearImage> first_maps, second_maps;
  TwoFrames frames;
};

ShadowFrames render_shadows_twice(const Scene& scene) {
  Renderer renderer(2);
  RenderOptions options;
  options.reuse_unchanged = false;
  ShadowFrames f;
  renderer.render(scene, options, f.frames.first, &f.frames.first_stats);
  f.first_maps = renderer.shadow_map_depth_images();
  renderer.render(scene, options, f.frames.second, &f.frames.second_stats);
  f.second_maps = renderer.shadow_map_depth_images();
  return f;
}

std::string shadowed_torus(const std::string& light, const std::string& material_extra = "") {
  return R"({"image": {"width": 160, "height": 120}, "shading": "phong",
    "camera": {"position": [0, 1.5, 3.5], "target": [0, -0.3, 0], "fov_y": 45},
    "lights": [)" +
         light + R"(],
    "materials": {"m": {"kd": [0.8, 0.5, 0.3], "ks": [0.5, 0.5, 0.5], "shininess": 40)" +
         material_extra + R"(}},
    "objects": [{"primitive": "torus", "radius": 1, "tube": 0.4, "segments": 200, "rings": 100,
                 "material": "m"},
                {"primitive": "plane", "size": 20, "material": "m",
                 "transform": {"translate": [0, -1.5, 0]}}]})";
}

// The culled triangles of the second frame's shadow pass, after checking
// that it drew what the first drew.
std::size_t shadow_culled_and_same(const std::string& light, const std::string& material_extra,
                                   const std::string& what) {
  const ShadowFrames f =
      render_shadows_twice(test::scene_from(shadowed_torus(light, material_extra)));
  EXPECT_EQ(f.frames.first_stats.shadow_triangles_culled_in_clusters, 0u) << what;
  EXPECT_EQ(f.first_maps.size(), f.second_maps.size()) << what;
  for (std::size_t m = 0; m < std::min(f.first_maps.size(), f.second_maps.size()); ++m)
    expect_same_pixels(f.first_maps[m].image, f.second_maps[m].image,
                       what + " " + f.first_maps[m].name);
  expect_same_pixels(f.frames.first, f.frames.second, what);
  return f.frames.second_stats.shadow_triangles_culled_in_clusters;
}

const char* kShadowLights[3] = {
    R"({"type": "directional", "direction": [-1, -1, -1], "shadow": {"resolution": 512}})",
    R"({"type": "spot", "position": [0, 3, 2], "direction": [0, -1, -0.6], "cutoff": 40,
        "shadow": {"resolution": 512}})",
    R"({"type": "point", "position": [2, 2, 2], "shadow": {"resolution": 256}})"};

TEST(ClusterCull, TheShadowPassCullsAndDrawsTheSameMaps) {
  const std::size_t torus = 2 * 200 * 100;
  // From the light, about half of the torus faces away.
  const std::size_t directional = shadow_culled_and_same(kShadowLights[0], "", "directional");
  EXPECT_GT(directional, torus / 4);
  EXPECT_LT(directional, torus * 3 / 5);
  const std::size_t spot = shadow_culled_and_same(kShadowLights[1], "", "spot");
  EXPECT_GT(spot, torus / 4);
  // Six views, each culling the back faces and what lies outside its face.
  const std::size_t point = shadow_culled_and_same(kShadowLights[2], "", "point");
  EXPECT_GT(point, 6 * torus * 3 / 5);
}

TEST(ClusterCull, DoubleSidedShadowCastersAreCulledByTheFrustumAlone) {
  const std::string two_sided = R"(, "double_sided": true)";
  // The directional map holds the whole torus: nothing to cull.
  EXPECT_EQ(shadow_culled_and_same(kShadowLights[0], two_sided, "double-sided directional"), 0u);
  // A cube face sees a part of it: the other faces' clusters go.
  EXPECT_GT(shadow_culled_and_same(kShadowLights[2], two_sided, "double-sided point"),
            4 * 2 * 200 * 100);
}

}  // namespace
}  // namespace illum
