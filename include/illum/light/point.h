// Point light: "light rays start at a single point" (lecture), attenuated
// with distance. s = normalize(position - p).
#pragma once

#include <string_view>

#include "illum/light/common.h"

namespace illum {

struct PointLight {
  static constexpr std::string_view kType = "point";

  Vec3 position;
  Rgb radiance;  // I_light
  Attenuation attenuation;

  template <bool kSimple = false>
  [[gnu::always_inline]] Incident at(Vec3 p) const {
    const Toward s = toward(position, p);
    return {s.direction, attenuation.factor<kSimple>(s.distance)};
  }
  bool simple() const { return attenuation.is_constant(); }

  ShadowCoverage shadow_coverage() const { return RaysFromPoint{position}; }

  std::optional<OpenGlLight> opengl() const {
    OpenGlLight gl;
    gl.position = {position.x, position.y, position.z, 1};
    gl.attenuation = attenuation;
    return gl;
  }

  void move(const PointMap& point, const DirectionMap& /*direction*/) {
    position = point(position);
  }
};

}  // namespace illum
