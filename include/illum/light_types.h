// The registration of light types: each is one header in illum/light/ (its
// formula and what the renderer asks of it, illum/light/common.h) and one
// source file in src/light/ (its scene keys, declared in
// src/light/light_keys.h; the build takes every file there). Adding a type
// means adding it here and there, and its test. Ambient lights are not here: the spec folds them into the
// scene's I_a when the scene is loaded.
#pragma once

#include <variant>

#include "illum/light/directional.h"
#include "illum/light/point.h"
#include "illum/light/spot.h"

namespace illum {

using LightKind = std::variant<DirectionalLight, PointLight, SpotLight>;

}  // namespace illum
