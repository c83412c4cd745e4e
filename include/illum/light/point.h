// Point light: "light rays start at a single point" (lecture), attenuated
// with distance. s = normalize(position - p).
#pragma once

#include <cmath>
#include <string_view>

#include "illum/light/incident.h"

namespace illum {

struct PointLight {
  static constexpr std::string_view kType = "point";

  Vec3 position;
  Rgb radiance;  // I_light
  Attenuation attenuation;

  static PointLight parse(JsonObject& keys, Rgb radiance);

  [[gnu::always_inline]] void incident(const VectorLanes& points, int count,
                                       IncidentBatch& out) const {
    out.radiance = radiance;
    for (int i = 0; i < count; ++i) {
      const Toward s = toward(position, points, i);
      out.to_light.x[i] = s.x;
      out.to_light.y[i] = s.y;
      out.to_light.z[i] = s.z;
      out.falloff[i] = attenuation.factor(s.distance);
    }
  }
};

}  // namespace illum
