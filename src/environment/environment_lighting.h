// The environment made ready for shading, once per map (a pre-pass, like
// the shadow pass): its irradiance as spherical harmonics, its radiance
// prefiltered per lobe width for the two kinds of specular lobe, and the
// split-sum table of the GGX lobe. Shading then looks up, never integrates.
#pragma once

#include <memory>
#include <vector>

#include "environment/lat_long.h"
#include "illum/environment.h"
#include "illum/math.h"

namespace illum {

class ThreadPool;

// A latitude-longitude image of float RGB with bilinear lookups: wrapping
// around in u, clamped at the poles in v (v = 0 the top row).
struct LatLongImage {
  int width = 0, height = 0;
  std::vector<Rgb> texels;
  Rgb bilinear(Vec2 uv) const;
};

// The map-dependent part: built from the map alone, shared by every frame
// and scene that shows the same map (Renderer's cache).
class PrefilteredEnvironment {
 public:
  // Prefiltered levels 1..kLevels-1 for roughness k / (kLevels - 1); level
  // 0 is the map itself (a mirror).
  static constexpr int kLevels = 8;
  // Samples per texel of prefiltered level k. The sharpest levels, the
  // largest images, have lobes a few of their texels wide, which filtered
  // importance sampling covers with few samples; the wider lobes take 256
  // (with 64, a rough metal is off its Monte Carlo reference by 3/255).
  static constexpr int samples(int k) { return k == 1 ? 32 : k == 2 ? 64 : 256; }

  PrefilteredEnvironment(std::shared_ptr<const EnvironmentMap> map, ThreadPool& pool);

  // E(n) / pi, E the irradiance from the hemisphere around n: the order-2
  // spherical harmonics of Ramamoorthi and Hanrahan 2001 (eq. 13), never
  // below 0. n in the map's frame.
  Rgb irradiance(Vec3 n) const;
  // The radiance about r averaged with GGX's lobe of `roughness` (Karis
  // 2013's split sum, with n = v = r), or with the normalized cosine-power
  // lobe cos^exponent around r (Phong's).
  Rgb ggx(Vec3 r, float roughness) const;
  Rgb cosine_power(Vec3 r, float exponent) const;
  // The map's own radiance along d, for the background.
  Rgb radiance(Vec3 d) const { return pyramid_[0].bilinear(lat_long_uv(d)); }
  // The GGX lobe's directional albedo split as F0 * x + y (Karis 2013), at
  // n.v and roughness.
  Vec2 split_sum(float n_dot_v, float roughness) const;

  const EnvironmentMap* map() const { return map_.get(); }

 private:
  Rgb level_lookup(const std::vector<LatLongImage>& levels, Vec3 r, float level) const;

  std::shared_ptr<const EnvironmentMap> map_;
  std::vector<LatLongImage> pyramid_;                     // the map halved level by level
  Rgb sh_[9];                                             // radiance's coefficients times A_l / pi
  std::vector<LatLongImage> ggx_levels_, cosine_levels_;  // [0] unused: the map
  std::vector<Vec2> split_sum_table_;                     // kTableSize^2, by roughness rows
};

// What a frame's shading reads: the prefiltered map turned by `rotation`
// and scaled by `intensity`, in world space.
class EnvironmentLight {
 public:
  EnvironmentLight(const Environment& environment, const PrefilteredEnvironment& prefiltered);
  Rgb irradiance(Vec3 n) const { return p_->irradiance(to_map(n)) * intensity_; }
  Rgb ggx(Vec3 r, float roughness) const { return p_->ggx(to_map(r), roughness) * intensity_; }
  Rgb cosine_power(Vec3 r, float exponent) const {
    return p_->cosine_power(to_map(r), exponent) * intensity_;
  }
  Rgb radiance(Vec3 d) const { return p_->radiance(to_map(d)) * intensity_; }
  Vec2 split_sum(float n_dot_v, float roughness) const { return p_->split_sum(n_dot_v, roughness); }
  bool visible() const { return visible_; }

 private:
  // The map turned by `rotation` about +y: a world direction looks up the
  // map's texel at the direction turned back.
  Vec3 to_map(Vec3 d) const { return {cos_ * d.x - sin_ * d.z, d.y, sin_ * d.x + cos_ * d.z}; }
  const PrefilteredEnvironment* p_;
  Rgb intensity_;
  float cos_, sin_;
  bool visible_;
};

// A uniform environment of `color` as a map: 8 x 4 texels of it.
std::shared_ptr<const EnvironmentMap> uniform_environment_map(Rgb color);

}  // namespace illum
