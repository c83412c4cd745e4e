// Blinn-Phong (lecture; Blinn 1977): the half vector h = normalize(s + v)
// replaces the reflected ray,  I_spec = I_light k_s (n.h)^p.
#pragma once

#include <cmath>
#include <string_view>

#include "illum/brdf/reflectance.h"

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
};

}  // namespace illum
