// Spotlight: a point light restricted to a cone, with OpenGL 1.x's fall-off
// (GL 2.1 spec, section 2.14.1): with c = dot(-s, axis),
// spot = 0 if c < cos(cutoff), else max(c, 0)^exponent. The extension
// `inner_cutoff` adds glTF KHR_lights_punctual's smooth edge: times t^2 with
// t = clamp((c - cos(cutoff)) / (cos(inner_cutoff) - cos(cutoff)), 0, 1).
#pragma once

#include <cmath>
#include <string_view>

#include "illum/fast_math.h"
#include "illum/light/incident.h"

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

  static SpotLight parse(JsonObject& keys, Rgb radiance);

  // Branch-free, so that incident()'s loop vectorizes.
  [[gnu::always_inline]] float falloff(float c) const {
    const float power = fast::pow(std::max(c, 0.0f), exponent);
    const float f = exponent == 0 ? 1.0f : power;  // 0^0 = 1
    const bool smooth = cos_inner_cutoff > cos_cutoff;
    const float t =
        std::min((c - cos_cutoff) / (smooth ? cos_inner_cutoff - cos_cutoff : 1.0f), 1.0f);
    return c < cos_cutoff ? 0.0f : (smooth ? f * t * t : f);
  }

  [[gnu::always_inline]] void incident(const VectorLanes& points, int count,
                                       IncidentBatch& out) const {
    out.radiance = radiance;
    for (int i = 0; i < count; ++i) {
      const Toward s = toward(position, points, i);
      out.to_light.x[i] = s.x;
      out.to_light.y[i] = s.y;
      out.to_light.z[i] = s.z;
      out.falloff[i] =
          attenuation.factor(s.distance) * falloff(-(s.x * axis.x + s.y * axis.y + s.z * axis.z));
    }
  }
};

}  // namespace illum
