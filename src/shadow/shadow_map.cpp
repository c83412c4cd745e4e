#include "shadow/shadow_map.h"

#include <algorithm>
#include <cmath>

#include "core/overloaded.h"
#include "core/stream_floats.h"
#include "cull/cluster_cull.h"
#include "raster/rasterizer.h"
#include "setup/setup_stage.h"
#include "vertex/vertex_stage.h"

namespace illum {

namespace {

// Cube faces in OpenGL's order, with OpenGL's up vectors (GL 4.6, table 8.19).
struct CubeFace {
  Vec3 axis, up;
};
constexpr CubeFace kCubeFaces[6] = {{{1, 0, 0}, {0, -1, 0}}, {{-1, 0, 0}, {0, -1, 0}},
                                    {{0, 1, 0}, {0, 0, 1}},  {{0, -1, 0}, {0, 0, -1}},
                                    {{0, 0, 1}, {0, -1, 0}}, {{0, 0, -1}, {0, -1, 0}}};

// Spot cones wider than this are mapped with a cube, as point lights are:
// one perspective map cannot reach 180 degrees.
constexpr float kWidestSpotMap = 80;

std::array<Vec3, 8> corners(const Scene::Bounds& b) {
  std::array<Vec3, 8> c;
  for (int i = 0; i < 8; ++i)
    c[i] = {i & 1 ? b.hi.x : b.lo.x, i & 2 ? b.hi.y : b.lo.y, i & 4 ? b.hi.z : b.lo.z};
  return c;
}

Vec3 any_perpendicular_up(Vec3 forward) {
  return std::abs(forward.y) < 0.99f ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
}

// Near and far planes of a perspective view from `eye` that hold the box.
void depth_range(Vec3 eye, const Scene::Bounds& box, float& near, float& far) {
  far = 0;
  for (Vec3 c : corners(box)) far = std::max(far, length(c - eye));
  far = far * 1.01f + 1e-4f;
  Vec3 outside = max(max(box.lo - eye, eye - box.hi), Vec3{});
  near = std::max(far / 2000, length(outside) * 0.99f);
}

void append_cube(Vec3 position, const Scene::Bounds& box, int resolution, std::vector<Mat4>& out,
                 std::vector<float>* texel_sizes) {
  float near, far;
  depth_range(position, box, near, far);
  // Two texels of margin, so that a kernel near a face's edge stays on the face.
  float half = std::atan(1.0f + 4.0f / float(resolution));
  float fov = 2 * half * 180 / kPi;
  for (const CubeFace& face : kCubeFaces) {
    out.push_back(perspective(fov, 1, near, far) *
                  look_at(position, position + face.axis, face.up));
    if (texel_sizes) texel_sizes->push_back(2 * std::tan(half) / float(resolution));
  }
}

// Each instance's bounding box in light space, its world-space corners and,
// for a flat instance (no extent along one of its own axes), its plane.
struct InstanceBox {
  Scene::Bounds box;
  std::array<Vec3, 8> world_corners;
  bool flat = false;
  Vec3 plane_normal, plane_point;
};

Scene::Bounds mesh_box(const Mesh& mesh) {
  Scene::Bounds object;
  for (Vec3 p : mesh.positions) {
    object.lo = min(object.lo, p);
    object.hi = max(object.hi, p);
  }
  return object;
}

std::vector<InstanceBox> light_space_boxes(const Scene& scene, const Transform& to_light,
                                           const std::vector<Scene::Bounds>& object_boxes) {
  std::vector<InstanceBox> out;
  for (std::size_t i = 0; i < scene.instances.size(); ++i) {
    const Instance& inst = scene.instances[i];
    // Blended surfaces cast no shadow (spec, "Additions: transparency").
    if (scene.materials[inst.material].alpha_mode == AlphaMode::blend) continue;
    const Scene::Bounds& object = object_boxes[i];
    if (object.empty()) continue;
    InstanceBox b;
    Vec3 size = object.hi - object.lo;
    float largest = std::max({size.x, size.y, size.z});
    int thin = size.x <= size.y && size.x <= size.z ? 0 : (size.y <= size.z ? 1 : 2);
    b.flat = size[thin] <= largest * 1e-6f;
    Vec3 axis{};
    axis[thin] = 1;
    b.plane_normal = inst.world_from_object.normal(axis);
    b.plane_point = inst.world_from_object.point((object.lo + object.hi) * 0.5f);
    std::array<Vec3, 8> c = corners(object);
    for (int k = 0; k < 8; ++k) {
      b.world_corners[k] = inst.world_from_object.point(c[k]);
      Vec3 q = to_light.point(b.world_corners[k]);
      b.box.lo = min(b.box.lo, q);
      b.box.hi = max(b.box.hi, q);
    }
    out.push_back(b);
  }
  return out;
}

// The light-space x-y box of everything that can cast a shadow onto
// something: an instance that is not flat (it may shadow itself), or a flat
// one with part of another instance on its far side from the light, under it.
Scene::Bounds caster_footprint(const Scene& scene, const Transform& to_light, Vec3 to_light_dir,
                               const std::vector<Scene::Bounds>& object_boxes) {
  std::vector<InstanceBox> boxes = light_space_boxes(scene, to_light, object_boxes);
  Scene::Bounds out;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const InstanceBox& a = boxes[i];
    bool casts = !a.flat;
    float lit_side = dot(a.plane_normal, to_light_dir) >= 0 ? 1.0f : -1.0f;
    float eps = 1e-4f * (length(a.box.hi - a.box.lo) + 1e-6f);
    for (std::size_t j = 0; j < boxes.size() && !casts; ++j) {
      const Scene::Bounds& b = boxes[j].box;
      if (j == i || a.box.lo.x > b.hi.x || b.lo.x > a.box.hi.x || a.box.lo.y > b.hi.y ||
          b.lo.y > a.box.hi.y)
        continue;
      for (Vec3 c : boxes[j].world_corners)
        casts |= lit_side * dot(c - a.plane_point, a.plane_normal) < -eps;
    }
    if (casts) {
      out.lo = min(out.lo, a.box.lo);
      out.hi = max(out.hi, a.box.hi);
    }
  }
  return out;
}

// Parallel rays: an orthographic view along them, fitted across the rays to
// the casters' footprint within the part of the scene the camera sees.
void append_orthographic(Vec3 direction, const Scene& scene, const Scene::Bounds& box,
                         const std::vector<Scene::Bounds>& object_boxes, const Frame& camera,
                         int resolution, std::vector<Mat4>& out, std::vector<float>* texel_sizes) {
  // Light space: looking along the rays from the origin.
  Mat4 light_from_world = look_at({}, direction, any_perpendicular_up(direction));
  Transform to_light(light_from_world);
  Vec3 scene_lo{1e30f, 1e30f, 1e30f}, scene_hi = -scene_lo;
  for (Vec3 c : corners(box)) {
    Vec3 q = to_light.point(c);
    scene_lo = min(scene_lo, q);
    scene_hi = max(scene_hi, q);
  }
  // A receiver can only be shadowed where a caster lies over it along
  // the rays, so the map need only cover the casters' footprint.
  Scene::Bounds casters = caster_footprint(scene, to_light, -direction, object_boxes);
  if (!casters.empty()) {
    scene_lo.x = std::max(scene_lo.x, casters.lo.x);
    scene_lo.y = std::max(scene_lo.y, casters.lo.y);
    scene_hi.x = std::min(scene_hi.x, casters.hi.x);
    scene_hi.y = std::min(scene_hi.y, casters.hi.y);
  }
  // The part of the scene the camera sees: its frustum's box in light
  // space, cut by the scene's. Every caster along the rays is kept:
  // depth spans the whole scene.
  Mat4 world_from_clip;
  Vec3 view_lo = scene_lo, view_hi = scene_hi;
  if (invert(camera.raster.clip_from_world, world_from_clip)) {
    Vec3 lo{1e30f, 1e30f, 1e30f}, hi = -lo;
    for (int i = 0; i < 8; ++i) {
      Vec4 c =
          world_from_clip * Vec4{i & 1 ? 1.f : -1.f, i & 2 ? 1.f : -1.f, i & 4 ? 1.f : -1.f, 1};
      Vec3 q = to_light.point(c.xyz() / c.w);
      lo = min(lo, q);
      hi = max(hi, q);
    }
    view_lo = max(lo, scene_lo);
    view_hi = min(hi, scene_hi);
    if (view_lo.x >= view_hi.x || view_lo.y >= view_hi.y) {
      view_lo = scene_lo;
      view_hi = scene_hi;
    }
  }
  float extent = std::max({view_hi.x - view_lo.x, view_hi.y - view_lo.y, 1e-4f});
  float pad = extent * 4.0f / float(resolution);  // room for the filter kernel
  float depth_pad = (scene_hi.z - scene_lo.z) * 0.01f + 1e-4f;
  out.push_back(orthographic(view_lo.x - pad, view_hi.x + pad, view_lo.y - pad, view_hi.y + pad,
                             -scene_hi.z - depth_pad, -scene_lo.z + depth_pad) *
                light_from_world);
  if (texel_sizes) texel_sizes->push_back((extent + 2 * pad) / float(resolution));
}

// A cone of rays: one perspective view down its axis, or a cube when it is
// wider than one view can reach.
void append_cone(const ConeOfRays& cone, const Scene::Bounds& box, int resolution,
                 std::vector<Mat4>& out, std::vector<float>* texel_sizes) {
  float cutoff = std::acos(std::clamp(cone.cos_half_angle, -1.0f, 1.0f)) * 180 / kPi;
  if (cutoff > kWidestSpotMap) return append_cube(cone.apex, box, resolution, out, texel_sizes);
  float near, far;
  depth_range(cone.apex, box, near, far);
  float half = std::atan(std::tan(radians(cutoff)) * (1.0f + 4.0f / float(resolution)));
  out.push_back(perspective(2 * half * 180 / kPi, 1, near, far) *
                look_at(cone.apex, cone.apex + cone.axis, any_perpendicular_up(cone.axis)));
  if (texel_sizes) texel_sizes->push_back(2 * std::tan(half) / float(resolution));
}

}  // namespace

