#include "light/light_keys.h"
#include "scene/json_object.h"

namespace illum {

Attenuation read_attenuation(JsonObject& keys) {
  Vec3 k = keys.vec3("attenuation", {1, 0, 0});
  if (k.x < 0 || k.y < 0 || k.z < 0) keys.fail("attenuation", "coefficients must be >= 0");
  if (k.x == 0 && k.y == 0 && k.z == 0) keys.fail("attenuation", "coefficients must not all be 0");
  return {k.x, k.y, k.z, keys.number("range", 0, 0)};
}

}  // namespace illum
