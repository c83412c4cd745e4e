// The registry of reflection models. Each model is one header in
// illum/brdf/ (its formula, its citation, how it takes the material's
// coefficients, checked by the concepts below); adding one means adding it
// to this list, and to its tests: the tests' OpenGL reference
// (tests/gl_reference.cpp) visits every model and fails to compile until it
// has the new one's GLSL.
// The scene's `model` key is matched against each alternative's kModel.
#pragma once

#include <concepts>
#include <variant>

#include "illum/brdf/blinn_phong.h"
#include "illum/brdf/cook_torrance.h"
#include "illum/brdf/lambert.h"
#include "illum/brdf/phong.h"

namespace illum {

using Brdf = std::variant<Lambert, Phong, BlinnPhong, CookTorrance>;

// What every model answers: its reflectance per unit of light arriving from
// s, seen from v, at a point of unit normal n; and the coefficients that give
// another model the same look (`illum view` switches models).
template <class B>
concept ReflectionModel = requires(const B& b, Vec3 n, MaterialCoefficients c) {
  { b.reflect(n, n, n) } -> std::same_as<Reflectance>;
  { b.coefficients() } -> std::same_as<MaterialCoefficients>;
  { B::from(c) } -> std::same_as<B>;
};

// A model with factors() and tints() (reflectance.h) is evaluated in lanes.
template <class B>
concept FactoredModel = requires(const B& b, Vec3 n) {
  { b.tints() } -> std::same_as<Reflectance>;
  { b.factors(n, n, n) } -> std::same_as<ReflectanceFactors>;
};

// A model that a textured material varies per pixel has textured(base colour
// texel, roughness texel, metallic texel): the model at that pixel (glTF 2.0's
// metallic-roughness material, 3.9.2).
template <class B>
concept TexturedModel = requires(const B& b, Rgb texel, float f) {
  { b.textured(texel, f, f) } -> std::same_as<B>;
};

inline bool takes_texels(const Brdf& brdf) {
  return std::visit([](const auto& b) { return TexturedModel<std::decay_t<decltype(b)>>; }, brdf);
}

template <class Variant>
struct EveryReflectionModel;
template <class... B>
struct EveryReflectionModel<std::variant<B...>> {
  static constexpr bool value = (ReflectionModel<B> && ...);
};
static_assert(EveryReflectionModel<Brdf>::value,
              "a registered reflection model lacks reflect(), coefficients() or from()");

}  // namespace illum
