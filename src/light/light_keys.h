// The registration of light types, private half: each registered type's
// scene keys are read by read_light<Type>, defined in its own
// src/light/<type>.cpp. illum/light_types.h is the public half.
#pragma once

#include "illum/light_types.h"

namespace illum {

class JsonObject;

// The type-specific keys of a light block, `radiance` (color * intensity)
// already read. Errors name the key's JSON path.
template <class L>
L read_light(JsonObject& keys, Rgb radiance);

template <>
DirectionalLight read_light<DirectionalLight>(JsonObject& keys, Rgb radiance);
template <>
PointLight read_light<PointLight>(JsonObject& keys, Rgb radiance);
template <>
SpotLight read_light<SpotLight>(JsonObject& keys, Rgb radiance);

// The `attenuation` and `range` keys of positioned lights: [k_c, k_l, k_q]
// >= 0, not all zero (f_att would be infinite everywhere).
Attenuation read_attenuation(JsonObject& keys);

}  // namespace illum
