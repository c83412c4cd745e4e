#include "render/memory_estimate.h"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <set>

#include "core/memory_budget.h"
#include "illum/error.h"
#include "setup/setup_stage.h"
#include "setup/triangle_setup.h"
#include "shadow/shadow_map.h"
#include "vertex/vertex_stage.h"

namespace illum {

namespace {

// setup_frame's chunks (src/setup/setup_stage.cpp): each keeps a start per tile.
constexpr std::uint64_t kTrianglesPerChunk = 16384;

// What one vertex of an instance takes while the frame is drawn: its clip
// position (in the main pass and the shadow pass), its varyings, its
// Gouraud colours, its screen position and outcode. A masked material's
// vertices keep their varyings in the shadow pass too, for the alpha test.
std::uint64_t frame_vertex_bytes(const Mesh& m, const Material& material, ShadingModel shading) {
  const std::uint64_t passes = material.alpha_mode == AlphaMode::mask ? 2 : 1;
  std::uint64_t bytes =
      2 * sizeof(Vec4) + passes * sizeof(SurfaceVaryings) + sizeof(ScreenVertex) + 1;
  // process_vertices keeps the extra stream for any of the three.
  if (!m.uvs1.empty() || !m.tangents.empty() || !m.colors.empty())
    bytes += passes * sizeof(ExtraVaryings);
  if (shading == ShadingModel::gouraud) bytes += kMaxGouraudColors * sizeof(Rgb);
  return bytes;
}

// A triangle's setup, its (tile, triangle) pair while binning and its
// entry in the tile's list: one tile each (a triangle over many tiles
// takes more, which no count before setup can know).
constexpr std::uint64_t kFrameTriangleBytes =
    sizeof(SetupTriangle) + 2 * sizeof(uint32_t) + sizeof(uint32_t);

void add_scene(const Scene& scene, ShadingModel shading, FrameMemoryEstimate& e,
               std::uint64_t& chunks) {
  std::set<const Mesh*> meshes;
  for (const Instance& instance : scene.instances) {
    const Mesh& m = *instance.mesh;
    if (meshes.insert(&m).second) e.meshes += mesh_bytes(m);
    e.geometry +=
        m.positions.size() * frame_vertex_bytes(m, scene.materials[instance.material], shading) +
        m.triangle_count() * kFrameTriangleBytes;
    chunks += (m.triangle_count() + kTrianglesPerChunk - 1) / kTrianglesPerChunk;
  }
  // Every map a material holds (emission, occlusion and opacity included),
  // each distinct image once, as `--stats` counts them.
  e.textures = scene_size(scene).texture_bytes;
}

}  // namespace

std::uint64_t FrameMemoryEstimate::total() const {
  std::uint64_t sum = 0;
  for (std::uint64_t part : {meshes, textures, shadow_maps, geometry, image})
    sum = part > kNoMemoryLimit - sum ? kNoMemoryLimit : sum + part;
  return sum;
}

std::string FrameMemoryEstimate::breakdown() const {
  return "meshes " + bytes_text(meshes) + ", textures " + bytes_text(textures) + ", shadow maps " +
         bytes_text(shadow_maps) + " for " + std::to_string(shadowed_lights) +
         (shadowed_lights == 1 ? " light" : " lights") + ", vertex and triangle buffers " +
         bytes_text(geometry) + ", image " + bytes_text(image);
}

FrameMemoryEstimate estimate_frame_memory(const Scene& scene, int width, int height, int samples,
                                          ShadingModel shading, const std::vector<Aov>& aovs) {
  FrameMemoryEstimate e;
  std::uint64_t chunks = 0;
  add_scene(scene, shading, e, chunks);
  if (scene.lights)
    for (const Light& light : *scene.lights) {
      if (!light.shadow) continue;
      ++e.shadowed_lights;
      const std::uint64_t texels = std::uint64_t(light.shadow->resolution) *
                                   std::uint64_t(light.shadow->resolution) *
                                   std::uint64_t(shadow_view_count(light));
      e.shadow_maps += saturating_product(texels, 2 * sizeof(float));  // depth and slope
    }
  const std::uint64_t pixels = std::uint64_t(width) * std::uint64_t(height);
  const std::uint64_t side = samples >= 16 ? 4 : (samples >= 4 ? 2 : 1);
  const std::uint64_t tiles = ((std::uint64_t(width) * side + kTileSize - 1) / kTileSize) *
                              ((std::uint64_t(height) * side + kTileSize - 1) / kTileSize);
  // The linear image and its 8-bit encoding; per tile a count and, per
  // chunk of triangles, where its list starts.
  e.image = pixels * (sizeof(Rgb) + 3) + tiles * (sizeof(std::size_t) + 4 * (chunks + 1));
  // Each AOV's image (visibility's per shadowed light) and their coverage.
  std::uint64_t aov_images = aovs.empty() ? 0 : 1;
  for (Aov aov : aovs) aov_images += aov == Aov::visibility ? e.shadowed_lights : 1;
  e.image += saturating_product(pixels, aov_images * sizeof(Rgb));
  return e;
}

void check_frame_memory(const Scene& scene, int width, int height, int samples,
                        ShadingModel shading, std::uint64_t budget, const std::vector<Aov>& aovs) {
  if (budget == kNoMemoryLimit) return;
  FrameMemoryEstimate e = estimate_frame_memory(scene, width, height, samples, shading, aovs);
  if (e.total() > budget)
    throw InputError(scene.source, "",
                     over_budget("the frame (" + e.breakdown() + ")", e.total(), 0, budget));
}

std::uint64_t default_memory_budget() {
  std::uint64_t limit = kNoMemoryLimit;
  const long pages = sysconf(_SC_PHYS_PAGES), page_size = sysconf(_SC_PAGE_SIZE);
  if (pages > 0 && page_size > 0) limit = std::uint64_t(pages) * std::uint64_t(page_size);
  struct rlimit address_space;
  if (getrlimit(RLIMIT_AS, &address_space) == 0 && address_space.rlim_cur != RLIM_INFINITY)
    limit = std::min<std::uint64_t>(limit, address_space.rlim_cur);
  return limit == kNoMemoryLimit ? limit : limit / 5 * 4;
}

}  // namespace illum
