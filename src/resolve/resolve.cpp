#include "resolve/resolve.h"

#include <algorithm>

namespace illum {

void resolve_tile(const TileBuffer& tile, const Rgb* colors, int k, LinearImage& image) {
  if (k == 1) {  // one sample a pixel: rows copied as they are
    for (int y = 0; y < tile.height; ++y)
      std::copy_n(
          &colors[y * kTileSize], tile.width,
          &image
               .pixels[std::size_t(tile.y0 + y) * std::size_t(image.width) + std::size_t(tile.x0)]);
    return;
  }
  const float weight = 1.0f / float(k * k);
  // Tiles start on pixel boundaries because kTileSize is a multiple of k.
  for (int py = 0; py < tile.height / k; ++py)
    for (int px = 0; px < tile.width / k; ++px) {
      Rgb sum{};
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i) sum += colors[(py * k + j) * kTileSize + px * k + i];
      int x = tile.x0 / k + px, y = tile.y0 / k + py;
      image.pixels[std::size_t(y) * std::size_t(image.width) + std::size_t(x)] = sum * weight;
    }
}

}  // namespace illum
