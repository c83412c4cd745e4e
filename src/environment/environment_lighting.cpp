#include "environment/environment_lighting.h"

#include <algorithm>
#include <cmath>

#include "core/assert.h"
#include "core/thread_pool.h"
#include "illum/brdf/cook_torrance.h"

namespace illum {

namespace {

constexpr int kTableSize = 32;  // the split-sum table's n.v and roughness steps

// Importance sampling's directions for one lobe around +z, with their
// weights and the source level of detail each reads (Krivanek and Colbert
// 2008, "Real-time shading with filtered importance sampling").
struct LobeSamples {
  std::vector<Vec3> direction;
  std::vector<float> weight;
  std::vector<float> lod;
};

// Hammersley's point i of n (Pharr, Jakob and Humphreys, pbrt 4, 8.6.1):
// (i / n, the bits of i mirrored about the binary point). Fixed points, so
// that prefiltering gives the same texels every time.
Vec2 hammersley(uint32_t i, uint32_t n) {
  uint32_t bits = i;
  bits = (bits << 16u) | (bits >> 16u);
  bits = ((bits & 0x55555555u) << 1u) | ((bits & 0xAAAAAAAAu) >> 1u);
  bits = ((bits & 0x33333333u) << 2u) | ((bits & 0xCCCCCCCCu) >> 2u);
  bits = ((bits & 0x0F0F0F0Fu) << 4u) | ((bits & 0xF0F0F0F0u) >> 4u);
  bits = ((bits & 0x00FF00FFu) << 8u) | ((bits & 0xFF00FF00u) >> 8u);
  return {(float(i) + 0.5f) / float(n), float(bits) * 2.3283064365386963e-10f};
}

// A half vector drawn from GGX's distribution of normals about +z (Walter et
// al. 2007, eq. 35-36): cos^2 theta = (1 - u) / (1 + (alpha^2 - 1) u).
Vec3 ggx_half_vector(Vec2 u, float alpha) {
  const float cos2 = (1 - u.x) / (1 + (alpha * alpha - 1) * u.x);
  const float c = std::sqrt(cos2), s = std::sqrt(std::max(1 - cos2, 0.0f));
  const float phi = 2 * kPi * u.y;
  return {s * std::cos(phi), s * std::sin(phi), c};
}

// An orthonormal frame with `z` as its third axis (Duff et al. 2017,
// "Building an orthonormal basis, revisited").
void frame_about(Vec3 z, Vec3& x, Vec3& y) {
  const float sign = std::copysign(1.0f, z.z);
  const float a = -1 / (sign + z.z), b = z.x * z.y * a;
  x = {1 + sign * z.x * z.x * a, sign * b, -sign * z.x};
  y = {b, sign + z.y * z.y * a, -z.y};
}

LatLongImage halve(const LatLongImage& in) {
  LatLongImage out;
  out.width = std::max(1, in.width / 2);
  out.height = std::max(1, in.height / 2);
  out.texels.resize(std::size_t(out.width) * std::size_t(out.height));
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      Rgb sum{};
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = std::min(2 * x + dx, in.width - 1),
                    sy = std::min(2 * y + dy, in.height - 1);
          sum += in.texels[std::size_t(sy) * std::size_t(in.width) + std::size_t(sx)];
        }
      out.texels[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] = sum * 0.25f;
    }
  return out;
}

// The source pyramid read at a fractional level of detail (trilinear).
Rgb pyramid_lookup(const std::vector<LatLongImage>& pyramid, Vec2 uv, float lod) {
  const float top = float(pyramid.size() - 1);
  lod = std::clamp(lod, 0.0f, top);
  const int k = std::min(int(lod), int(pyramid.size()) - 1);
  const float t = lod - float(k);
  const Rgb a = pyramid[std::size_t(k)].bilinear(uv);
  if (t == 0) return a;
  return lerp(a, pyramid[std::size_t(k) + 1].bilinear(uv), t);
}

// Level k's roughness, and the exponent of the cosine-power lobe of level
// k: Walter et al. 2007's p = 2 / alpha^2 - 2 for alpha = roughness^2.
float level_roughness(int k) {
  return float(k) / float(PrefilteredEnvironment::kLevels - 1);
}
float level_exponent(int k) {
  const float r = level_roughness(k);
  return 2 / (r * r * r * r) - 2;
}

