// The registry of light types. Each type is one header in illum/light/ with
// its formula and one source file in src/light/ with its scene keys; adding a
// type means adding it to this list (and its test). Ambient lights are not
// here: the spec folds them into the scene's I_a when the scene is loaded.
#pragma once

#include <optional>
#include <variant>

#include "illum/light/directional.h"
#include "illum/light/point.h"
#include "illum/light/spot.h"

namespace illum {

using LightKind = std::variant<DirectionalLight, PointLight, SpotLight>;

// The spec's per-light `shadow` block.
struct ShadowSettings {
  enum class Filter { none, pcf };
  int resolution = 2048;
  float bias = 0.0005f;
  float slope_bias = 1.5f;
  Filter filter = Filter::pcf;
  int kernel = 3;
  // An illum extension: receivers are looked up this many map texels along
  // their normal, which removes acne on steep slopes without pushing the
  // shadow away from the caster's base.
  float normal_offset = 0;
};

struct Light {
  LightKind kind;
  std::optional<ShadowSettings> shadow;  // present and enabled
};

}  // namespace illum
