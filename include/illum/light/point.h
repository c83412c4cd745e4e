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
      const float dx = position.x - points.x[i], dy = position.y - points.y[i],
                  dz = position.z - points.z[i];
      const float dist = std::sqrt(dx * dx + dy * dy + dz * dz);
      const float inv = dist > 0 ? 1.0f / dist : 0.0f;  // s = 0 at the light itself
      out.to_light.x[i] = dx * inv;
      out.to_light.y[i] = dy * inv;
      out.to_light.z[i] = dz * inv;
      out.falloff[i] = attenuation.factor(dist);
    }
  }
};

}  // namespace illum
