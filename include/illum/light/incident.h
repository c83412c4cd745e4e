// What every light type produces for a batch of surface points: the unit
// direction s toward the light and the light that arrives,
// f_att * spot * I_light (the factors in front of the bracket of the
// illumination equation in docs/../spec: scene-format.md).
#pragma once

#include <algorithm>
#include <cmath>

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
  // Branch-free, so that the lights' loops vectorize.
  [[gnu::always_inline]] float factor(float d) const {
    const float f = 1.0f / (constant + linear * d + quadratic * d * d);
    const float r = d / (range > 0 ? range : 1.0f), r2 = r * r;
    const float window = std::clamp(1 - r2 * r2, 0.0f, 1.0f);
    return range > 0 ? f * window : f;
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

// A batch of vectors as three arrays of floats (structure of arrays): the
// layout in which the lighting loops vectorize.
struct VectorLanes {
  float x[kBatchSize], y[kBatchSize], z[kBatchSize];
  Vec3 operator[](int i) const { return {x[i], y[i], z[i]}; }
  void set(int i, Vec3 v) {
    x[i] = v.x;
    y[i] = v.y;
    z[i] = v.z;
  }
  void set(const Vec3* v, int count) {
    for (int i = 0; i < count; ++i) set(i, v[i]);
  }
  static VectorLanes of(const Vec3* v, int count) {
    VectorLanes lanes;
    lanes.set(v, count);
    return lanes;
  }
};

// The unit direction from points[i] to `position` and the distance: s and
// d of the positioned lights (s = 0 at the light itself).
struct Toward {
  float x, y, z, distance;
};
[[gnu::always_inline]] inline Toward toward(Vec3 position, const VectorLanes& points, int i) {
  const float dx = position.x - points.x[i], dy = position.y - points.y[i],
              dz = position.z - points.z[i];
  const float d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const float inv = d > 0 ? 1.0f / d : 0.0f;
  return {dx * inv, dy * inv, dz * inv, d};
}

// A light's contribution factors at a batch of points: the light arriving
// at point i is falloff[i] * radiance.
struct IncidentBatch {
  VectorLanes to_light;       // s, unit
  float falloff[kBatchSize];  // f_att * spot (times the lit fraction under shadows)
  Rgb radiance;               // I_light
  Rgb arriving(int i) const { return radiance * falloff[i]; }
};

}  // namespace illum
