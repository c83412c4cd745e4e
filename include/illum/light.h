// A light of the scene: one of the registered light types
// (illum/light_types.h) and, if it casts shadows, its shadow settings.
#pragma once

#include <concepts>
#include <optional>
#include <string_view>
#include <variant>

#include "illum/light_types.h"

namespace illum {

// What every light type answers (illum/light/common.h).
template <class L>
concept LightType = requires(L light, const L& c, Vec3 p, PointMap point, DirectionMap direction) {
  { L::kType } -> std::convertible_to<std::string_view>;
  { c.radiance } -> std::convertible_to<Rgb>;
  { c.at(p) } -> std::same_as<Incident>;
  { c.shadow_coverage() } -> std::same_as<ShadowCoverage>;
  { c.opengl() } -> std::same_as<std::optional<OpenGlLight>>;
  light.move(point, direction);
};

template <class Variant>
struct EveryLightType;
template <class... L>
struct EveryLightType<std::variant<L...>> {
  static constexpr bool value = (LightType<L> && ...);
};
static_assert(EveryLightType<LightKind>::value,
              "a registered light type lacks part of illum/light/common.h's contract");

// The spec's per-light `shadow` block.
struct ShadowSettings {
  enum class Filter { none, pcf };
  int resolution = 2048;
  float bias = 0.0005f;
  float slope_bias = 1.5f;
  Filter filter = Filter::pcf;
  int kernel = 3;
  // An illum extension: receivers are looked up this many map texels along
  // their normal, which removes acne on steep slopes without pushing the
  // shadow away from the caster's base.
  float normal_offset = 0;
};

struct Light {
  LightKind kind;
  std::optional<ShadowSettings> shadow;  // present and enabled

  // The contract's answers for whichever type this light is.
  std::string_view type() const {
    return std::visit([](const auto& l) -> std::string_view { return l.kType; }, kind);
  }
  Rgb radiance() const {
    return std::visit([](const auto& l) { return l.radiance; }, kind);
  }
  Incident at(Vec3 p) const {
    return std::visit([&](const auto& l) { return l.at(p); }, kind);
  }
  ShadowCoverage shadow_coverage() const {
    return std::visit([](const auto& l) { return l.shadow_coverage(); }, kind);
  }
  std::optional<OpenGlLight> opengl() const {
    return std::visit([](const auto& l) { return l.opengl(); }, kind);
  }
  void move(const PointMap& point, const DirectionMap& direction) {
    std::visit([&](auto& l) { l.move(point, direction); }, kind);
  }
};

}  // namespace illum
