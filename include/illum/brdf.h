// The registry of reflection models. Each model is one header in
// illum/brdf/ (its formula, its citation, how it takes the material's
// coefficients); adding one means adding it to this list (and its test).
// The scene's `model` key is matched against each alternative's kModel.
#pragma once

#include <variant>

#include "illum/brdf/blinn_phong.h"
#include "illum/brdf/cook_torrance.h"
#include "illum/brdf/lambert.h"
#include "illum/brdf/phong.h"

namespace illum {

using Brdf = std::variant<Lambert, Phong, BlinnPhong, CookTorrance>;

}  // namespace illum
