#include "resolve/resolve.h"

#include <cstddef>
#include <limits>

#include "core/assert.h"
#include "core/stream_floats.h"

namespace illum {

static_assert(sizeof(Rgb) == 3 * sizeof(float), "rows of Rgb are copied as floats");

void resolve_tile(const TileBuffer& tile, const Rgb* colors, int k, LinearImage& image) {
  ILLUM_ASSERT(tile.x0 % k == 0 && tile.y0 % k == 0 && tile.width % k == 0 &&
                   tile.height % k == 0 && (tile.x0 + tile.width) / k <= image.width &&
                   (tile.y0 + tile.height) / k <= image.height,
               "a tile covers whole pixels of the image");
  if (k == 1) {  // one sample a pixel: rows copied as they are
    for (int y = 0; y < tile.height; ++y)
      stream_floats(
          &colors[y * kTileSize].x,
          &image.pixels[std::size_t(tile.y0 + y) * std::size_t(image.width) + std::size_t(tile.x0)]
               .x,
          3 * std::size_t(tile.width));
    // The image is written once and not read again while rendering: caching
    // it would read each line from memory first (25 MB a 1080p frame).
    stream_fence();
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

namespace {

// Pixel (px, py) of the tile as the mean of its k x k samples of `value`.
template <class T, class Sample>
T mean_of_samples(int px, int py, int k, Sample&& value) {
  T sum{};
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) sum += value((py * k + j) * kTileSize + px * k + i);
  return sum * (1.0f / float(k * k));
}

}  // namespace

void resolve_aov_tile(const TileBuffer& tile, const AovTile& aovs, int k,
                      const AovTargets& targets) {
  for (int py = 0; py < tile.height / k; ++py)
    for (int px = 0; px < tile.width / k; ++px) {
      const std::size_t pixel =
          std::size_t(tile.y0 / k + py) * std::size_t(targets.coverage->width) +
          std::size_t(tile.x0 / k + px);
      for (int a = 0; a < kColorAovs; ++a)
        if (LinearImage* image = targets.colors[a])
          image->pixels[pixel] = mean_of_samples<Rgb>(
              px, py, k, [&](int s) { return aovs.colors[a][std::size_t(s)]; });
      for (std::size_t j = 0; j < targets.visibility.size(); ++j)
        if (LinearImage* image = targets.visibility[j]) {
          const float v = mean_of_samples<float>(
              px, py, k, [&](int s) { return aovs.visibility[j * aovs.samples + std::size_t(s)]; });
          image->pixels[pixel] = {v, v, v};
        }
      const float covered = mean_of_samples<float>(
          px, py, k, [&](int s) { return tile.triangle[s] != kNoTriangle ? 1.0f : 0.0f; });
      targets.coverage->pixels[pixel] = {covered, covered, covered};
      if (targets.depth) {
        float depth = std::numeric_limits<float>::infinity();
        if (covered > 0) {
          const float sum = mean_of_samples<float>(px, py, k, [&](int s) {
            return tile.triangle[s] != kNoTriangle ? aovs.depth[std::size_t(s)] : 0.0f;
          });
          depth = sum / covered;
        }
        targets.depth->pixels[pixel] = {depth, depth, depth};
      }
    }
}

}  // namespace illum
