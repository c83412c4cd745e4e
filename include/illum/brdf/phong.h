// Phong's reflection model (lecture, "Specular reflection"):
//   I_spec = I_light k_s (r.v)^p,  r = 2 (n.s) n - s,
// with no specular where n.s <= 0 (the light is behind the surface).
#pragma once

#include <cmath>
#include <string_view>

#include "illum/brdf/reflectance.h"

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
};

}  // namespace illum
