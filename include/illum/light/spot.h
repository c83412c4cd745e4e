// Spotlight: a point light restricted to a cone, with OpenGL 1.x's fall-off
// (GL 2.1 spec, section 2.14.1): with c = dot(-s, axis),
// spot = 0 if c < cos(cutoff), else max(c, 0)^exponent. The extension
// `inner_cutoff` adds glTF KHR_lights_punctual's smooth edge: times t^2 with
// t = clamp((c - cos(cutoff)) / (cos(inner_cutoff) - cos(cutoff)), 0, 1).
#pragma once

#include <cmath>
#include <numbers>
#include <string_view>

#include "illum/fast_math.h"
#include "illum/light/common.h"

namespace illum {

struct SpotLight {
  static constexpr std::string_view kType = "spot";

  Vec3 position;
  Vec3 axis;  // normalize(direction): where the cone points
  Rgb radiance;
  Attenuation attenuation;
  float cos_cutoff = 0;  // cos(cutoff), cutoff in (0, 90] degrees
  float exponent = 0;
  float cos_inner_cutoff = -1;  // -1: no smooth edge

  // Branch-free, so that the lights' loops vectorize.
  //
  // With kPlain, where plain_cone() holds (no exponent, no smooth edge), the
  // same float without the power: 0 outside the cone, else 1.
  template <bool kPlain = false>
  [[gnu::always_inline]] float falloff(float c) const {
    if constexpr (kPlain) return c < cos_cutoff ? 0.0f : 1.0f;
    const float power = fast::pow(std::max(c, 0.0f), exponent);
    const float f = exponent == 0 ? 1.0f : power;  // 0^0 = 1
    const bool smooth = cos_inner_cutoff > cos_cutoff;
    const float t =
        std::min((c - cos_cutoff) / (smooth ? cos_inner_cutoff - cos_cutoff : 1.0f), 1.0f);
    return c < cos_cutoff ? 0.0f : (smooth ? f * t * t : f);
  }

  bool plain_cone() const { return exponent == 0 && !(cos_inner_cutoff > cos_cutoff); }

  template <bool kSimple = false>
  [[gnu::always_inline]] Incident at(Vec3 p) const {
    const Toward s = toward(position, p);
    const Vec3 d = s.direction;
    return {d, attenuation.factor<kSimple>(s.distance) *
                   falloff<kSimple>(-(d.x * axis.x + d.y * axis.y + d.z * axis.z))};
  }
  bool simple() const { return attenuation.is_constant() && plain_cone(); }

  ShadowCoverage shadow_coverage() const { return ConeOfRays{position, axis, cos_cutoff}; }

  std::optional<OpenGlLight> opengl() const {
    OpenGlLight gl;
    gl.position = {position.x, position.y, position.z, 1};
    gl.spot_direction = axis;
    gl.spot_exponent = exponent;
    gl.spot_cutoff = float(std::acos(double(cos_cutoff)) * 180 / std::numbers::pi);
    gl.spot_cos_cutoff = cos_cutoff;
    gl.attenuation = attenuation;
    return gl;
  }

  void move(const PointMap& point, const DirectionMap& direction) {
    position = point(position);
    axis = direction(axis);
  }
};

}  // namespace illum
