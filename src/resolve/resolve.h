// Stage 6, resolve: the k x k samples of each pixel are averaged in linear
// light (spec, "Anti-aliasing"), straight from a shaded tile into the image.
#pragma once

#include "illum/image.h"
#include "raster/rasterizer.h"
#include "shade/aov_tile.h"

namespace illum {

void resolve_tile(const TileBuffer& tile, const Rgb* colors, int samples_per_side,
                  LinearImage& image);

// The images a frame's AOVs resolve into; null for those not asked for.
struct AovTargets {
  LinearImage* colors[kColorAovs] = {};
  LinearImage* depth = nullptr;
  std::vector<LinearImage*> visibility;  // per shadowed light (Frame::groups)
  LinearImage* coverage = nullptr;       // always, with any AOV
};

// The tile's AOVs into their images: the colour AOVs and the lit fractions
// averaged over the pixel's samples as the colour is; depth averaged over
// the samples a surface covers (infinity where none does).
void resolve_aov_tile(const TileBuffer& tile, const AovTile& aovs, int samples_per_side,
                      const AovTargets& targets);

}  // namespace illum
