// A light type that the project does not ship, added the way
// illum/light/common.h says a light type is added: this header, its scene
// keys in beam.cpp, and one line in each half of the registration
// (include/illum/light_types.h, src/light/light_keys.h beside it). The test
// suite builds the library again with it (tests/CMakeLists.txt), so that a
// change that makes adding a light touch anything else fails to build.
//
// A beam: parallel rays, as a directional light's, inside a cylinder of
// `radius` around the ray through `through`; none outside it.
#pragma once

#include <string_view>

#include "illum/light/common.h"

namespace illum {

struct BeamLight {
  static constexpr std::string_view kType = "beam";

  Vec3 to_light;  // s, unit
  Vec3 through;   // a point on the beam's axis
  float radius;
  Rgb radiance;

  Incident at(Vec3 p) const {
    const Vec3 d = p - through;
    const Vec3 across = d - to_light * dot(d, to_light);
    return {to_light, dot(across, across) <= radius * radius ? 1.0f : 0.0f};
  }

  ShadowCoverage shadow_coverage() const { return ParallelRays{-to_light}; }

  std::optional<OpenGlLight> opengl() const { return std::nullopt; }  // OpenGL 1.x has none

  void move(const PointMap& point, const DirectionMap& direction) {
    to_light = direction(to_light);
    through = point(through);
  }
};

}  // namespace illum
