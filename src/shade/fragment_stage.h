// Stage 5, shading of one tile's visible samples. Samples are grouped by
// draw, in scan order, and shaded as batches of up to kBatchSize samples of
// any of the draw's triangles: the material, the shading model and every
// light are dispatched once per batch, never per sample, and batches stay
// full however small the triangles are. (Flat shading, which lights each
// triangle once, batches the samples of one triangle.)
#pragma once

#include <vector>

#include "raster/rasterizer.h"
#include "shade/aov_tile.h"
#include "shade/illumination.h"

namespace illum {

// A visible sample and the triangle that covers it. A batch holds samples
// of one draw (one material), each with its own triangle.
struct Fragment {
  int index;   // in the tile's buffers
  int sx, sy;  // sample coordinates
  const SetupTriangle* triangle;
  const SetupChunk* chunk;
};

// Per-thread working memory of shade_tile, kept between tiles so that the
// frame allocates nothing per tile.
struct ShadingScratch {
  // The tile's visible samples by draw, and the draws that have any.
  std::vector<std::vector<Fragment>> fragments_by_draw;
  std::vector<uint32_t> draws_in_tile;
  std::vector<Fragment> tile_fragments;        // a tile of one draw's visible samples
  std::vector<float> visibility;               // [shadowed light][sample of the batch]
  std::vector<const float*> light_visibility;  // per light: its row of `visibility`, or null
  // Flat shading's colour at the centroid, split for texturing: [0] ambient
  // and the unshadowed lights, [1 + j] shadowed light j.
  std::vector<Rgb> flat_diffuse, flat_specular;
  SurfaceTexels brdf_texels;      // for a model that takes texels (TexturedModel), per pixel
  std::vector<Rgb> layer_colors;  // shade_layers': per blended layer, sized at first use
  // A frame that keeps AOVs: flat shading's terms at the centroid, by light
  // group as flat_diffuse, and a batch's terms; the tile's AOVs, which shade_tile fills and
  // shade_layers composites its layers' terms into; the layers' AOVs; and
  // which of the two the batches being shaded write.
  std::vector<EquationTerms> flat_terms, batch_terms;
  AovTile aovs, layer_aovs;
  AovTile* aov_target = nullptr;
};

// Writes the linear colour of every sample of `tile` to colors[row * kTileSize + col]:
// the background where no triangle is visible. A frame that keeps AOVs
// also fills scratch.aovs.
void shade_tile(const Frame& frame, const std::vector<Draw>& draws, const TileBuffer& tile,
                ShadingScratch& scratch, Rgb* colors);

// After shade_tile: shades every blended layer that rasterize_blended_tile
// kept and composites each sample's layers back to front over its colour.
void shade_layers(const Frame& frame, const std::vector<Draw>& draws, const TileBuffer& tile,
                  const LayerBuffer& layers, ShadingScratch& scratch, Rgb* colors);

}  // namespace illum