std::vector<Mat4> shadow_projections(const Light& light, const Scene& scene,
                                     const Scene::Bounds& box, const Frame& camera,
                                     std::vector<float>* texel_sizes,
                                     const std::vector<Scene::Bounds>* boxes) {
  std::vector<Mat4> out;
  const int resolution = light.shadow->resolution;
  std::visit(
      Overloaded{
          [&](const ParallelRays& rays) {
            append_orthographic(rays.direction, scene, box, boxes ? *boxes : object_boxes(scene),
                                camera, resolution, out, texel_sizes);
          },
          [&](const ConeOfRays& cone) { append_cone(cone, box, resolution, out, texel_sizes); },
          [&](const RaysFromPoint& rays) {
            append_cube(rays.position, box, resolution, out, texel_sizes);
          },
      },
      light.shadow_coverage());
  return out;
}

std::vector<Scene::Bounds> object_boxes(const Scene& scene) {
  std::vector<Scene::Bounds> out;
  out.reserve(scene.instances.size());
  for (const Instance& inst : scene.instances) out.push_back(mesh_box(*inst.mesh));
  return out;
}

int shadow_view_count(const Light& light) {
  return std::visit(Overloaded{[](const ParallelRays&) { return 1; },
                               [](const ConeOfRays& cone) {
                                 float cutoff =
                                     std::acos(std::clamp(cone.cos_half_angle, -1.0f, 1.0f)) * 180 /
                                     kPi;
                                 return cutoff > kWidestSpotMap ? 6 : 1;
                               },
                               [](const RaysFromPoint&) { return 6; }},
                    light.shadow_coverage());
}

