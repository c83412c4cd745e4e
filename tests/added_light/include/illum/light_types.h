// The project's registration of light types (include/illum/light_types.h)
// with the beam added: the one line a new type adds.
#pragma once

#include <variant>

#include "illum/light/beam.h"
#include "illum/light/directional.h"
#include "illum/light/point.h"
#include "illum/light/spot.h"

namespace illum {

using LightKind = std::variant<DirectionalLight, PointLight, SpotLight, BeamLight>;

}  // namespace illum
