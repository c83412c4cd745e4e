#include "illum/light/spot.h"

#include "light/attenuation.h"
#include "scene/json_object.h"

namespace illum {

SpotLight SpotLight::parse(JsonObject& keys, Rgb radiance) {
  if (!keys.has("position")) keys.fail_here("a spot light needs a position");
  if (!keys.has("direction")) keys.fail_here("a spot light needs a direction");
  SpotLight light;
  light.position = keys.vec3("position", {});
  Vec3 direction = keys.vec3("direction", {});
  if (dot(direction, direction) == 0) keys.fail("direction", "must not be the zero vector");
  light.axis = normalize(direction);
  light.radiance = radiance;
  light.attenuation = parse_attenuation(keys);
  float cutoff = keys.number("cutoff", 45, 0, 90);
  if (cutoff <= 0) keys.fail("cutoff", "must be in (0, 90]");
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
