// What every light type produces for a batch of surface points: the unit
// direction s toward the light and the light that arrives,
// f_att * spot * I_light (the factors in front of the bracket of the
// illumination equation in docs/../spec: scene-format.md).
#pragma once

#include "illum/math.h"

namespace illum {

class JsonObject;

// Shared keys of the positioned lights. attenuation = [k_c, k_l, k_q].
struct Attenuation {
  float constant = 1, linear = 0, quadratic = 0;

  // Lecture: f_att ~ 1/d; spec: f_att = 1 / (k_c + k_l d + k_q d^2).
  float factor(float d) const { return 1.0f / (constant + linear * d + quadratic * d * d); }
};

// Upper bound of the batches that lights and BRDFs work on at once.
inline constexpr int kBatchSize = 64;

struct IncidentBatch {
  Vec3 to_light[kBatchSize];  // s
  Rgb arriving[kBatchSize];   // f_att * spot * I_light
};

}  // namespace illum
