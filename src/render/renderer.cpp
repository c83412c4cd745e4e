// One frame through the pipeline. Each stage is a function over the previous
// stage's output; the only shared mutable state is each tile's own output.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>

#include "core/assert.h"
#include "core/thread_pool.h"
#include "illum/error.h"
#include "illum/render.h"
#include "raster/rasterizer.h"
#include "render/frame.h"
#include "render/memory_estimate.h"
#include "resolve/resolve.h"
#include "setup/setup_stage.h"
#include "shade/fragment_stage.h"
#include "shadow/shadow_map.h"
#include "vertex/vertex_stage.h"

namespace illum {

Frame make_frame(const Scene& scene, int width, int height, int samples, ShadingModel shading) {
  Frame f;
  f.raster.width = width;
  f.raster.height = height;
  f.raster.samples_per_side = samples >= 16 ? 4 : (samples >= 4 ? 2 : 1);
  f.camera = resolve_camera(scene, width, height);
  f.eye = f.camera.position;
  f.raster.clip_from_world =
      perspective(f.camera.fov_y, float(width) / float(height), f.camera.near, f.camera.far) *
      look_at(f.camera.position, f.camera.target, f.camera.up);
  f.lights = resolve_lights(scene, f.camera);
  f.groups.unshadowed = f.lights;
  f.shadows.assign(f.lights.size(), nullptr);
  f.ambient = scene.ambient;
  f.fog = scene.fog;
  f.shading = shading;
  f.background = scene.image.background;
  // The camera's rays (the inverse of look_at and perspective): samples at
  // (sx + 1/2) / (k W) across the image, as the rasterizer places them.
  const Vec3 forward = normalize(f.camera.target - f.camera.position);
  const Vec3 right = normalize(cross(forward, f.camera.up));
  const Vec3 up = cross(right, forward);
  const float tan_y = std::tan(radians(f.camera.fov_y) / 2);
  const float tan_x = tan_y * float(width) / float(height);
  const float sw = float(f.raster.sample_width()), sh = float(f.raster.sample_height());
  f.rays.step_x = right * (2 * tan_x / sw);
  f.rays.step_y = up * (-2 * tan_y / sh);
  f.rays.corner = forward - right * tan_x + up * tan_y;
  f.view_axis = forward;
  return f;
}

struct TileScratch {
  TileBuffer tile;
  ShadingScratch shading;
  LayerBuffer layers;  // empty until a frame has blended surfaces
  Rgb colors[kTileSize * kTileSize];
};

// The prefiltered environment of the last scene rendered, kept while its
// map lives and its colour stays (Renderer::render reuses it).
struct EnvironmentCache {
  std::weak_ptr<const EnvironmentMap> source;
  std::optional<Rgb> color;  // a uniform environment's
  std::shared_ptr<const PrefilteredEnvironment> prefiltered;

