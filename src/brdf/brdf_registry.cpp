#include "brdf/brdf_registry.h"

#include "core/variant_registry.h"

namespace illum {

std::optional<Brdf> make_brdf(const std::string& model, const MaterialCoefficients& c) {
  std::optional<Brdf> out;
  for_alternative_named<Brdf>(model, [&]<class B>() { out = B::from(c); });
  return out;
}

std::string brdf_model_names() {
  return alternative_names<Brdf>();
}

}  // namespace illum
