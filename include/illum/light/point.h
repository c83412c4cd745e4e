// Point light: "light rays start at a single point" (lecture), attenuated
// with distance. s = normalize(position - p).
#pragma once

#include <string_view>

#include "illum/light/incident.h"

namespace illum {

struct PointLight {
  static constexpr std::string_view kType = "point";

  Vec3 position;
  Rgb radiance;  // I_light
  Attenuation attenuation;

  static PointLight parse(JsonObject& keys, Rgb radiance);

  void incident(const Vec3* points, int count, IncidentBatch& out) const {
    for (int i = 0; i < count; ++i) {
      Vec3 d = position - points[i];
      float dist = length(d);
      out.to_light[i] = dist > 0 ? d * (1.0f / dist) : Vec3{};
      out.arriving[i] = radiance * attenuation.factor(dist);
    }
  }
};

}  // namespace illum
