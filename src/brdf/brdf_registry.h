#pragma once

#include <optional>
#include <string>

#include "illum/brdf.h"

namespace illum {

// The reflection model named `model` (a registered kModel) built from the
// material's coefficients, or nothing for an unknown name.
std::optional<Brdf> make_brdf(const std::string& model, const MaterialCoefficients& c);

// "lambert, phong, ...": the registered names, for messages.
std::string brdf_model_names();

}  // namespace illum
