// The scene keys of a directional light (spec, "Lights").
#include "light/light_keys.h"
#include "scene/json_object.h"

namespace illum {

template <>
DirectionalLight read_light<DirectionalLight>(JsonObject& keys, Rgb radiance) {
  if (!keys.has("direction")) keys.fail_here("a directional light needs a direction");
  Vec3 direction = keys.vec3("direction", {});
  if (dot(direction, direction) == 0) keys.fail("direction", "must not be the zero vector");
  // Rays travel along `direction`; s points back toward the light.
  return {-normalize(direction), radiance};
}

}  // namespace illum
