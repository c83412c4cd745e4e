// The project's src/light/light_keys.h with the beam added: the one line a
// new type adds.
#pragma once

#include "illum/light_types.h"

namespace illum {

class JsonObject;

template <class L>
L read_light(JsonObject& keys, Rgb radiance);

template <>
DirectionalLight read_light<DirectionalLight>(JsonObject& keys, Rgb radiance);
template <>
PointLight read_light<PointLight>(JsonObject& keys, Rgb radiance);
template <>
SpotLight read_light<SpotLight>(JsonObject& keys, Rgb radiance);
template <>
BeamLight read_light<BeamLight>(JsonObject& keys, Rgb radiance);

Attenuation read_attenuation(JsonObject& keys);

}  // namespace illum
