// Directional light: parallel rays, "good for distant sources (e.g.
// sunlight)" (lecture). s = -normalize(direction); f_att = 1.
#pragma once

#include <string_view>

#include "illum/light/incident.h"

namespace illum {

struct DirectionalLight {
  static constexpr std::string_view kType = "directional";

  Vec3 to_light;  // s, unit length
  Rgb radiance;   // I_light = color * intensity

  static DirectionalLight parse(JsonObject& keys, Rgb radiance);

  [[gnu::always_inline]] void incident(const VectorLanes& /*points*/, int count,
                                       IncidentBatch& out) const {
    out.radiance = radiance;
    for (int i = 0; i < count; ++i) {
      out.to_light.set(i, to_light);
      out.falloff[i] = 1;
    }
  }
};

}  // namespace illum