// What a shadow view's depths depend on besides its projection and the
// light's settings: each instance's mesh (held, so that no other mesh can
// take its address), transform, and what the depth-only pass reads of its
// material (culling, and blended casters being skipped).
struct CasterKey {
  std::shared_ptr<const Mesh> mesh;
  Mat4 world;
  bool double_sided = false;
  AlphaMode alpha_mode = AlphaMode::opaque;
  bool operator==(const CasterKey& o) const {
    return mesh == o.mesh && world.m == o.world.m && double_sided == o.double_sided &&
           alpha_mode == o.alpha_mode;
  }
};

// A light's map as last rendered: the views' projections and its settings.
struct RenderedMap {
  std::vector<Mat4> projections;
  ShadowSettings settings;
  bool same(const std::vector<Mat4>& p, const ShadowSettings& s) const {
    if (p.size() != projections.size()) return false;
    for (std::size_t v = 0; v < p.size(); ++v)
      if (p[v].m != projections[v].m) return false;
    return s.resolution == settings.resolution && s.bias == settings.bias &&
           s.slope_bias == settings.slope_bias && s.filter == settings.filter &&
           s.kernel == settings.kernel && s.normal_offset == settings.normal_offset;
  }
};

struct ShadowPassMemory {
  std::vector<Draw> draws;           // positions only: the main pass's keep their varyings
  std::vector<DrawCulling> culling;  // the view's being rendered
  std::size_t culled_triangles = 0;  // in the last render
  std::vector<std::unique_ptr<TileBuffer>> tiles;
  // For reusing a map from frame to frame: a view is rendered again only
  // when its casters, projection or settings changed. Masked casters
  // (their alpha test reads textures) always render again.
  std::vector<CasterKey> casters;
  Scene::Bounds box;                        // the scene's, for `casters`
  std::vector<Scene::Bounds> object_boxes;  // each instance's mesh's, for `casters`
  std::vector<RenderedMap> rendered;        // per light
  std::size_t reused_views = 0;             // in the last render
};

