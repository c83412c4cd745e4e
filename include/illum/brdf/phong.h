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

  // reflect() as ReflectanceFactors: branch-free, so that it vectorizes.
  Reflectance tints() const { return {kd, ks}; }
  [[gnu::always_inline]] ReflectanceFactors factors(Vec3 n, Vec3 s, Vec3 v) const {
    return factors(n, s, v, fast::AnyPower{shininess});
  }
  // The same with x^shininess computed by `power` (fast::with_power).
  template <class Power>
  [[gnu::always_inline]] ReflectanceFactors factors(Vec3 n, Vec3 s, Vec3 v, Power power) const {
    const float p = shininess;
    const float ns = n.x * s.x + n.y * s.y + n.z * s.z;
    const float rx = 2 * ns * n.x - s.x, ry = 2 * ns * n.y - s.y, rz = 2 * ns * n.z - s.z;
    const float rv = rx * v.x + ry * v.y + rz * v.z;
    const float raised = power(rv > 0 ? rv : 0.0f);
    const float spec = p == 0 ? 1.0f : raised;
    return {ns > 0 ? ns : 0.0f, ns > 0 ? spec : 0.0f};
  }
};

}  // namespace illum
