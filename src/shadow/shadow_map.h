// Shadow buffering (lecture, "Shadow buffering"; Williams 1978): the scene is
// rendered as seen from the light, keeping depth only; a surface point is in
// shadow when it lies farther from the light than the depth stored for its
// direction ("if depth is equal: point is not in shadow").
#pragma once

#include <vector>

#include "core/batch.h"
#include "core/thread_pool.h"
#include "render/frame.h"

namespace illum {

// One depth image and the projection that made it.
struct ShadowView {
  Mat4 clip_from_world;
  std::vector<float> depth;  // resolution^2 window depths, row 0 at the top
  // Per texel, the depth slope of the surface drawn there (the larger of
  // |dz/dx|, |dz/dy| per texel). A filter tap (di, dj) texels away from the
  // looked-up texel compares against depth + slope * (|di| + |dj|), with the
  // larger slope of the two texels: the most the receiver's own plane can
  // move over that distance. Without it, the outer taps of a wide PCF kernel
  // find lit surfaces in their own shadow.
  std::vector<float> slope;
  float texel_world_size =
      0;  // a texel's footprint at unit distance (perspective) or absolute (ortho)
  bool perspective = false;
};

struct ShadowMap {
  ShadowSettings settings;
  int resolution = 0;
  // Directional and spot lights: one view. Point lights: six, the faces of
  // a cube map in OpenGL's order (+x, -x, +y, -y, +z, -z).
  std::vector<ShadowView> views;
  Vec3 light_position;  // point lights: the cube's centre

  // The fraction of the kernel's depth compares that find p lit, in [0, 1];
  // 1 outside the map. `normal` offsets p (the normal_offset option).
  float lit_fraction(Vec3 p, Vec3 normal) const;
  // lit_fraction(positions[k], normals[k]) for each k < count <= kBatchSize,
  // into out[k], the same floats: the batch's projections run in vector
  // lanes (shadow_lookup.cpp).
  void lit_fractions(const VectorLanes& positions, const VectorLanes& normals, int count,
                     float* out) const;
};

// The projection of each view of `light`'s map, fitted to the scene's
// bounding box `box`; for directional lights, across the rays, to the casters'
// footprint within the part of the scene the camera sees. `object_boxes`,
// if given, holds each instance's mesh's object-space box (object_boxes());
// else they are found, a pass over every vertex.
std::vector<Mat4> shadow_projections(const Light& light, const Scene& scene,
                                     const Scene::Bounds& box, const Frame& camera_frame,
                                     std::vector<float>* texel_sizes,
                                     const std::vector<Scene::Bounds>* object_boxes = nullptr);

// Each instance's mesh's bounding box, in its object space.
std::vector<Scene::Bounds> object_boxes(const Scene& scene);

// How many depth views the light's shadow takes: 1, or 6 for a cube (a
// point light, a spot light wider than one view reaches).
int shadow_view_count(const Light& light);

struct ShadowPassMemory;
struct SetupFrame;
class ClusterCache;

// Renders the maps of every light that has a shadow block. maps[i] belongs
// to frame.lights[i]; lights without shadows get an empty map.
class ShadowRenderer {
 public:
  ShadowRenderer();
  ~ShadowRenderer();
  // `setup` is working memory, the main pass's own: the set-up triangles
  // are the largest buffers of a frame, and the passes run one after the
  // other, so one set serves both.
  // With `clusters` (the main pass's cache, its frame begun), each view
  // culls the clusters outside its frustum or facing away from the light
  // before vertex processing (cull/cluster_cull.h); null: none.
  // With `reuse`, a light's map is kept when neither its casters, its
  // projection nor its settings changed since the last render.
  void render(const Scene& scene, const Frame& camera_frame, ThreadPool& pool,
              std::vector<ShadowMap>& maps, SetupFrame& setup, ClusterCache* clusters,
              bool reuse = true);
  // The views the last render kept from the one before: the same casters
  // (meshes, transforms, materials' culling and blending), projection and
  // settings make the same depths, bit for bit. Masked casters never do.
  std::size_t reused_views() const;
  // The triangles the last render culled in clusters, summed over its views.
  std::size_t culled_triangles() const;

 private:
  std::unique_ptr<ShadowPassMemory> memory_;
};

}  // namespace illum
