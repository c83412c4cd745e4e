#include "brdf/brdf_registry.h"

#include <utility>

namespace illum {

namespace {

template <std::size_t... I>
std::optional<Brdf> make_any(const std::string& model, const MaterialCoefficients& c,
                             std::index_sequence<I...>) {
  std::optional<Brdf> out;
  (void)((model == std::variant_alternative_t<I, Brdf>::kModel
              ? (out = std::variant_alternative_t<I, Brdf>::from(c), true)
              : false) ||
         ...);
  return out;
}

template <std::size_t... I>
std::string names(std::index_sequence<I...>) {
  std::string s;
  ((s += (I ? ", " : "") + std::string(std::variant_alternative_t<I, Brdf>::kModel)), ...);
  return s;
}

}  // namespace

std::optional<Brdf> make_brdf(const std::string& model, const MaterialCoefficients& c) {
  return make_any(model, c, std::make_index_sequence<std::variant_size_v<Brdf>>());
}

std::string brdf_model_names() {
  return names(std::make_index_sequence<std::variant_size_v<Brdf>>());
}

}  // namespace illum