namespace {

// The casters' keys, or false when a caster's alpha test makes them not
// enough to tell.
bool caster_keys(const Scene& scene, std::vector<CasterKey>& out) {
  out.clear();
  for (const Instance& inst : scene.instances) {
    const Material& m = scene.materials[inst.material];
    if (m.alpha_mode == AlphaMode::mask) return false;
    out.push_back({inst.mesh, inst.world_from_object.matrix(), m.double_sided, m.alpha_mode});
  }
  return true;
}

// The clusters that the view `projection` of a light with `coverage` culls
// (cull/cluster_cull.h), counted in memory.culled_triangles.
const std::vector<DrawCulling>* cull_view(const Scene& scene, const ShadowCoverage& coverage,
                                          Vec3 light_position, const Mat4& projection,
                                          ClusterCache& clusters, ThreadPool& pool,
                                          ShadowPassMemory& memory) {
  // A directional light's rays all run one way; the others start at the
  // light (a cube's faces too).
  const auto* rays = std::get_if<ParallelRays>(&coverage);
  const DepthView view{projection, rays != nullptr, rays ? rays->direction : light_position};
  cull_clusters(scene, view, clusters, pool, memory.culling);
  for (const DrawCulling& c : memory.culling) memory.culled_triangles += c.culled_triangles;
  return &memory.culling;
}

}  // namespace

ShadowRenderer::ShadowRenderer() : memory_(std::make_unique<ShadowPassMemory>()) {}
ShadowRenderer::~ShadowRenderer() = default;

std::size_t ShadowRenderer::reused_views() const {
  return memory_->reused_views;
}

std::size_t ShadowRenderer::culled_triangles() const {
  return memory_->culled_triangles;
}

