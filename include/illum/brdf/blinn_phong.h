// Blinn-Phong (lecture; Blinn 1977): the half vector h = normalize(s + v)
// replaces the reflected ray,  I_spec = I_light k_s (n.h)^p.
#pragma once

#include <cmath>
#include <string_view>

#include "illum/brdf/reflectance.h"
#include "illum/fast_math.h"

namespace illum {

struct BlinnPhong {
  static constexpr std::string_view kModel = "blinn-phong";

  Rgb kd, ks;
  float shininess;  // p

  static BlinnPhong from(const MaterialCoefficients& c) { return {c.kd, c.ks, c.shininess}; }
  MaterialCoefficients coefficients() const { return phong_coefficients(kd, ks, shininess); }

  Reflectance reflect(Vec3 n, Vec3 s, Vec3 v) const {
    float n_dot_s = dot(n, s);
    if (n_dot_s <= 0) return {};
    Vec3 sum = s + v;
    // Spec: if s + v = 0 then S = 0 (h is undefined).
    if (dot(sum, sum) == 0) return {kd * n_dot_s, {}};
    float spec = std::pow(std::max(dot(n, normalize(sum)), 0.0f), shininess);
    return {kd * n_dot_s, ks * spec};
  }

  // reflect() as k_d * diffuse[i] + k_s * specular[i] at a batch of points.
  Reflectance tints() const { return {kd, ks}; }
  [[gnu::always_inline]] void factors(const LaneInputs& in, float* __restrict diffuse,
                                      float* __restrict specular) const {
    const float p = shininess;
    for (int i = 0; i < in.count; ++i) {
      const float ns = in.nx[i] * in.sx[i] + in.ny[i] * in.sy[i] + in.nz[i] * in.sz[i];
      const float hx = in.sx[i] + in.vx[i], hy = in.sy[i] + in.vy[i], hz = in.sz[i] + in.vz[i];
      const float h2 = hx * hx + hy * hy + hz * hz;
      const float nh = (in.nx[i] * hx + in.ny[i] * hy + in.nz[i] * hz) * (1.0f / std::sqrt(h2));
      const float power = fast::pow(nh > 0 ? nh : 0.0f, p);
      const float spec = p == 0 ? 1.0f : power;
      diffuse[i] = ns > 0 ? ns : 0.0f;
      specular[i] = ns > 0 && h2 > 0 ? spec : 0.0f;
    }
  }
};

}  // namespace illum