  const PrefilteredEnvironment& get(const Environment& e, ThreadPool& pool) {
    const bool same =
        prefiltered && (e.map ? !color && source.lock() == e.map : color && *color == e.color);
    if (!same) {
      auto map = e.map ? e.map : uniform_environment_map(e.color);
      prefiltered = std::make_shared<const PrefilteredEnvironment>(map, pool);
      source = e.map;
      color = e.map ? std::nullopt : std::optional<Rgb>(e.color);
    }
    return *prefiltered;
  }
};

// Per tile, for the stats: counted apart, since neighbouring tiles' counts
// would share a cache line.
struct TileCounts {
  std::size_t visible = 0, blended = 0, dropped = 0;
};

struct FrameMemory {
  EnvironmentCache environment;
  ShadowRenderer shadow_renderer;
  std::vector<ShadowMap> shadow_maps;
  std::vector<Draw> draws;
  ClusterCache clusters;
  std::vector<DrawCulling> culling;
  SetupFrame setup;
  std::vector<std::unique_ptr<TileScratch>> tiles;  // one per worker
  std::vector<TileCounts> counts;                   // per tile, for the stats
  AovImages aovs;
};

namespace {

// The AOV images `asked` for, sized and named, and the targets that
// resolve_aov_tile writes them through.
AovTargets prepare_aov_images(const std::vector<Aov>& asked, const Frame& frame, AovImages& out) {
  out = {};
  out.near = frame.camera.near;
  out.far = frame.camera.far;
  const int width = frame.raster.width, height = frame.raster.height;
  auto image = [&](Aov aov, int light) {
    AovImage a;
    a.aov = aov;
    a.light = light;
    a.image.width = width;
    a.image.height = height;
    a.image.pixels.resize(std::size_t(width) * std::size_t(height));
    out.images.push_back(std::move(a));
  };
  for (Aov aov : asked) {
    if (std::any_of(out.images.begin(), out.images.end(),
                    [&](const AovImage& a) { return a.aov == aov; }))
      continue;
    if (aov != Aov::visibility) {
      image(aov, -1);
      continue;
    }
    for (std::size_t l = 0; l < frame.lights.size(); ++l)
      if (frame.shadows[l]) image(aov, int(l));
  }
  out.coverage.width = width;
  out.coverage.height = height;
  out.coverage.pixels.resize(std::size_t(width) * std::size_t(height));
  // Pointers once every image is in place.
  AovTargets targets;
  targets.coverage = &out.coverage;
  targets.visibility.assign(frame.groups.maps.size(), nullptr);
  for (AovImage& a : out.images) {
    if (a.aov == Aov::depth) {
      targets.depth = &a.image;
    } else if (a.aov == Aov::visibility) {
      // The shadowed lights' order is the lights' (render()'s grouping).
      const auto j = std::count_if(frame.shadows.begin(), frame.shadows.begin() + a.light,
                                   [](const ShadowMap* m) { return m != nullptr; });
      targets.visibility[std::size_t(j)] = &a.image;
    } else {
      targets.colors[int(a.aov)] = &a.image;
    }
  }
  return targets;
}

// The frame's lights split by whether the shadow pass gave them a map.
void group_lights(const Scene& scene, std::vector<ShadowMap>& maps, Frame& frame) {
  frame.groups.unshadowed.clear();
  for (std::size_t l = 0; l < frame.lights.size(); ++l) {
    if (maps[l].views.empty()) {
      frame.groups.unshadowed.push_back(frame.lights[l]);
      continue;
    }
    frame.shadows[l] = &maps[l];
    frame.groups.shadowed.push_back(frame.lights[l]);
    frame.groups.maps.push_back(&maps[l]);
  }
  ILLUM_ASSERT(
      frame.groups.maps.size() == frame.groups.shadowed.size() &&
          frame.groups.unshadowed.size() + frame.groups.shadowed.size() == frame.lights.size(),
      "every light is in one group, each shadowed one with its map");
  if (frame.shading == ShadingModel::gouraud &&
      frame.groups.shadowed.size() > std::size_t(kMaxGouraudShadowedLights))
    throw InputError(scene.source, "lights",
                     "Gouraud shading takes at most " + std::to_string(kMaxGouraudShadowedLights) +
                         " lights with shadows");
}

}  // namespace

Renderer::Renderer(int threads)
    : pool_(std::make_unique<ThreadPool>(threads)), memory_(std::make_unique<FrameMemory>()) {
  for (int i = 0; i < pool_->size(); ++i) memory_->tiles.push_back(std::make_unique<TileScratch>());
}
Renderer::~Renderer() = default;
int Renderer::threads() const {
  return pool_->size();
}

LinearImage Renderer::render(const Scene& scene, const RenderOptions& options, RenderStats* stats) {
  LinearImage image;
  render(scene, options, image, stats);
  return image;
}

void Renderer::render(const Scene& scene, const RenderOptions& options, LinearImage& image,
                      RenderStats* stats) {
  const auto frame_start = std::chrono::steady_clock::now();
  const int width = options.width.value_or(scene.image.width);
  const int height = options.height.value_or(scene.image.height);
  const int samples = options.samples.value_or(scene.image.samples);
  const ShadingModel shading = options.shading.value_or(scene.shading);
  // Before anything is allocated: a frame over the budget is refused at once.
  check_frame_memory(scene, width, height, samples, shading, options.max_memory, options.aovs);
  Frame frame = make_frame(scene, width, height, samples, shading);
  if (scene.environment)
    frame.environment.emplace(*scene.environment,
                              memory_->environment.get(*scene.environment, *pool_));
  const auto environment_end = std::chrono::steady_clock::now();

  // Shadow pass: every shadowed light's depth map, before the main pass.
  std::vector<ShadowMap>& maps = memory_->shadow_maps;
  // One frame of the cluster cache for both passes: a mesh's clusters are
  // built in the second frame that draws it, whichever pass asks first.
  memory_->clusters.begin_frame();
  memory_->shadow_renderer.render(scene, frame, *pool_, maps, memory_->setup, &memory_->clusters,
                                  options.reuse_unchanged);
  const auto shadow_end = std::chrono::steady_clock::now();
  group_lights(scene, maps, frame);

  frame.keeps_aovs = !options.aovs.empty();
  AovTargets aov_targets;
  if (frame.keeps_aovs)
    aov_targets = prepare_aov_images(options.aovs, frame, memory_->aovs);
  else
    memory_->aovs = {};

  std::vector<Draw>& draws = memory_->draws;
  cull_clusters(scene, frame.eye, frame.raster.cull_back_faces, memory_->clusters, *pool_,
                memory_->culling);
  process_vertices(scene, frame.raster.clip_from_world, &frame, &memory_->culling, *pool_, draws,
                   options.reuse_unchanged);
  const auto vertex_end = std::chrono::steady_clock::now();
  SetupFrame& setup = memory_->setup;
  setup_frame(draws, frame.raster, *pool_, setup);
  const auto setup_end = std::chrono::steady_clock::now();

  image.width = width;
  image.height = height;
  image.pixels.resize(std::size_t(width) * std::size_t(height));
  std::vector<TileCounts>& counts = memory_->counts;
  counts.assign(std::size_t(setup.grid.count()), {});
  pool_->parallel_for(std::size_t(setup.grid.count()), [&](std::size_t t, int worker) {
    TileScratch& s = *memory_->tiles[std::size_t(worker)];
    int tx = int(t) % setup.grid.tiles_x, ty = int(t) / setup.grid.tiles_x;
    rasterize_tile(setup, tx, ty, s.tile);
    shade_tile(frame, draws, s.tile, s.shading, s.colors);
    if (setup.has_blended()) {
      // Blended surfaces after every opaque one, against its depth.
      rasterize_blended_tile(setup, s.tile, s.layers);
      shade_layers(frame, draws, s.tile, s.layers, s.shading, s.colors);
      counts[t].blended = s.layers.fragments;
      counts[t].dropped = s.layers.dropped;
    }
    resolve_tile(s.tile, s.colors, frame.raster.samples_per_side, image);
    if (frame.keeps_aovs)
      resolve_aov_tile(s.tile, s.shading.aovs, frame.raster.samples_per_side, aov_targets);
    if (stats) {
      std::size_t covered = 0;
      for (int y = 0; y < s.tile.height; ++y)
        for (int x = 0; x < s.tile.width; ++x)
          covered += s.tile.triangle[y * kTileSize + x] != kNoTriangle;
      counts[t].visible = covered;
    }
  });

  if (stats) {
    *stats = {};
    using ms = std::chrono::duration<double, std::milli>;
    const auto frame_end = std::chrono::steady_clock::now();
    stats->environment_ms = ms(environment_end - frame_start).count();
    stats->shadow_pass_ms = ms(shadow_end - environment_end).count();
    stats->vertex_ms = ms(vertex_end - shadow_end).count();
    stats->setup_ms = ms(setup_end - vertex_end).count();
    stats->tiles_ms = ms(frame_end - setup_end).count();
    stats->frame_ms = ms(frame_end - frame_start).count();
    for (const ShadowMap& m : maps) stats->shadow_views += m.views.size();
    stats->shadow_views_reused = memory_->shadow_renderer.reused_views();
    stats->shadow_triangles_culled_in_clusters = memory_->shadow_renderer.culled_triangles();
    for (const Draw& d : draws) {
      stats->triangles_submitted += d.triangle_count();
      stats->vertex_blocks_kept += d.kept_blocks;
    }
    for (std::size_t d = 0; d < draws.size(); ++d)
      stats->triangles_culled_in_clusters += memory_->culling[d].culled_triangles;
    for (const SetupChunk& c : setup.chunks) stats->triangles_rasterized += c.triangles.size();
    for (const TileCounts& c : counts) {
      stats->samples_shaded += c.visible + c.blended;
      stats->blended_fragments += c.blended;
      stats->blended_fragments_dropped += c.dropped;
    }
  }
}

std::vector<NamedLinearImage> Renderer::shadow_map_depth_images() const {
  // Depth as grey: the nearest texel black, the farthest white, texels
  // nothing covered (depth 1) white as well.
  std::vector<NamedLinearImage> out;
  static const char* kFaces[6] = {"px", "nx", "py", "ny", "pz", "nz"};
  for (std::size_t l = 0; l < memory_->shadow_maps.size(); ++l) {
    const ShadowMap& map = memory_->shadow_maps[l];
    for (std::size_t v = 0; v < map.views.size(); ++v) {
      const std::vector<float>& depth = map.views[v].depth;
      float lo = 1, hi = 0;
      for (float d : depth)
        if (d < 1) {
          lo = std::min(lo, d);
          hi = std::max(hi, d);
        }
      NamedLinearImage img;
      img.name =
          "light" + std::to_string(l) + (map.views.size() == 6 ? std::string("_") + kFaces[v] : "");
      img.image.width = img.image.height = map.resolution;
      img.image.pixels.resize(depth.size());
      for (std::size_t i = 0; i < depth.size(); ++i) {
        float g = depth[i] >= 1 || hi <= lo ? 1.0f : (depth[i] - lo) / (hi - lo);
        img.image.pixels[i] = {g, g, g};
      }
      out.push_back(std::move(img));
    }
  }
  return out;
}

const AovImages& Renderer::aov_images() const {
  return memory_->aovs;
}

std::vector<NamedImage> Renderer::shadow_map_images() const {
  std::vector<NamedImage> out;
  for (NamedLinearImage& map : shadow_map_depth_images())
    out.push_back({std::move(map.name), encode(map.image, Encoding::linear)});
  return out;
}

}  // namespace illum