// The samples of GGX's lobe about r = n = v (Karis 2013's split sum), and of the normalized lobe
// cos^p about r, drawn with its own density (p + 1) / (2 pi) cos^p.
LobeSamples ggx_samples(int level, float source_texel_solid_angle) {
  const float roughness = level_roughness(level);
  const float alpha = std::max(roughness * roughness, 1e-3f);
  LobeSamples s;
  const uint32_t n = uint32_t(PrefilteredEnvironment::samples(level));
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 h = ggx_half_vector(hammersley(i, n), alpha);
    const Vec3 l{2 * h.z * h.x, 2 * h.z * h.y, 2 * h.z * h.z - 1};
    if (l.z <= 0) continue;
    // pdf(l) = D(h) (n.h) / (4 v.h) = D / 4 where n = v.
    const float pdf = microfacet::distribution_ggx(h.z, alpha) / 4;
    const float solid_angle = 1 / (float(n) * pdf);
    s.direction.push_back(l);
    // The lobe's own integrand over its density at n = v: D V (n.l) / (D / 4),
    // V the height-correlated visibility (Karis weights by n.l alone, which
    // drops V's slower fall and narrows the lobe).
    s.weight.push_back(4 * microfacet::visibility_smith_ggx_correlated(1, l.z, alpha) * l.z);
    s.lod.push_back(0.5f * std::log2(solid_angle / source_texel_solid_angle) + 1);
  }
  return s;
}

LobeSamples cosine_power_samples(int level, float source_texel_solid_angle) {
  const float exponent = level_exponent(level);
  LobeSamples s;
  const uint32_t n = uint32_t(PrefilteredEnvironment::samples(level));
  for (uint32_t i = 0; i < n; ++i) {
    const Vec2 u = hammersley(i, n);
    const float c = std::pow(u.x, 1 / (exponent + 1)), sn = std::sqrt(std::max(1 - c * c, 0.0f));
    const float phi = 2 * kPi * u.y;
    const float pdf = (exponent + 1) / (2 * kPi) * std::pow(c, exponent);
    s.direction.push_back({sn * std::cos(phi), sn * std::sin(phi), c});
    s.weight.push_back(1);
    s.lod.push_back(0.5f * std::log2(1 / (float(n) * pdf) / source_texel_solid_angle) + 1);
  }
  return s;
}

// A prefiltered level of `width` x `width / 2` texels: each texel the
// weighted mean of the lobe's samples about its direction.
LatLongImage prefilter(const std::vector<LatLongImage>& pyramid, const LobeSamples& lobe, int width,
                       ThreadPool& pool) {
  LatLongImage out;
  out.width = width;
  out.height = std::max(1, width / 2);
  out.texels.resize(std::size_t(out.width) * std::size_t(out.height));
  float total = 0;
  for (float w : lobe.weight) total += w;
  // Nothing finer than the level being made is read: its texels would be
  // averaged away, and reading them costs cache misses.
  const float finest = std::log2(float(pyramid[0].width) / float(width));
  pool.parallel_for(std::size_t(out.height), [&](std::size_t y, int) {
    for (int x = 0; x < out.width; ++x) {
      const Vec3 r = lat_long_direction((float(x) + 0.5f) / float(out.width),
                                        (float(y) + 0.5f) / float(out.height));
      Vec3 t, b;
      frame_about(r, t, b);
      Rgb sum{};
      for (std::size_t i = 0; i < lobe.direction.size(); ++i) {
        const Vec3 l = lobe.direction[i];
        const Vec3 d = t * l.x + b * l.y + r * l.z;
        sum +=
            pyramid_lookup(pyramid, lat_long_uv(d), std::max(lobe.lod[i], finest)) * lobe.weight[i];
      }
      out.texels[y * std::size_t(out.width) + std::size_t(x)] = sum / total;
    }
  });
  return out;
}

// The split sum's second factor (Karis 2013): the GGX lobe's integral
// with F = F0 (1 - Fc) + Fc, Fc = (1 - v.h)^5, as x F0 + y, by importance
// sampling. Estimator of f (n.l) / pdf = 4 V (n.l) (v.h) / (n.h), V the
// height-correlated visibility.
Vec2 integrate_split_sum(float n_dot_v, float roughness) {
  const float alpha = std::max(roughness * roughness, 1e-3f);
  const Vec3 v{std::sqrt(1 - n_dot_v * n_dot_v), 0, n_dot_v};
  constexpr uint32_t n = 256;
  float x = 0, y = 0;
  for (uint32_t i = 0; i < n; ++i) {
    const Vec3 h = ggx_half_vector(hammersley(i, n), alpha);
    const float v_dot_h = dot(v, h);
    const Vec3 l = h * (2 * v_dot_h) - v;
    if (l.z <= 0 || v_dot_h <= 0) continue;
    const float g =
        4 * microfacet::visibility_smith_ggx_correlated(n_dot_v, l.z, alpha) * l.z * v_dot_h / h.z;
    const float fc = std::pow(1 - v_dot_h, 5.0f);
    x += g * (1 - fc);
    y += g * fc;
  }
  return {x / float(n), y / float(n)};
}

