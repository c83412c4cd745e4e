// What a frame will need in memory, added up from the scene before any of
// it is allocated, so that a frame over the budget (`--max-memory`) is
// refused at once with what needs how much, instead of running out of
// memory minutes later.
#pragma once

#include <cstdint>
#include <string>

#include "illum/render.h"
#include "illum/scene.h"

namespace illum {

struct FrameMemoryEstimate {
  std::uint64_t meshes = 0;       // every distinct mesh's arrays
  std::uint64_t textures = 0;     // every distinct texture's mip pyramid
  std::uint64_t shadow_maps = 0;  // depth and slope per texel, per view
  std::uint64_t geometry = 0;     // per instance: vertices (clip, varyings), setup triangles
  std::uint64_t image = 0;        // the linear image, its 8-bit encoding, the tiles' counts
  std::size_t shadowed_lights = 0;

  std::uint64_t total() const;
  // "meshes 1.2 MiB, textures 0 bytes, shadow maps 312.5 GiB for 10000
  // lights, ..." for messages.
  std::string breakdown() const;
};

// `aovs`: those the frame keeps (RenderOptions::aovs), each an image more.
FrameMemoryEstimate estimate_frame_memory(const Scene& scene, int width, int height, int samples,
                                          ShadingModel shading, const std::vector<Aov>& aovs = {});

// Throws InputError naming the scene when the estimate exceeds `budget`.
void check_frame_memory(const Scene& scene, int width, int height, int samples,
                        ShadingModel shading, std::uint64_t budget,
                        const std::vector<Aov>& aovs = {});

}  // namespace illum
