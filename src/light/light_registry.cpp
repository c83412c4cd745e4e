#include "light/light_registry.h"

#include "core/variant_registry.h"
#include "light/light_keys.h"

namespace illum {

bool parse_light_kind(const std::string& type, JsonObject& keys, Rgb radiance, LightKind& out) {
  return for_alternative_named<LightKind>(type,
                                          [&]<class L>() { out = read_light<L>(keys, radiance); });
}

std::string light_type_names() {
  return alternative_names<LightKind>();
}

}  // namespace illum
