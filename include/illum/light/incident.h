// What every light type produces for a batch of surface points: the unit
// direction s toward the light and the light that arrives,
// f_att * spot * I_light (the factors in front of the bracket of the
// illumination equation in docs/../spec: scene-format.md).
#pragma once

#include <algorithm>

#include "illum/math.h"

namespace illum {

class JsonObject;

// Shared keys of the positioned lights. attenuation = [k_c, k_l, k_q]; the
// extension `range` (glTF's KHR_lights_punctual) fades the light to 0 there.
struct Attenuation {
  float constant = 1, linear = 0, quadratic = 0;
  float range = 0;  // 0: unbounded

  // Lecture: f_att ~ 1/d; spec: f_att = 1 / (k_c + k_l d + k_q d^2); with a
  // range, times KHR_lights_punctual's window clamp(1 - (d / range)^4, 0, 1).
  float factor(float d) const {
    float f = 1.0f / (constant + linear * d + quadratic * d * d);
    if (range > 0) {
      float r = d / range, r2 = r * r;
      f *= std::clamp(1 - r2 * r2, 0.0f, 1.0f);
    }
    return f;
  }
};

// Upper bound of the batches that lights and BRDFs work on at once.
inline constexpr int kBatchSize = 64;

// A batch's worth of T, left uninitialized: the batch loops write every
// element before they read it, and zero-filling these arrays (Vec3's members
// default to 0) cost kilobytes per batch, a visible share of the profile when
// a triangle covers two samples.
template <class T>
struct BatchArray {
  union {
    T items[kBatchSize];
  };
  BatchArray() {}
  template <class I>
  T& operator[](I i) {
    return items[i];
  }
  template <class I>
  const T& operator[](I i) const {
    return items[i];
  }
  operator T*() { return items; }
  operator const T*() const { return items; }
};

struct IncidentBatch {
  BatchArray<Vec3> to_light;  // s
  BatchArray<Rgb> arriving;   // f_att * spot * I_light
};

}  // namespace illum