// Real spherical harmonics of order 2 at unit d (Ramamoorthi and Hanrahan
// 2001, eq. 3), and the clamped cosine's coefficients A_l (eq. 8).
void sh_basis(Vec3 d, float* y) {
  y[0] = 0.282095f;
  y[1] = 0.488603f * d.y;
  y[2] = 0.488603f * d.z;
  y[3] = 0.488603f * d.x;
  y[4] = 1.092548f * d.x * d.y;
  y[5] = 1.092548f * d.y * d.z;
  y[6] = 0.315392f * (3 * d.z * d.z - 1);
  y[7] = 1.092548f * d.x * d.z;
  y[8] = 0.546274f * (d.x * d.x - d.y * d.y);
}
constexpr float kClampedCosine[9] = {kPi,     2 * kPi / 3, 2 * kPi / 3, 2 * kPi / 3, kPi / 4,
                                     kPi / 4, kPi / 4,     kPi / 4,     kPi / 4};

}  // namespace

Rgb LatLongImage::bilinear(Vec2 uv) const {
  const float fx = uv.x * float(width) - 0.5f, fy = uv.y * float(height) - 0.5f;
  const float x0f = std::floor(fx), y0f = std::floor(fy);
  const float tx = fx - x0f, ty = fy - y0f;
  const int x0 = int(x0f), y0 = int(y0f);
  // u in [0, 1] puts x0 in [-1, width - 1]: one step wraps it (and
  // clamping keeps a u just outside inside).
  const int xa = std::clamp(x0 < 0 ? x0 + width : x0, 0, width - 1);
  const int xb = xa + 1 == width ? 0 : xa + 1;
  const int ya = std::clamp(y0, 0, height - 1), yb = std::clamp(y0 + 1, 0, height - 1);
  auto at = [&](int x, int y) {
    return texels[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  };
  return lerp(lerp(at(xa, ya), at(xb, ya), tx), lerp(at(xa, yb), at(xb, yb), tx), ty);
}

PrefilteredEnvironment::PrefilteredEnvironment(std::shared_ptr<const EnvironmentMap> map,
                                               ThreadPool& pool)
    : map_(std::move(map)) {
  ILLUM_ASSERT(map_ && map_->width > 0 && map_->height > 0, "a map to prefilter");
  pyramid_.push_back({map_->width, map_->height, map_->radiance});
  while (pyramid_.back().width > 1 || pyramid_.back().height > 1)
    pyramid_.push_back(halve(pyramid_.back()));

  // Irradiance: the radiance projected on the harmonics, each texel weighted
  // by its solid angle, 2 pi / W times the band between its rows' sines
  // (which add up to 4 pi exactly: a uniform map gives E / pi = its radiance).
  const int w = map_->width, h = map_->height;
  std::vector<float> sin_phi(static_cast<std::size_t>(w)), cos_phi(static_cast<std::size_t>(w));
  for (int x = 0; x < w; ++x) {
    const float phi = 2 * kPi * ((float(x) + 0.5f) / float(w) - 0.5f);
    sin_phi[std::size_t(x)] = std::sin(phi);
    cos_phi[std::size_t(x)] = std::cos(phi);
  }
  // A small map's rows are split into sub-rows, at least 256 in all: the
  // quadrature's error falls as the square of the rows' height (8 x 4
  // texels alone would miss a uniform furnace's 1 by 3%).
  const int sub_rows = std::max(1, 256 / h);
  double sh[9][3] = {};
  for (int y = 0; y < h * sub_rows; ++y) {
    const double rows = double(h) * sub_rows;
    const double top = std::sin(kPi * (0.5 - double(y) / rows)),
                 bottom = std::sin(kPi * (0.5 - double(y + 1) / rows));
    const double solid_angle = 2 * double(kPi) / w * (top - bottom);
    const float theta = kPi * (0.5f - float((double(y) + 0.5) / rows));
    const float cos_theta = std::cos(theta), sin_theta = std::sin(theta);
    double row[9][3] = {};
    for (int x = 0; x < w; ++x) {
      float basis[9];
      sh_basis(
          {cos_theta * sin_phi[std::size_t(x)], sin_theta, -cos_theta * cos_phi[std::size_t(x)]},
          basis);
      const Rgb l = map_->at(x, y / sub_rows);
      for (int k = 0; k < 9; ++k) {
        row[k][0] += double(basis[k] * l.x);
        row[k][1] += double(basis[k] * l.y);
        row[k][2] += double(basis[k] * l.z);
      }
    }
    for (int k = 0; k < 9; ++k)
      for (int c = 0; c < 3; ++c) sh[k][c] += row[k][c] * solid_angle;
  }
  for (int k = 0; k < 9; ++k)
    sh_[k] = Rgb{float(sh[k][0]), float(sh[k][1]), float(sh[k][2])} * (kClampedCosine[k] / kPi);

  // Specular: each level from the source pyramid, at most 512 texels wide
  // and halving with the level (a wider lobe needs fewer texels).
  const float texel_solid_angle = 4 * kPi / (float(w) * float(h));
  ggx_levels_.resize(kLevels);
  cosine_levels_.resize(kLevels);
  for (int k = 1; k < kLevels; ++k) {
    const int width = std::min(std::max(1024 >> k, 32), w);
    ggx_levels_[std::size_t(k)] =
        prefilter(pyramid_, ggx_samples(k, texel_solid_angle), width, pool);
    cosine_levels_[std::size_t(k)] =
        prefilter(pyramid_, cosine_power_samples(k, texel_solid_angle), width, pool);
  }
  split_sum_table_.resize(std::size_t(kTableSize) * kTableSize);
  pool.parallel_for(std::size_t(kTableSize), [&](std::size_t j, int) {
    for (int i = 0; i < kTableSize; ++i)
      split_sum_table_[j * kTableSize + std::size_t(i)] =
          integrate_split_sum((float(i) + 0.5f) / kTableSize, (float(j) + 0.5f) / kTableSize);
  });
}

Rgb PrefilteredEnvironment::irradiance(Vec3 n) const {
  float y[9];
  sh_basis(n, y);
  Rgb e{};
  for (int k = 0; k < 9; ++k) e += sh_[k] * y[k];
  return max(e, Rgb{0, 0, 0});
}

Rgb PrefilteredEnvironment::level_lookup(const std::vector<LatLongImage>& levels, Vec3 r,
                                         float level) const {
  level = std::clamp(level, 0.0f, float(kLevels - 1));
  const int k = std::min(int(level), kLevels - 2);
  const float t = level - float(k);
  const Vec2 uv = lat_long_uv(r);
  const Rgb a = k == 0 ? pyramid_[0].bilinear(uv) : levels[std::size_t(k)].bilinear(uv);
  return t == 0 ? a : lerp(a, levels[std::size_t(k) + 1].bilinear(uv), t);
}

Rgb PrefilteredEnvironment::ggx(Vec3 r, float roughness) const {
  return level_lookup(ggx_levels_, r, roughness * float(kLevels - 1));
}

// The exponent's level: the roughness whose Walter exponent it is,
// (2 / (p + 2))^(1/4), in the same steps.
Rgb PrefilteredEnvironment::cosine_power(Vec3 r, float exponent) const {
  const float roughness = std::sqrt(std::sqrt(2 / (std::max(exponent, 0.0f) + 2)));
  return level_lookup(cosine_levels_, r, roughness * float(kLevels - 1));
}

Vec2 PrefilteredEnvironment::split_sum(float n_dot_v, float roughness) const {
  const float fx = std::clamp(n_dot_v * kTableSize - 0.5f, 0.0f, float(kTableSize - 1));
  const float fy = std::clamp(roughness * kTableSize - 0.5f, 0.0f, float(kTableSize - 1));
  const int x0 = std::min(int(fx), kTableSize - 2), y0 = std::min(int(fy), kTableSize - 2);
  const float tx = fx - float(x0), ty = fy - float(y0);
  auto at = [&](int x, int y) {
    return split_sum_table_[std::size_t(y) * kTableSize + std::size_t(x)];
  };
  return lerp(lerp(at(x0, y0), at(x0 + 1, y0), tx), lerp(at(x0, y0 + 1), at(x0 + 1, y0 + 1), tx),
              ty);
}

EnvironmentLight::EnvironmentLight(const Environment& environment,
                                   const PrefilteredEnvironment& prefiltered)
    : p_(&prefiltered),
      intensity_(Rgb{1, 1, 1} * environment.intensity),
      cos_(std::cos(radians(environment.rotation))),
      sin_(std::sin(radians(environment.rotation))),
      visible_(environment.visible) {}

std::shared_ptr<const EnvironmentMap> uniform_environment_map(Rgb color) {
  auto map = std::make_shared<EnvironmentMap>();
  map->width = 8;
  map->height = 4;
  map->radiance.assign(32, color);
  return map;
}

}  // namespace illum
