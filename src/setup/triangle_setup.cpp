#include "setup/triangle_setup.h"

#include <algorithm>
#include <cmath>

#include "core/avx512.h"

namespace illum {

RasterLanes best_raster_lanes() {
#if ILLUM_HAS_AVX512_PATHS
  static const bool avx512 =
      __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq") &&
      __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512vl");
  return avx512 ? RasterLanes::avx512 : RasterLanes::baseline;
#else
  return RasterLanes::baseline;
#endif
}

bool setup_triangle(const Vec4 (&clip)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& t, SampleBox& box) {
  const ScreenVertex v[3] = {to_screen(clip[0], viewport), to_screen(clip[1], viewport),
                             to_screen(clip[2], viewport)};
  return setup_triangle(v, refs, double_sided, viewport, t, box);
}

bool setup_triangle(const Vec4 (&clip)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& t) {
  SampleBox box;
  return setup_triangle(clip, refs, double_sided, viewport, t, box);
}

bool setup_triangle(const ScreenVertex (&v)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& t, SampleBox& box) {
  const int64_t area = twice_signed_area(v[0], v[1], v[2]);
  // Culled before anything else is computed.
  if (culled_by_area(area, double_sided)) return false;
  return setup_unculled_triangle(v, refs, area, viewport, t, box);
}

bool setup_unculled_triangle(const ScreenVertex (&v)[3], const uint32_t (&refs)[3],
                             int64_t twice_area, Viewport viewport, SetupTriangle& t,
                             SampleBox& box) {
  const bool back_facing = twice_area > 0;
  // Clockwise on screen: a front face swaps its last two vertices.
  const int order[3] = {0, back_facing ? 1 : 2, back_facing ? 2 : 1};
  for (int i = 0; i < 3; ++i) {
    const ScreenVertex& s = v[order[i]];
    t.x[i] = s.x;
    t.y[i] = s.y;
    t.z[i] = s.z;
    t.inv_w[i] = s.inv_w;
    t.vertex[i] = refs[order[i]];
  }
  t.face_and_side = back_facing ? SetupTriangle::kBackFacing : 0;
  box = t.box();
  box.min_x = std::max(0, box.min_x);
  box.min_y = std::max(0, box.min_y);
  box.max_x = std::min(viewport.width - 1, box.max_x);
  box.max_y = std::min(viewport.height - 1, box.max_y);
  return !box.empty();
}

}  // namespace illum
