#include "setup/screen_lanes.h"

#include "core/simd_clones.h"

namespace illum {

namespace {

// std::llrint in the default rounding mode (to nearest, ties to even), for
// |v| < 2^51: adding and taking away 1.5 * 2^52 leaves the nearest integer,
// which the conversion then keeps exactly. (GCC does not vectorize llrint
// without AVX-512DQ.) The guard band keeps snapped coordinates within
// 2^28.
ILLUM_INLINE inline int32_t round_to_int(double v) {
  constexpr double kShift = 0x1.8p52;
  return int32_t((v + kShift) - kShift);
}

}  // namespace

ILLUM_LANES void screen_vertex_lanes(const Vec4* __restrict clip, std::size_t count,
                                     const ClipPlanes& planes, Viewport viewport,
                                     uint8_t* __restrict outcodes,
                                     ScreenVertex* __restrict screen) {
  const float g = planes.guard_band;
  const double width = viewport.width, height = viewport.height;
  for (std::size_t i = 0; i < count; ++i) {
    const Vec4 p = clip[i];
    // outcode(): bit i where plane_distance(p, i) < 0.
    const unsigned code = unsigned(p.z + p.w < 0) | unsigned(p.w - p.z < 0) << 1 |
                          unsigned(p.x + g * p.w < 0) << 2 | unsigned(g * p.w - p.x < 0) << 3 |
                          unsigned(p.y + g * p.w < 0) << 4 | unsigned(g * p.w - p.y < 0) << 5;
    outcodes[i] = uint8_t(code);
    // to_screen(), its operations in its order.
    const double inv_w = 1.0 / double(p.w);
    const double sx = (double(p.x) * inv_w * 0.5 + 0.5) * width;
    const double sy = (0.5 - double(p.y) * inv_w * 0.5) * height;
    const double x = sx * double(kSubpixelOne), y = sy * double(kSubpixelOne);
    // Outside the band the snapped coordinates would not fit an int, and
    // are not used: 0. NaN (a point at w = 0 on every plane) is 0 too, as
    // llrint's result in 32 bits is.
    const bool inside = code == 0;
    ScreenVertex& v = screen[i];
    v.x = round_to_int(inside && x == x ? x : 0.0);
    v.y = round_to_int(inside && y == y ? y : 0.0);
    // std::clamp(z, 0, 1): NaN stays NaN.
    const float z = float(double(p.z) * inv_w * 0.5 + 0.5);
    v.z = z < 0.0f ? 0.0f : (1.0f < z ? 1.0f : z);
    v.inv_w = float(inv_w);
  }
}

}  // namespace illum
