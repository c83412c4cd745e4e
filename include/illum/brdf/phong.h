// Phong's reflection model (lecture, "Specular reflection"):
//   I_spec = I_light k_s (r.v)^p,  r = 2 (n.s) n - s,
// with no specular where n.s <= 0 (the light is behind the surface).
#pragma once

#include <cmath>
#include <string_view>

#include "illum/brdf/reflectance.h"
#include "illum/fast_math.h"

namespace illum {

struct Phong {
  static constexpr std::string_view kModel = "phong";

  Rgb kd, ks;
  float shininess;  // p

  static Phong from(const MaterialCoefficients& c) { return {c.kd, c.ks, c.shininess}; }
  MaterialCoefficients coefficients() const { return phong_coefficients(kd, ks, shininess); }

  Reflectance reflect(Vec3 n, Vec3 s, Vec3 v) const {
    float n_dot_s = dot(n, s);
    if (n_dot_s <= 0) return {};
    Vec3 r = 2 * n_dot_s * n - s;
    // pow(0, 0) = 1, as the spec's "0^0 = 1" asks.
    float spec = std::pow(std::max(dot(r, v), 0.0f), shininess);
    return {kd * n_dot_s, ks * spec};
  }

  // reflect() as k_d * diffuse[i] + k_s * specular[i] at a batch of points.
  Reflectance tints() const { return {kd, ks}; }
  [[gnu::always_inline]] void factors(const LaneInputs& in, float* __restrict diffuse,
                                      float* __restrict specular) const {
    const float p = shininess;
    for (int i = 0; i < in.count; ++i) {
      const float ns = in.nx[i] * in.sx[i] + in.ny[i] * in.sy[i] + in.nz[i] * in.sz[i];
      const float rx = 2 * ns * in.nx[i] - in.sx[i], ry = 2 * ns * in.ny[i] - in.sy[i],
                  rz = 2 * ns * in.nz[i] - in.sz[i];
      const float rv = rx * in.vx[i] + ry * in.vy[i] + rz * in.vz[i];
      const float power = fast::pow(rv > 0 ? rv : 0.0f, p);
      const float spec = p == 0 ? 1.0f : power;
      diffuse[i] = ns > 0 ? ns : 0.0f;
      specular[i] = ns > 0 ? spec : 0.0f;
    }
  }
};

}  // namespace illum
