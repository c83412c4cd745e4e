// Each light's Incident at a batch of surface points, in lanes: the loop the
// illumination equation's sum over lights runs for every light type, over
// its scalar at(p), inlined and vectorized.
#pragma once

#include "core/batch.h"
#include "illum/light.h"

namespace illum {

// A light's contribution factors at a batch of points: the light arriving
// at point i is falloff[i] * radiance.
struct IncidentBatch {
  VectorLanes to_light;       // s, unit
  float falloff[kBatchSize];  // f_att * spot (times the lit fraction under shadows)
  Rgb radiance;               // I_light
  Rgb arriving(int i) const { return radiance * falloff[i]; }
};

// The loop over the batch with one form of the light's at(): the simple
// one where the type has it and its parameters allow (light/common.h).
template <bool kSimple, LightType L>
[[gnu::always_inline]] inline void incident_loop(const L& light, const VectorLanes& points,
                                                 int count, IncidentBatch& out) {
  for (int i = 0; i < count; ++i) {
    Incident s;
    if constexpr (kSimple)
      s = light.template at<true>(points[i]);
    else
      s = light.at(points[i]);
    out.to_light.x[i] = s.to_light.x;
    out.to_light.y[i] = s.to_light.y;
    out.to_light.z[i] = s.to_light.z;
    out.falloff[i] = s.falloff;
  }
}

template <LightType L>
[[gnu::always_inline]] inline void incident_lanes(const L& light, const VectorLanes& points,
                                                  int count, IncidentBatch& out) {
  out.radiance = light.radiance;
  if constexpr (requires { light.simple(); }) {
    if (light.simple()) {
      incident_loop<true>(light, points, count, out);
      return;
    }
  }
  incident_loop<false>(light, points, count, out);
}

}  // namespace illum