void ShadowRenderer::render(const Scene& scene, const Frame& camera, ThreadPool& pool,
                            std::vector<ShadowMap>& maps, SetupFrame& setup, ClusterCache* clusters,
                            bool reuse) {
  maps.resize(camera.lights.size());
  while (memory_->tiles.size() < std::size_t(pool.size()))
    memory_->tiles.push_back(std::make_unique<TileBuffer>());
  // The scene's box is a pass over every vertex: only for frames with
  // shadows, and kept while the casters' keys (every instance's mesh and
  // transform) are the last frame's, which it depends on alone.
  const bool any_shadow = std::any_of(camera.lights.begin(), camera.lights.end(),
                                      [](const Light& l) { return l.shadow.has_value(); });
  std::vector<CasterKey> casters;
  const bool keyed = any_shadow && caster_keys(scene, casters);
  const bool unmoved = keyed && casters == memory_->casters;
  const bool same_casters = reuse && unmoved;
  // So are the meshes' boxes that fit a directional light's map to its
  // casters, another pass over every vertex.
  if (!unmoved) {
    memory_->box = any_shadow ? scene.world_bounds() : Scene::Bounds{};
    memory_->object_boxes = any_shadow ? object_boxes(scene) : std::vector<Scene::Bounds>{};
  }
  const Scene::Bounds box = memory_->box;
  memory_->casters = keyed ? std::move(casters) : std::vector<CasterKey>{};
  memory_->rendered.resize(camera.lights.size());
  memory_->reused_views = 0;
  memory_->culled_triangles = 0;
  for (std::size_t l = 0; l < camera.lights.size(); ++l) {
    const Light& light = camera.lights[l];
    ShadowMap& map = maps[l];
    RenderedMap& rendered = memory_->rendered[l];
    if (!light.shadow || box.empty()) {
      map.views.clear();
      rendered.projections.clear();
      continue;
    }
    map.settings = *light.shadow;
    map.resolution = light.shadow->resolution;
    const ShadowCoverage coverage = light.shadow_coverage();
    map.light_position =
        std::visit(Overloaded{[](const ParallelRays&) { return Vec3{}; },
                              [](const ConeOfRays& cone) { return cone.apex; },
                              [](const RaysFromPoint& rays) { return rays.position; }},
                   coverage);
    std::vector<float> texel_sizes;
    std::vector<Mat4> projections =
        shadow_projections(light, scene, box, camera, &texel_sizes, &memory_->object_boxes);
    // The same casters seen the same way: the depths would be these again.
    if (same_casters && map.views.size() == projections.size() &&
        rendered.same(projections, *light.shadow)) {
      for (std::size_t v = 0; v < projections.size(); ++v)
        map.views[v].texel_world_size = texel_sizes[v];
      memory_->reused_views += projections.size();
      continue;
    }
    rendered.projections = projections;
    rendered.settings = *light.shadow;
    map.views.resize(projections.size());

    // The same pipeline with a depth-only target: no lighting at the
    // vertices, depths offset by the bias, and the faces that face the light
    // (both sides for double-sided materials): a surface the camera cannot
    // see from behind does not stop light from behind either.
    RasterPass pass;
    pass.width = pass.height = map.resolution;
    pass.cull_back_faces = true;
    pass.depth_only = true;
    pass.depth_bias = light.shadow->bias;
    pass.depth_slope_bias = light.shadow->slope_bias;
    for (std::size_t v = 0; v < projections.size(); ++v) {
      ShadowView& view = map.views[v];
      view.clip_from_world = projections[v];
      view.texel_world_size = texel_sizes[v];
      view.perspective = !std::holds_alternative<ParallelRays>(coverage);
      pass.clip_from_world = projections[v];
      const std::vector<DrawCulling>* culling =
          clusters ? cull_view(scene, coverage, map.light_position, projections[v], *clusters, pool,
                               *memory_)
                   : nullptr;
      process_vertices(scene, pass.clip_from_world, nullptr, culling, pool, memory_->draws);
      setup_frame(memory_->draws, pass, pool, setup);
      const int res = map.resolution;
      view.depth.resize(std::size_t(res) * std::size_t(res));
      view.slope.resize(view.depth.size());
      pool.parallel_for(std::size_t(setup.grid.count()), [&](std::size_t t, int worker) {
        TileBuffer& tile = *memory_->tiles[std::size_t(worker)];
        rasterize_tile(setup, int(t) % setup.grid.tiles_x, int(t) / setup.grid.tiles_x, tile);
        // Streamed past the cache: the lookups read the map only after the
        // main pass's setup, whose triangles evict it from the cache anyway
        // (32 MB of depths and slopes at 2048^2), and a cached store first
        // reads its line from memory.
        for (int y = 0; y < tile.height; ++y) {
          std::size_t row = std::size_t(tile.y0 + y) * std::size_t(res) + std::size_t(tile.x0);
          stream_floats(&tile.depth[y * kTileSize], &view.depth[row], std::size_t(tile.width));
          stream_floats(&tile.slope[y * kTileSize], &view.slope[row], std::size_t(tile.width));
        }
        stream_fence();
      });
    }
  }
}

}  // namespace illum
