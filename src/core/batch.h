// The batches the shading loops work on: up to kBatchSize surface points at
// once, stored as arrays so that the loops over them vectorize.
#pragma once

#include "illum/math.h"

namespace illum {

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

}  // namespace illum
