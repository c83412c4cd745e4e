#include "illum/light/point.h"

#include "light/attenuation.h"
#include "scene/json_object.h"

namespace illum {

PointLight PointLight::parse(JsonObject& keys, Rgb radiance) {
  if (!keys.has("position")) keys.fail_here("a point light needs a position");
  Vec3 position = keys.vec3("position", {});
  return {position, radiance, parse_attenuation(keys)};
}

}  // namespace illum
