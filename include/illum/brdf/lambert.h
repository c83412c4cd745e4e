// Lambert's cosine law (lecture, "Diffuse reflection"):
//   I_diff = I_light k_d max(cos theta, 0),  cos theta = n.s.
#pragma once

#include <string_view>

#include "illum/brdf/reflectance.h"

namespace illum {

struct Lambert {
  static constexpr std::string_view kModel = "lambert";

  Rgb kd;

  static Lambert from(const MaterialCoefficients& c) { return {c.kd}; }
  // Coefficients that give another model the same colour (`illum view`
  // switches models): the base colour is k_d, roughness 1.
  MaterialCoefficients coefficients() const {
    MaterialCoefficients c;
    c.kd = c.base_color = kd;
    c.ks = {0, 0, 0};
    c.roughness = 1;
    return c;
  }

  Reflectance reflect(Vec3 n, Vec3 s, Vec3 /*v*/) const {
    return {kd * std::max(dot(n, s), 0.0f), {}};
  }

  // reflect() as ReflectanceFactors: branch-free, so that it vectorizes.
  Reflectance tints() const { return {kd, {}}; }
  [[gnu::always_inline]] ReflectanceFactors factors(Vec3 n, Vec3 s, Vec3 /*v*/) const {
    const float ns = n.x * s.x + n.y * s.y + n.z * s.z;
    return {ns > 0 ? ns : 0.0f, 0};
  }
};

}  // namespace illum
