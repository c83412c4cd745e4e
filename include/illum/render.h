// Rendering a loaded scene: a shadow pass for every light with a shadow
// block (the same pipeline into a depth-only target), then the pipeline
// vertex -> clip -> setup -> raster -> shade -> resolve, tiled and
// multi-threaded (docs/architecture.md). The image is the same, bit for bit,
// whatever the number of threads.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "illum/aov.h"
#include "illum/image.h"
#include "illum/scene.h"

namespace illum {

class ThreadPool;
struct FrameMemory;

// Command-line overrides of the scene file (spec, "The command line").
struct RenderOptions {
  std::optional<int> width, height, samples;
  std::optional<ShadingModel> shading;
  // Bytes a frame may need: the scene's meshes and textures, shadow maps,
  // the per-frame vertex and triangle buffers, the image. A frame whose
  // estimate exceeds it is refused (InputError) before anything is
  // allocated; `illum render --max-memory`.
  std::uint64_t max_memory = std::uint64_t(-1);
  // The AOVs to keep (illum/aov.h), read after the render from
  // Renderer::aov_images(). None: the render keeps nothing but its image,
  // and costs nothing more.
  std::vector<Aov> aovs;
  // Keep what did not change since the frame before: a light's shadow map
  // while nothing casting into it moved, nor the light (docs/architecture.md,
  // "Shadow pass"), and an unmoved instance's world-space vertices, which
  // are then only projected again. The image is the same bits either way.
  // Off: every frame does all its work, as a benchmark against another
  // renderer that does must (`illum bench`, bench/versus_llvmpipe).
  bool reuse_unchanged = true;
};

// `illum`'s default memory budget: 80% of the smaller of the physical
// memory and the address-space limit (RLIMIT_AS).
std::uint64_t default_memory_budget();

struct NamedImage {
  std::string name;
  Image8 image;
};

struct NamedLinearImage {
  std::string name;
  LinearImage image;
};

struct RenderStats {
  std::size_t shadow_views = 0;  // depth images rendered for shadows (a cube map counts 6)
  // Of those, the ones kept from the frame before: nothing that casts into
  // them moved, nor the light (docs/architecture.md, "Shadow pass").
  std::size_t shadow_views_reused = 0;
  // Wall times: prefiltering the environment (0 but on the frame that
  // meets a new map), the shadow pass, then the main pass's stages (vertex
  // processing; clipping, setup and binning; rasterizing, shading and
  // resolving the tiles), and the whole frame.
  double environment_ms = 0;
  double shadow_pass_ms = 0;
  double vertex_ms = 0, setup_ms = 0, tiles_ms = 0;
  double frame_ms = 0;
  std::size_t triangles_submitted = 0;
  // Back faces culled in clusters before vertex processing, from a mesh's
  // second frame on (of the submitted; setup culls the other back faces).
  std::size_t triangles_culled_in_clusters = 0;
  // The same in the shadow pass, summed over the views it rendered: back
  // faces from the light and clusters outside a view's frustum.
  std::size_t shadow_triangles_culled_in_clusters = 0;
  // Vertex blocks whose world-space varyings were kept from the frame
  // before (their instance did not move): only projected again.
  std::size_t vertex_blocks_kept = 0;
  std::size_t triangles_rasterized = 0;  // after culling and clipping
  std::size_t samples_shaded = 0;        // opaque samples and blended fragments
  // Fragments of blended surfaces composited, and those dropped beyond the
  // per-sample layer budget (docs/architecture.md, "Transparency").
  std::size_t blended_fragments = 0, blended_fragments_dropped = 0;
};

class Renderer {
 public:
  // `threads` <= 0: one per hardware thread.
  explicit Renderer(int threads = 0);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  int threads() const;
  LinearImage render(const Scene& scene, const RenderOptions& options = {},
                     RenderStats* stats = nullptr);
  // The same into `image`, reusing its memory: a frame of the size before
  // allocates nothing.
  void render(const Scene& scene, const RenderOptions& options, LinearImage& image,
              RenderStats* stats = nullptr);

  // The shadow maps of the last render (the lecture's "scene as seen from
  // the light source") as grey images, near black and far white, named
  // "light<i>" or, for cube maps, "light<i>_<face>" (px, nx, py, ny, pz, nz).
  std::vector<NamedImage> shadow_map_images() const;
  // The same greys unquantized, in [0, 1] (each channel alike), for EXR and
  // 16-bit PNG: shadow_map_images() is these, quantize()d.
  std::vector<NamedLinearImage> shadow_map_depth_images() const;
  // The AOVs the last render's options asked for, in the order asked
  // (visibility: one image per light with a shadow map, by light index).
  const AovImages& aov_images() const;

 private:
  std::unique_ptr<ThreadPool> pool_;
  // Every stage's buffers, kept from frame to frame so that a frame of the
  // same scene allocates nothing.
  std::unique_ptr<FrameMemory> memory_;
};

}  // namespace illum
