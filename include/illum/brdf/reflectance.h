// What every reflection model returns for one light: the bracket of the
// illumination equation, split into its diffuse and specular parts,
//   k_d max(n.s, 0)  and  k_s S,
// per unit of arriving light. The split exists because Gouraud shading with a
// texture keeps them apart (OpenGL's separate specular colour).
#pragma once

#include <cmath>

#include "illum/math.h"

namespace illum {

struct Reflectance {
  Rgb diffuse;
  Rgb specular;
};

// The models whose bracket is k_d times one factor plus k_s times another
// (Lambert, Phong, Blinn-Phong) give those factors on their own, with
// tints() = {k_d, k_s}: reflect(n, s, v) = {k_d * diffuse, k_s * specular}.
// In that form the shading loops evaluate them in lanes.
struct ReflectanceFactors {
  float diffuse, specular;
};

// Cook-Torrance's normal distribution: GGX (the spec's), or Beckmann (the
// original's; selectable with the extension key `distribution`).
enum class Microfacet { ggx, beckmann };

// Coefficients of a material as the scene file gives them, after presets and
// defaults are applied; every model takes the ones it uses.
struct MaterialCoefficients {
  Rgb ka{0.8f, 0.8f, 0.8f};
  Rgb kd{0.8f, 0.8f, 0.8f};
  Rgb ks{0, 0, 0};
  float shininess = 32;
  float roughness = 0.5f;
  float metallic = 0;
  Rgb base_color{0.8f, 0.8f, 0.8f};
  Microfacet distribution = Microfacet::ggx;
};

// The coefficients of a Phong-type lobe (k_d, k_s, p) for other models
// (`illum view` switches models): base colour k_d, and the roughness whose
// Beckmann lobe matches (n.h)^p, alpha^2 = 2 / (p + 2) with alpha =
// roughness^2 (Walter et al. 2007, eq. 47).
inline MaterialCoefficients phong_coefficients(Rgb kd, Rgb ks, float shininess) {
  MaterialCoefficients c;
  c.kd = c.base_color = kd;
  c.ks = ks;
  c.shininess = shininess;
  c.roughness = std::sqrt(std::sqrt(2 / (shininess + 2)));
  return c;
}

}  // namespace illum
