// Cook-Torrance microfacet reflection (Cook & Torrance 1982), in the form of
// Walter et al. 2007 and Karis 2013 as the spec states it:
//   f_r = (1 - F)(1 - metallic) base_color / pi  +  D G F / (4 (n.s)(n.v))
// and the bracket of the illumination equation is pi f_r (n.s), so that a
// white Lambertian lobe gives the same image as the lambert model.
#pragma once

#include <algorithm>
#include <cmath>
#include <string_view>

#include "illum/brdf/reflectance.h"

namespace illum {

namespace microfacet {

// GGX / Trowbridge-Reitz normal distribution (Walter et al. 2007, eq. 33),
// D = alpha^2 / (pi ((n.h)^2 (alpha^2 - 1) + 1)^2), with the bracket written
// (n.h)^2 alpha^2 + sin^2: at low roughness 1 - (n.h)^2 in float loses the
// few digits that matter, so sin^2 = |n x h|^2 comes from the cross product
// (as Filament's D_GGX does).
inline float distribution_ggx(float n_dot_h, float sin2_nh, float alpha) {
  float a2 = alpha * alpha;
  float d = n_dot_h * n_dot_h * a2 + sin2_nh;
  return a2 / (kPi * d * d);
}
inline float distribution_ggx(float n_dot_h, float alpha) {
  return distribution_ggx(n_dot_h, std::max(1 - n_dot_h * n_dot_h, 0.0f), alpha);
}

// Height-correlated Smith masking-shadowing folded with the 1/(4 n.s n.v)
// denominator: V = G2 / (4 n.s n.v) (Heitz 2014, eq. 99; Filament's
// V_SmithGGXCorrelated). Finite at n.v = 0 because n.s > 0 and alpha > 0.
inline float visibility_smith_ggx_correlated(float n_dot_v, float n_dot_s, float alpha) {
  float a2 = alpha * alpha;
  float lambda_v = n_dot_s * std::sqrt(n_dot_v * n_dot_v * (1 - a2) + a2);
  float lambda_s = n_dot_v * std::sqrt(n_dot_s * n_dot_s * (1 - a2) + a2);
  return 0.5f / (lambda_v + lambda_s);
}

// Beckmann's distribution (Cook & Torrance 1982; Walter et al. 2007, eq. 25):
// D = exp(-tan^2 / alpha^2) / (pi alpha^2 cos^4), tan^2 = sin^2 / cos^2 with
// sin^2 = |n x h|^2 as for GGX.
inline float distribution_beckmann(float n_dot_h, float sin2_nh, float alpha) {
  if (!(n_dot_h > 0)) return 0;
  float c2 = n_dot_h * n_dot_h, a2 = alpha * alpha;
  return std::exp(-sin2_nh / (c2 * a2)) / (kPi * a2 * c2 * c2);
}
inline float distribution_beckmann(float n_dot_h, float alpha) {
  return distribution_beckmann(n_dot_h, std::max(1 - n_dot_h * n_dot_h, 0.0f), alpha);
}

// Smith's Lambda for Beckmann, exact (Walter et al. 2007, from eq. 27's
// G1; Heitz 2014, eq. 72): with a = 1 / (alpha tan theta),
// Lambda = (erf(a) - 1) / 2 + exp(-a^2) / (2 a sqrt(pi)).
inline float lambda_beckmann(float n_dot_x, float alpha) {
  float c = std::clamp(n_dot_x, 1e-4f, 1.0f);
  float tan_theta = std::sqrt(1 - c * c) / c;
  if (tan_theta == 0) return 0;
  float a = 1 / (alpha * tan_theta);
  if (a > 9) return 0;  // below float's resolution
  return (std::erf(a) - 1) / 2 + std::exp(-a * a) / (2 * a * std::sqrt(kPi));
}

// The height-correlated Smith term for Beckmann in the same V form:
// G2 / (4 n.s n.v) with G2 = 1 / (1 + Lambda(v) + Lambda(s)) (Heitz 2014, eq. 99).
inline float visibility_smith_beckmann_correlated(float n_dot_v, float n_dot_s, float alpha) {
  float g2 = 1 / (1 + lambda_beckmann(n_dot_v, alpha) + lambda_beckmann(n_dot_s, alpha));
  return g2 / (4 * std::max(n_dot_v, 1e-4f) * n_dot_s);
}

// Schlick's Fresnel approximation (Schlick 1994).
inline Rgb fresnel_schlick(float v_dot_h, Rgb f0) {
  float m = 1 - std::clamp(v_dot_h, 0.0f, 1.0f);
  float m5 = m * m * m * m * m;
  return f0 + (Rgb{1, 1, 1} - f0) * m5;
}

}  // namespace microfacet

struct CookTorrance {
  static constexpr std::string_view kModel = "cook-torrance";

