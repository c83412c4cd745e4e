#pragma once

#include <string>

#include "illum/light.h"

namespace illum {

class JsonObject;

// Parses the type-specific keys of a light whose `type` is `type`, by the
// registry of illum/light_types.h. Returns false for a type that is not
// registered.
bool parse_light_kind(const std::string& type, JsonObject& keys, Rgb radiance, LightKind& out);

// "directional, point, spot": the registered types, for messages.
std::string light_type_names();

}  // namespace illum
