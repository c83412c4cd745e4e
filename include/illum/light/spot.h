// Spotlight: a point light restricted to a cone, with OpenGL 1.x's fall-off
// (GL 2.1 spec, section 2.14.1): with c = dot(-s, axis),
// spot = 0 if c < cos(cutoff), else max(c, 0)^exponent. The extension
// `inner_cutoff` adds glTF KHR_lights_punctual's smooth edge: times t^2 with
// t = clamp((c - cos(cutoff)) / (cos(inner_cutoff) - cos(cutoff)), 0, 1).
#pragma once

#include <cmath>
#include <string_view>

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

  float falloff(float c) const {
    if (c < cos_cutoff) return 0.0f;
    float f = std::pow(std::max(c, 0.0f), exponent);  // pow(0, 0) = 1: 0^0 = 1
    if (cos_inner_cutoff > cos_cutoff) {
      float t = std::min((c - cos_cutoff) / (cos_inner_cutoff - cos_cutoff), 1.0f);
      f *= t * t;
    }
    return f;
  }

  void incident(const Vec3* points, int count, IncidentBatch& out) const {
    for (int i = 0; i < count; ++i) {
      Vec3 d = position - points[i];
      float dist = length(d);
      Vec3 s = dist > 0 ? d * (1.0f / dist) : Vec3{};
      out.to_light[i] = s;
      out.arriving[i] = radiance * (attenuation.factor(dist) * falloff(dot(-s, axis)));
    }
  }
};

}  // namespace illum
