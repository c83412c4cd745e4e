// What every reflection model returns for one light: the bracket of the
// illumination equation, split into its diffuse and specular parts,
//   k_d max(n.s, 0)  and  k_s S,
// per unit of arriving light. The split exists because Gouraud shading with a
// texture keeps them apart (OpenGL's separate specular colour).
#pragma once

#include "illum/math.h"

namespace illum {

struct Reflectance {
  Rgb diffuse;
  Rgb specular;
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

}  // namespace illum
