// The scene keys of a point light (spec, "Lights").
#include "light/light_keys.h"
#include "scene/json_object.h"

namespace illum {

template <>
PointLight read_light<PointLight>(JsonObject& keys, Rgb radiance) {
  if (!keys.has("position")) keys.fail_here("a point light needs a position");
  Vec3 position = keys.vec3("position", {});
  return {position, radiance, read_attenuation(keys)};
}

}  // namespace illum
