#include "cull/cluster_cull.h"

#include <algorithm>
#include <cmath>

namespace illum {

namespace {

// Below this cosine between a face normal and the axis (84 degrees, as
// meshoptimizer's clusterizer), the cone is too wide to cull anything.
constexpr float kWidestCone = 0.1f;

// The bounds of triangles [first, first + count) of `mesh`.
ClusterBounds cluster_bounds(const Mesh& mesh, std::size_t first, std::size_t count) {
  ClusterBounds b;
  // The sphere first: the frustum test needs it whatever the cone.
  Vec3 lo{INFINITY, INFINITY, INFINITY}, hi{-INFINITY, -INFINITY, -INFINITY};
  for (std::size_t i = 3 * first; i < 3 * (first + count); ++i) {
    const Vec3 p = mesh.positions[mesh.indices[i]];
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  b.centre = (lo + hi) * 0.5f;
  float radius_squared = 0;
  for (std::size_t i = 3 * first; i < 3 * (first + count); ++i) {
    const Vec3 d = mesh.positions[mesh.indices[i]] - b.centre;
    radius_squared = std::max(radius_squared, dot(d, d));
  }
  b.radius = std::sqrt(radius_squared);
  // Not finite: never culled.
  if (!std::isfinite(b.radius) || !std::isfinite(b.centre.x) || !std::isfinite(b.centre.y) ||
      !std::isfinite(b.centre.z)) {
    b.centre = {};
    b.radius = INFINITY;
    return b;
  }
  Vec3 normals[kClusterTriangles];
  Vec3 sum{};
  for (std::size_t t = 0; t < count; ++t) {
    const uint32_t* idx = &mesh.indices[3 * (first + t)];
    const Vec3 a = mesh.positions[idx[0]], p1 = mesh.positions[idx[1]], p2 = mesh.positions[idx[2]];
    // The right-handed normal of the winding: toward the eye on a front face.
    const Vec3 n = cross(p1 - a, p2 - a);
    const float length_squared = dot(n, n);
    // Degenerate (or not finite): never culled.
    if (!(length_squared > 0) || !std::isfinite(length_squared)) return b;
    normals[t] = n * (1 / std::sqrt(length_squared));
    sum += normals[t];
  }
  const float sum_length = length(sum);
  if (!(sum_length > 0) || !std::isfinite(sum_length)) return b;
  const Vec3 axis = sum * (1 / sum_length);
  float min_cos = 1;
  for (std::size_t t = 0; t < count; ++t) min_cos = std::min(min_cos, dot(normals[t], axis));
  if (!(min_cos > kWidestCone)) return b;
  b.axis = axis;
  b.cone_sine = std::sqrt(std::max(0.0f, 1 - min_cos * min_cos));
  return b;
}

// The distinct vertex blocks that triangles [first, first + count) use,
// appended to `out`. Neighbouring triangles share blocks: the list is short.
void cluster_blocks(const Mesh& mesh, std::size_t first, std::size_t count,
                    std::vector<uint32_t>& out) {
  const std::size_t begin = out.size();
  uint32_t last = UINT32_MAX;
  for (std::size_t i = 3 * first; i < 3 * (first + count); ++i) {
    const uint32_t block = uint32_t(mesh.indices[i] / kVertexBlock);
    if (block == last) continue;  // the common case: the previous index's block
    last = block;
    if (std::find(out.begin() + std::ptrdiff_t(begin), out.end(), block) == out.end())
      out.push_back(block);
  }
}

// Clusters per work item of build_clusters.
constexpr std::size_t kClustersPerItem = 256;

}  // namespace

MeshClusters build_clusters(const Mesh& mesh, ThreadPool& pool) {
  const std::size_t triangles = mesh.triangle_count();
  const std::size_t clusters = (triangles + kClusterTriangles - 1) / kClusterTriangles;
  MeshClusters out;
  out.bounds.resize(clusters);
  const std::size_t items = (clusters + kClustersPerItem - 1) / kClustersPerItem;
  // Each item's blocks and per-cluster counts, joined in order afterwards.
  std::vector<std::vector<uint32_t>> item_blocks(items);
  std::vector<uint32_t> counts(clusters);
  pool.parallel_for(items, [&](std::size_t item, int) {
    const std::size_t end = std::min(clusters, (item + 1) * kClustersPerItem);
    for (std::size_t c = item * kClustersPerItem; c < end; ++c) {
      const std::size_t first = c * kClusterTriangles;
      const std::size_t count = std::min(kClusterTriangles, triangles - first);
      out.bounds[c] = cluster_bounds(mesh, first, count);
      const std::size_t before = item_blocks[item].size();
      cluster_blocks(mesh, first, count, item_blocks[item]);
      counts[c] = uint32_t(item_blocks[item].size() - before);
    }
  });
  out.first_block.resize(clusters + 1);
  out.first_block[0] = 0;
  for (std::size_t c = 0; c < clusters; ++c)
    out.first_block[c + 1] = out.first_block[c] + counts[c];
  out.blocks.reserve(out.first_block[clusters]);
  for (const std::vector<uint32_t>& b : item_blocks)
    out.blocks.insert(out.blocks.end(), b.begin(), b.end());
  return out;
}

bool faces_away(const ClusterBounds& cluster, Vec3 eye) {
  if (!(cluster.cone_sine <= 1)) return false;
  // Every point p of the sphere, seen from the eye along v = p - eye, is at
  // less than 90 degrees minus the cone's half-angle from the axis when
  // dot(c - eye, axis) - r > sin(half-angle) (|c - eye| + r): then every
  // normal of the cone is at less than 90 degrees from v, and every
  // triangle is seen from behind. In double, with a margin for the float
  // bounds and for the float transforms that setup's test sees.
  const double dx = double(cluster.centre.x) - eye.x, dy = double(cluster.centre.y) - eye.y,
               dz = double(cluster.centre.z) - eye.z;
  const double along = dx * cluster.axis.x + dy * cluster.axis.y + dz * cluster.axis.z;
  const double distance = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double reach = distance + double(cluster.radius);
  constexpr double kMargin = 1e-3;
  return along - double(cluster.radius) > (double(cluster.cone_sine) + kMargin) * reach;
}

bool faces_away_along(const ClusterBounds& cluster, Vec3 rays) {
  if (!(cluster.cone_sine <= 1)) return false;
  // faces_away() with the eye at infinity: every ray runs along `rays`, and
  // every normal of the cone is at less than 90 degrees from it when the
  // axis is within 90 degrees minus the half-angle, cos > sin(half-angle).
  // The same margin.
  constexpr double kMargin = 1e-3;
  const double along = double(rays.x) * cluster.axis.x + double(rays.y) * cluster.axis.y +
                       double(rays.z) * cluster.axis.z;
  return along > double(cluster.cone_sine) + kMargin;
}

bool outside_plane(const ClusterBounds& cluster, Vec4 plane) {
  if (!std::isfinite(cluster.radius)) return false;
  // The centre's signed distance, scaled by |n|, below -radius |n|; with a
  // margin of a thousandth of the terms' size, far above the float
  // rounding of the clip positions setup sees (about 1e-7 of it).
  const double nx = plane.x, ny = plane.y, nz = plane.z, d = plane.w;
  const Vec3 c = cluster.centre;
  const double n = std::sqrt(nx * nx + ny * ny + nz * nz);
  const double distance = nx * c.x + ny * c.y + nz * c.z + d;
  const double scale = n * (std::abs(double(c.x)) + std::abs(double(c.y)) + std::abs(double(c.z)) +
                            double(cluster.radius)) +
                       std::abs(d);
  constexpr double kMargin = 1e-3;
  return distance + n * double(cluster.radius) < -kMargin * scale;
}

void ClusterCache::begin_frame() {
  ++frame_;
  std::erase_if(entries_, [](const auto& entry) { return entry.second.mesh.expired(); });
}

const MeshClusters* ClusterCache::of(const std::shared_ptr<const Mesh>& mesh, ThreadPool& pool) {
  auto [at, added] = entries_.try_emplace(mesh.get());
  Entry& entry = at->second;
  // A mesh at the address of one that died is another mesh.
  if (added || entry.mesh.owner_before(mesh) || mesh.owner_before(entry.mesh)) {
    entry = {mesh, frame_, false, {}};
    return nullptr;
  }
  if (!entry.built && entry.first_frame == frame_) return nullptr;
  if (!entry.built) {
    entry.clusters = build_clusters(*mesh, pool);
    entry.built = true;
  }
  return &entry.clusters;
}

namespace {

// The eye of `view` in `instance`'s object space: a point, or with
// `parallel` a unit vector.
Vec3 object_space_eye(const Transform& world_from_object, Vec3 eye, bool parallel) {
  // The inverse of an affine matrix is the transpose of its normal matrix
  // (the inverse transpose).
  const Mat4 object_from_world = transpose(world_from_object.normal_matrix());
  const Vec3 e = (object_from_world * Vec4{eye.x, eye.y, eye.z, parallel ? 0.0f : 1.0f}).xyz();
  return parallel ? normalize(e) : e;
}

// How many triangles cluster c of `mesh` holds.
std::size_t cluster_triangles(const Mesh& mesh, std::size_t c) {
  return std::min(kClusterTriangles, mesh.triangle_count() - c * kClusterTriangles);
}

// Fills culling.drawn and culling.used from `culled` (per cluster).
template <typename Culled>
void mark_clusters(const Mesh& mesh, const MeshClusters& clusters, Culled culled,
                   DrawCulling& culling) {
  const std::size_t count = clusters.bounds.size();
  culling.drawn.resize(count);
  culling.used.assign((mesh.positions.size() + kVertexBlock - 1) / kVertexBlock, 0);
  for (std::size_t c = 0; c < count; ++c) {
    const bool drawn = !culled(clusters.bounds[c]);
    culling.drawn[c] = drawn;
    if (!drawn) culling.culled_triangles += cluster_triangles(mesh, c);
    if (drawn)
      for (uint32_t k = clusters.first_block[c]; k < clusters.first_block[c + 1]; ++k)
        culling.used[clusters.blocks[k]] = 1;
  }
}

}  // namespace

void cull_clusters(const Scene& scene, Vec3 eye, bool cull_back_faces, ClusterCache& cache,
                   ThreadPool& pool, std::vector<DrawCulling>& out) {
  out.resize(scene.instances.size());
  for (std::size_t d = 0; d < scene.instances.size(); ++d) {
    const Instance& instance = scene.instances[d];
    DrawCulling& culling = out[d];
    const Transform& world_from_object = instance.world_from_object;
    culling.active = cull_back_faces && !scene.materials[instance.material].double_sided &&
                     world_from_object.invertible() && !world_from_object.mirrors() &&
                     instance.mesh->triangle_count() > 0;
    culling.culled_triangles = 0;
    const MeshClusters* built = culling.active ? cache.of(instance.mesh, pool) : nullptr;
    culling.active = built != nullptr;
    if (!culling.active) continue;
    const Vec3 object_eye = object_space_eye(world_from_object, eye, false);
    mark_clusters(
        *instance.mesh, *built, [&](const ClusterBounds& b) { return faces_away(b, object_eye); },
        culling);
  }
}

void cull_clusters(const Scene& scene, const DepthView& view, ClusterCache& cache, ThreadPool& pool,
                   std::vector<DrawCulling>& out) {
  // The frustum's side planes (Gribb and Hartmann, "Fast extraction of
  // viewing frustum planes from the world-view-projection matrix", 2001):
  // w + x, w - x, w + y, w - y >= 0 inside, as rows of clip_from_world.
  // Not the near and far planes: shadow_map.cpp fits them to hold the
  // whole scene, so nothing lies beyond them.
  const Mat4& m = view.clip_from_world;
  auto row = [&](int r) { return Vec4{m(r, 0), m(r, 1), m(r, 2), m(r, 3)}; };
  const Vec4 w = row(3), x = row(0), y = row(1);
  const Vec4 world_planes[4] = {w + x, w - x, w + y, w - y};
  out.resize(scene.instances.size());
  for (std::size_t d = 0; d < scene.instances.size(); ++d) {
    const Instance& instance = scene.instances[d];
    const Material& material = scene.materials[instance.material];
    DrawCulling& culling = out[d];
    const Transform& world_from_object = instance.world_from_object;
    culling.active = material.alpha_mode != AlphaMode::blend && world_from_object.invertible() &&
                     instance.mesh->triangle_count() > 0;
    culling.culled_triangles = 0;
    const MeshClusters* built = culling.active ? cache.of(instance.mesh, pool) : nullptr;
    culling.active = built != nullptr;
    if (!culling.active) continue;
    // A plane p of world space is p M in object space (p . M q = (p M) . q).
    const Mat4 world = world_from_object.matrix();
    auto column = [&](const Vec4& p, int c) {
      return p.x * world(0, c) + p.y * world(1, c) + p.z * world(2, c) + p.w * world(3, c);
    };
    Vec4 planes[4];
    for (int k = 0; k < 4; ++k) {
      const Vec4& p = world_planes[k];
      planes[k] = {column(p, 0), column(p, 1), column(p, 2), column(p, 3)};
    }
    const bool back_faces = !material.double_sided && !world_from_object.mirrors();
    const Vec3 object_eye = object_space_eye(world_from_object, view.eye, view.parallel);
    mark_clusters(
        *instance.mesh, *built,
        [&](const ClusterBounds& b) {
          if (back_faces &&
              (view.parallel ? faces_away_along(b, object_eye) : faces_away(b, object_eye)))
            return true;
          for (const Vec4& plane : planes)
            if (outside_plane(b, plane)) return true;
          return false;
        },
        culling);
  }
}

}  // namespace illum