  Rgb base_color;
  float alpha;  // roughness^2, at least 1e-3 (spec; the same for Beckmann)
  float metallic;
  Microfacet distribution = Microfacet::ggx;

  static CookTorrance from(const MaterialCoefficients& c) {
    return {c.base_color, std::max(c.roughness * c.roughness, 1e-3f), c.metallic, c.distribution};
  }

  // The model at a point of a textured material (glTF 2.0, 3.9.2): the
  // base-colour texel times base_color, the metallic-roughness texel's green
  // times roughness and blue times metallic.
  CookTorrance textured(Rgb base_texel, float roughness_texel, float metallic_texel) const {
    float roughness = std::sqrt(alpha) * roughness_texel;
    return {base_color * base_texel, std::max(roughness * roughness, 1e-3f),
            metallic * metallic_texel, distribution};
  }

  // For other models: k_d the diffuse lobe's colour, k_s F0, and the Phong
  // exponent of the same lobe width, p = 2 / alpha^2 - 2 (Walter et al.
  // 2007, eq. 47), within [1, 1000].
  MaterialCoefficients coefficients() const {
    MaterialCoefficients c;
    c.base_color = base_color;
    c.kd = base_color * (1 - metallic);
    c.ks = f0();
    c.metallic = metallic;
    c.roughness = std::sqrt(alpha);
    c.shininess = std::clamp(2 / (alpha * alpha) - 2, 1.0f, 1000.0f);
    c.distribution = distribution;
    return c;
  }

  Rgb f0() const { return lerp(Rgb{0.04f, 0.04f, 0.04f}, base_color, metallic); }

  Reflectance reflect(Vec3 n, Vec3 s, Vec3 v) const {
    float n_dot_s = dot(n, s);
    if (n_dot_s <= 0) return {};
    float n_dot_v = std::max(dot(n, v), 0.0f);
    Vec3 h = normalize(s + v);
    float n_dot_h = std::max(dot(n, h), 0.0f);
    Vec3 n_cross_h = cross(n, h);
    float sin2_nh = dot(n_cross_h, n_cross_h);
    Rgb f = microfacet::fresnel_schlick(dot(v, h), f0());
    float dv = distribution == Microfacet::ggx
                   ? microfacet::distribution_ggx(n_dot_h, sin2_nh, alpha) *
                         microfacet::visibility_smith_ggx_correlated(n_dot_v, n_dot_s, alpha)
                   : microfacet::distribution_beckmann(n_dot_h, sin2_nh, alpha) *
                         microfacet::visibility_smith_beckmann_correlated(n_dot_v, n_dot_s, alpha);
    // pi f_r (n.s): the diffuse lobe's 1/pi cancels against pi.
    Rgb diffuse = (Rgb{1, 1, 1} - f) * base_color * ((1 - metallic) * n_dot_s);
    Rgb specular = f * (kPi * dv * n_dot_s);
    return {diffuse, specular};
  }
};

}  // namespace illum
