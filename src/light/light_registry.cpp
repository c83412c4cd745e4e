#include "light/light_registry.h"

#include <string>

namespace illum {

namespace {

template <std::size_t... I>
bool parse_any(const std::string& type, JsonObject& keys, Rgb radiance, LightKind& out,
               std::index_sequence<I...>) {
  return ((type == std::variant_alternative_t<I, LightKind>::kType
               ? (out = std::variant_alternative_t<I, LightKind>::parse(keys, radiance), true)
               : false) ||
          ...);
}

template <std::size_t... I>
std::string names(std::index_sequence<I...>) {
  std::string s;
  ((s += (I ? ", " : "") + std::string(std::variant_alternative_t<I, LightKind>::kType)), ...);
  return s;
}

}  // namespace

bool parse_light_kind(const std::string& type, JsonObject& keys, Rgb radiance, LightKind& out) {
  return parse_any(type, keys, radiance, out,
                   std::make_index_sequence<std::variant_size_v<LightKind>>());
}

std::string light_type_names() {
  return names(std::make_index_sequence<std::variant_size_v<LightKind>>());
}

}  // namespace illum
