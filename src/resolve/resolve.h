// Stage 6, resolve: the k x k samples of each pixel are averaged in linear
// light (spec, "Anti-aliasing"), straight from a shaded tile into the image.
#pragma once

#include "illum/image.h"
#include "raster/rasterizer.h"

namespace illum {

void resolve_tile(const TileBuffer& tile, const Rgb* colors, int samples_per_side,
                  LinearImage& image);

}  // namespace illum
