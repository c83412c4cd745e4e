// Stage 5, shading of one tile's visible samples. Samples are grouped by the
// triangle that covers them, and each group is shaded as batches: the
// triangle's material, shading model and every light are dispatched once per
// batch, never per sample.
#pragma once

#include <vector>

#include "raster/rasterizer.h"
#include "shade/illumination.h"

namespace illum {

// Per-thread working memory of shade_tile, kept between tiles so that the
// frame allocates nothing per tile.
struct ShadingScratch {
  std::vector<uint64_t> keys;     // (triangle id << 32 | sample index) of the visible samples
  std::vector<float> visibility;  // [shadowed light][sample of the batch]
  std::vector<const float*> light_visibility;  // per light: its row of `visibility`, or null
  // Flat shading's colour at the centroid, split for texturing: [0] ambient
  // and the unshadowed lights, [1 + j] shadowed light j.
  std::vector<Rgb> flat_diffuse, flat_specular;
  CookTorranceTexels brdf_texels;  // a textured Cook-Torrance material's, per pixel
};

// Writes the linear colour of every sample of `tile` to colors[row * kTileSize + col]:
// the background where no triangle is visible.
void shade_tile(const Frame& frame, const std::vector<Draw>& draws, const SetupFrame& setup,
                const TileBuffer& tile, ShadingScratch& scratch, Rgb* colors);

}  // namespace illum
