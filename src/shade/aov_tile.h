// A tile's AOVs (illum/aov.h), per sample, as shading leaves them for the
// resolve stage: filled only in frames that keep AOVs.
#pragma once

#include <cstddef>
#include <limits>
#include <vector>

#include "illum/aov.h"
#include "setup/setup_stage.h"

namespace illum {

// The AOVs that are colours, in the order of illum::Aov.
inline constexpr int kColorAovs = int(Aov::normal) + 1;

struct AovTile {
  std::vector<Rgb> colors[kColorAovs];  // [aov][sample]
  std::vector<float> depth;             // [sample]; infinity where no surface is
  std::vector<float> visibility;        // [shadowed light][sample]

  std::size_t samples = 0;  // the tile's (kTileSize^2), or its blended layers' slots

  static constexpr std::size_t kTileSamples = std::size_t(kTileSize) * kTileSize;
  // Sized for `count` samples, in a frame with `shadowed` lights with shadow maps.
  void prepare(std::size_t shadowed, std::size_t count = kTileSamples) {
    samples = count;
    for (std::vector<Rgb>& c : colors) c.resize(count);
    depth.resize(count);
    visibility.resize(shadowed * count);
  }
  Rgb& at(Aov aov, int sample) { return colors[int(aov)][std::size_t(sample)]; }
  const Rgb& at(Aov aov, int sample) const { return colors[int(aov)][std::size_t(sample)]; }
  float& visibility_at(std::size_t shadowed_light, int sample) {
    return visibility[shadowed_light * samples + std::size_t(sample)];
  }
  // Where no surface is: the background in the environment term (as
  // Blender's Environment pass holds the world), nothing else, every light
  // unoccluded.
  void set_background(int sample, Rgb background) {
    for (std::vector<Rgb>& c : colors) c[std::size_t(sample)] = {};
    at(Aov::environment, sample) = background;
    depth[std::size_t(sample)] = std::numeric_limits<float>::infinity();
    for (std::size_t j = 0; j < visibility.size() / samples; ++j) visibility_at(j, sample) = 1;
  }
};

}  // namespace illum
