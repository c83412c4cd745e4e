#include "setup/triangle_setup.h"

#include <algorithm>
#include <cmath>

namespace illum {

namespace {

// Division by kSubpixelOne rounding down and up: C++20's >> of a negative
// number is arithmetic, a floor.
int64_t floor_div(int64_t a) {
  return a >> kSubpixelBits;
}
int64_t ceil_div(int64_t a) {
  return -((-a) >> kSubpixelBits);
}

}  // namespace

bool setup_triangle(const Vec4 (&clip)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& t) {
  const ScreenVertex v[3] = {to_screen(clip[0], viewport), to_screen(clip[1], viewport),
                             to_screen(clip[2], viewport)};
  return setup_triangle(v, refs, double_sided, viewport, t);
}

bool setup_triangle(const ScreenVertex (&v)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& t) {
  const int64_t area = twice_signed_area(v[0], v[1], v[2]);
  // Culled before anything else is computed.
  if (culled_by_area(area, double_sided)) return false;
  t.back_facing = area > 0;
  // Clockwise on screen: a front face swaps its last two vertices.
  const int order[3] = {0, t.back_facing ? 1 : 2, t.back_facing ? 2 : 1};
  for (int i = 0; i < 3; ++i) {
    const ScreenVertex& s = v[order[i]];
    t.x[i] = s.x;
    t.y[i] = s.y;
    t.z[i] = s.z;
    t.inv_w[i] = s.inv_w;
    t.vertex[i] = refs[order[i]];
  }
  t.area = t.back_facing ? area : -area;
  for (int i = 0; i < 3; ++i) {
    int from = (i + 1) % 3, to = (i + 2) % 3;
    int64_t dx = t.x[to] - t.x[from], dy = t.y[to] - t.y[from];
    // Clockwise on a y-down screen: left edges go up, top edges go right.
    bool top_left = dy < 0 || (dy == 0 && dx > 0);
    t.edge_bias[i] = top_left ? 0 : -1;
  }
  int64_t lo_x = std::min({t.x[0], t.x[1], t.x[2]}), hi_x = std::max({t.x[0], t.x[1], t.x[2]});
  int64_t lo_y = std::min({t.y[0], t.y[1], t.y[2]}), hi_y = std::max({t.y[0], t.y[1], t.y[2]});
  // Sample i's centre is at i + 1/2: the first and last centres inside the box.
  int64_t min_x = std::max<int64_t>(0, ceil_div(lo_x - kSubpixelHalf));
  int64_t max_x = std::min<int64_t>(viewport.width - 1, floor_div(hi_x - kSubpixelHalf));
  int64_t min_y = std::max<int64_t>(0, ceil_div(lo_y - kSubpixelHalf));
  int64_t max_y = std::min<int64_t>(viewport.height - 1, floor_div(hi_y - kSubpixelHalf));
  if (min_x > max_x || min_y > max_y) return false;
  t.min_x = int32_t(min_x);
  t.max_x = int32_t(max_x);
  t.min_y = int32_t(min_y);
  t.max_y = int32_t(max_y);
  return true;
}

}  // namespace illum
