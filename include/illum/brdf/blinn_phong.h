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
    const float hx = s.x + v.x, hy = s.y + v.y, hz = s.z + v.z;
    const float h2 = hx * hx + hy * hy + hz * hz;
    const float nh = (n.x * hx + n.y * hy + n.z * hz) * (1.0f / std::sqrt(h2));
    const float raised = power(nh > 0 ? nh : 0.0f);
    const float spec = p == 0 ? 1.0f : raised;
    return {ns > 0 ? ns : 0.0f, ns > 0 && h2 > 0 ? spec : 0.0f};
  }
};

}  // namespace illum
