// Directional light: parallel rays, "good for distant sources (e.g.
// sunlight)" (lecture). s = -normalize(direction); f_att = 1.
#pragma once

#include <string_view>

#include "illum/light/common.h"

namespace illum {

struct DirectionalLight {
  static constexpr std::string_view kType = "directional";

  Vec3 to_light;  // s, unit length
  Rgb radiance;   // I_light = color * intensity

  [[gnu::always_inline]] Incident at(Vec3 /*p*/) const { return {to_light, 1}; }

  ShadowCoverage shadow_coverage() const { return ParallelRays{-to_light}; }

  std::optional<OpenGlLight> opengl() const {
    OpenGlLight gl;
    gl.position = {to_light.x, to_light.y, to_light.z, 0};
    return gl;
  }

  void move(const PointMap& /*point*/, const DirectionMap& direction) {
    to_light = direction(to_light);
  }
};

}  // namespace illum
