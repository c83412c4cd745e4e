// Stage 0, before vertex processing: back-face culling of clusters of
// triangles. A cluster is a run of consecutive triangles of a mesh, with a
// cone bounding its face normals and a sphere bounding its vertices; when
// the cone proves that every one of its triangles faces away from the eye,
// setup never sees them, and vertex processing skips the vertices that only
// culled clusters use. Consecutive triangles are close together in the
// meshes people make and in the procedural ones (rows of a grid), so the
// cone is narrow; nothing is reordered, so the triangles that remain are
// drawn in their submission order.
//
// The test is conservative (Shirman and Abi-Ezzi, "The cone of normals
// technique for fast processing of curved patches", Eurographics 1993; in
// the form meshoptimizer documents for clusters): it culls only what
// glCullFace(GL_BACK) would cull, and leaves alone any cluster it cannot
// decide, with a degenerate triangle, or of a double-sided material or a
// mirroring transform.
#pragma once

#include <cstdint>
#include <memory>
#include <unordered_map>
#include <utility>
#include <vector>

#include "core/thread_pool.h"
#include "illum/scene.h"

namespace illum {

inline constexpr std::size_t kClusterTriangles = 64;
// Vertices are skipped in blocks of this many (the Gouraud lighting batch).
inline constexpr std::size_t kVertexBlock = 64;

// A cluster's bounds, in the mesh's object space.
struct ClusterBounds {
  // The sphere, whatever the cone; radius infinite for a cluster with a
  // position that is not finite.
  Vec3 centre;
  float radius = 0;
  Vec3 axis;  // the normals' mean direction
  // sin of the largest angle between a face normal and the axis; above 1
  // when the cluster is never culled (a normal 90 degrees or more from the
  // axis, or a degenerate triangle).
  float cone_sine = 2;
};

// Every cluster of one mesh, and the vertex blocks each one's triangles use.
struct MeshClusters {
  std::vector<ClusterBounds> bounds;
  std::vector<uint32_t> first_block;  // bounds.size() + 1 offsets into `blocks`
  std::vector<uint32_t> blocks;
};

MeshClusters build_clusters(const Mesh& mesh, ThreadPool& pool);

// Whether every triangle of a cluster with these bounds faces away from
// `eye` (object space): the cone of normals, widened by the sphere, lies
// within the half-space of directions seen from behind.
bool faces_away(const ClusterBounds& cluster, Vec3 eye);
// The same for an eye at infinity, seeing along the unit vector `rays`
// (object space): an orthographic view, a directional light's.
bool faces_away_along(const ClusterBounds& cluster, Vec3 rays);
// Whether the cluster's sphere lies wholly outside `plane` (object space,
// a.x + b.y + c.z + d >= 0 inside), by a margin for the float transforms.
bool outside_plane(const ClusterBounds& cluster, Vec4 plane);

// What of one draw this frame's main pass processes. Inactive: everything.
struct DrawCulling {
  bool active = false;
  std::vector<uint8_t> drawn;  // per cluster
  std::vector<uint8_t> used;   // per vertex block
  std::size_t culled_triangles = 0;

  bool cluster_drawn(std::size_t cluster) const { return !active || drawn[cluster]; }
  bool block_used(std::size_t block) const { return !active || used[block]; }
};

// The clusters of the meshes drawn, kept from frame to frame: a mesh is
// immutable once shared (illum/scene.h), so its clusters stay valid while it
// lives; a mesh that died is forgotten. Building them costs about a third
// of a frame, which a frame drawn once (`illum render`) would not win back:
// a mesh gets its clusters in the second frame that draws it.
class ClusterCache {
 public:
  // Forgets the meshes that died; counts the frame. Once a frame, before
  // its first pass asks (the shadow pass and the main pass share a cache).
  void begin_frame();
  // The mesh's clusters, or null in the first frame that draws it.
  const MeshClusters* of(const std::shared_ptr<const Mesh>& mesh, ThreadPool& pool);

 private:
  struct Entry {
    std::weak_ptr<const Mesh> mesh;
    uint64_t first_frame = 0;
    bool built = false;
    MeshClusters clusters;
  };
  std::unordered_map<const Mesh*, Entry> entries_;
  uint64_t frame_ = 0;
};

// One DrawCulling per instance of `scene`, seen from `eye` (world space);
// all inactive for a pass that does not cull back faces.
void cull_clusters(const Scene& scene, Vec3 eye, bool cull_back_faces, ClusterCache& cache,
                   ThreadPool& pool, std::vector<DrawCulling>& out);

// A depth-only view (a shadow map's): the clusters outside its frustum,
// and those facing away from its eye but of double-sided materials and
// mirroring transforms. What is culled is what the clipper (wholly outside
// one of the frustum's planes: no sample) or setup's back-face test would
// reject, so the depths are the same, bit for bit.
struct DepthView {
  Mat4 clip_from_world;
  bool parallel = false;  // an orthographic view: its rays run along `eye`
  Vec3 eye;               // the eye's position, or the rays' direction (parallel)
};
// One DrawCulling per instance of `scene` for `view`; blended instances
// (not drawn in a depth-only pass) stay inactive.
void cull_clusters(const Scene& scene, const DepthView& view, ClusterCache& cache, ThreadPool& pool,
                   std::vector<DrawCulling>& out);

}  // namespace illum
