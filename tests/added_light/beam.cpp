// The scene keys of the beam light: `direction` (where the rays travel),
// `through` (a point on its axis) and `radius`.
#include "light/light_keys.h"
#include "scene/json_object.h"

namespace illum {

template <>
BeamLight read_light<BeamLight>(JsonObject& keys, Rgb radiance) {
  if (!keys.has("direction")) keys.fail_here("a beam light needs a direction");
  Vec3 direction = keys.vec3("direction", {});
  if (dot(direction, direction) == 0) keys.fail("direction", "must not be the zero vector");
  return {-normalize(direction), keys.vec3("through", {}), keys.number("radius", 1, 0), radiance};
}

}  // namespace illum
