// Directions and latitude-longitude coordinates (spec, "Additions:
// environment light": +y up, the map's centre column looking down -z).
// Longitude phi = 2 pi (u - 1/2) turns from -z toward +x, latitude
// theta = pi (1/2 - v) from the horizon up; v = 0 is the top row.
#pragma once

#include <cmath>

#include "illum/math.h"

namespace illum {

// atan(x) on [0, 1] to within 2e-8 (Abramowitz and Stegun 1964, 4.4.49):
// a fixed polynomial, so lookups are the same on every system (libm's
// atan2f is not specified to the last bit) and several times cheaper.
inline float atan_unit(float x) {
  const float x2 = x * x;
  return x *
         (1 + x2 * (-0.3333314528f +
                    x2 * (0.1999355085f +
                          x2 * (-0.1420889944f +
                                x2 * (0.1065626393f +
                                      x2 * (-0.0752896400f +
                                            x2 * (0.0429096138f +
                                                  x2 * (-0.0161657367f + x2 * 0.0028662257f))))))));
}

// atan2(y, x) in (-pi, pi] through atan_unit; 0 at the origin.
inline float atan2_fixed(float y, float x) {
  const float ax = std::abs(x), ay = std::abs(y);
  const float hi = std::max(ax, ay), lo = std::min(ax, ay);
  if (hi == 0) return 0;
  float a = atan_unit(lo / hi);
  if (ay > ax) a = kPi / 2 - a;
  if (x < 0) a = kPi - a;
  return y < 0 ? -a : a;
}

// The unit direction of the map's point (u, v).
inline Vec3 lat_long_direction(float u, float v) {
  const float phi = 2 * kPi * (u - 0.5f), theta = kPi * (0.5f - v);
  const float c = std::cos(theta);
  return {c * std::sin(phi), std::sin(theta), -c * std::cos(phi)};
}

// The map's (u, v) of direction d (any length but 0).
inline Vec2 lat_long_uv(Vec3 d) {
  const float phi = atan2_fixed(d.x, -d.z);
  const float theta = atan2_fixed(d.y, std::sqrt(d.x * d.x + d.z * d.z));
  return {phi * (0.5f / kPi) + 0.5f, 0.5f - theta * (1 / kPi)};
}

}  // namespace illum
