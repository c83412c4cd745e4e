// The scene keys of a spot light (spec, "Lights"; inner_cutoff is an
// extension, glTF KHR_lights_punctual's innerConeAngle).
#include <cmath>
#include <cstdio>

#include "light/light_keys.h"
#include "scene/json_object.h"

namespace illum {

namespace {

// The cone's half angle, in (0, 90] degrees: one message whichever side it
// leaves by, in the form of JsonObject::number's range messages.
float cutoff_degrees(JsonObject& keys) {
  const float degrees = keys.number("cutoff", 45);
  if (!(degrees > 0 && degrees <= 90)) {
    char message[64];
    std::snprintf(message, sizeof message, "must be in (0, 90], got %g", double(degrees));
    keys.fail("cutoff", message);
  }
  return degrees;
}

}  // namespace

template <>
SpotLight read_light<SpotLight>(JsonObject& keys, Rgb radiance) {
  if (!keys.has("position")) keys.fail_here("a spot light needs a position");
  if (!keys.has("direction")) keys.fail_here("a spot light needs a direction");
  SpotLight light;
  light.position = keys.vec3("position", {});
  Vec3 direction = keys.vec3("direction", {});
  if (dot(direction, direction) == 0) keys.fail("direction", "must not be the zero vector");
  light.axis = normalize(direction);
  light.radiance = radiance;
  light.attenuation = read_attenuation(keys);
  const float cutoff = cutoff_degrees(keys);
  light.cos_cutoff = std::cos(radians(cutoff));
  light.exponent = keys.number("exponent", 0, 0);
  if (keys.has("inner_cutoff")) {
    float inner = keys.number("inner_cutoff", 0, 0, 90);
    if (inner >= cutoff) keys.fail("inner_cutoff", "must be less than cutoff");
    light.cos_inner_cutoff = std::cos(radians(inner));
  }
  return light;
}

}  // namespace illum
