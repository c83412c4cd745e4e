// The illumination equation's terms one by one: what the AOVs show and the
// shading stages keep apart when a frame asks for them.
#pragma once

#include "illum/math.h"

namespace illum {

// The equation's terms kept apart, for the AOVs (spec, "Additions:
// outputs"): what illuminate_split sums into its diffuse part (I_a k_a, the
// lights' diffuse terms, the environment's diffuse term) and its specular
// part (the lights' and the environment's specular terms).
enum TermPart {
  kAmbientPart,
  kDiffusePart,
  kSpecularPart,
  kEnvironmentDiffusePart,
  kEnvironmentSpecularPart,
  kTermParts
};
struct EquationTerms {
  Rgb part[kTermParts];
  Rgb& operator[](TermPart p) { return part[p]; }
  const Rgb& operator[](TermPart p) const { return part[p]; }
  // What illuminate_split makes of them, in its order of additions.
  Rgb diffuse_sum() const {
    return part[kAmbientPart] + part[kDiffusePart] + part[kEnvironmentDiffusePart];
  }
  Rgb specular_sum() const { return part[kSpecularPart] + part[kEnvironmentSpecularPart]; }
};

// What scales terms whose sum is `sum` so that they add up to clamp01(sum):
// the clamps of Gouraud shading (spec, "Gouraud with a texture") act on the
// terms in proportion.
constexpr Rgb clamp_ratio(Rgb sum) {
  auto ratio = [](float s) { return s > 1 ? 1 / s : (s < 0 ? 0.0f : 1.0f); };
  return {ratio(sum.x), ratio(sum.y), ratio(sum.z)};
}

}  // namespace illum
