#include "setup/triangle_setup.h"

#include <algorithm>
#include <cmath>

namespace illum {

namespace {

int64_t floor_div(int64_t a, int64_t b) {
  return a >= 0 ? a / b : -((-a + b - 1) / b);
}
int64_t ceil_div(int64_t a, int64_t b) {
  return -floor_div(-a, b);
}

}  // namespace

bool setup_triangle(const Vec4 (&clip)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& t) {
  int64_t fx[3], fy[3];
  for (int i = 0; i < 3; ++i) {
    const Vec4& p = clip[i];
    double inv_w = 1.0 / double(p.w);
    // Viewport transform (GL 2.1, 2.11.1) with y flipped: row 0 is the top.
    double sx = (double(p.x) * inv_w * 0.5 + 0.5) * viewport.width;
    double sy = (0.5 - double(p.y) * inv_w * 0.5) * viewport.height;
    // Round to nearest (ties to even): one instruction, where llround is a call.
    fx[i] = std::llrint(sx * double(kSubpixelOne));
    fy[i] = std::llrint(sy * double(kSubpixelOne));
    t.z[i] = std::clamp(float(double(p.z) * inv_w * 0.5 + 0.5), 0.0f, 1.0f);
    t.inv_w[i] = float(inv_w);
  }
  int64_t area = (fx[1] - fx[0]) * (fy[2] - fy[0]) - (fx[2] - fx[0]) * (fy[1] - fy[0]);
  if (area == 0) return false;
  // With y down, a face that is counter-clockwise in the camera's view has a
  // negative area here.
  t.back_facing = area > 0;
  if (t.back_facing && !double_sided) return false;
  int order[3] = {0, 1, 2};
  if (!t.back_facing) {
    std::swap(order[1], order[2]);
    area = -area;
  }
  float z[3] = {t.z[0], t.z[1], t.z[2]}, inv_w[3] = {t.inv_w[0], t.inv_w[1], t.inv_w[2]};
  for (int i = 0; i < 3; ++i) {
    t.x[i] = int32_t(fx[order[i]]);
    t.y[i] = int32_t(fy[order[i]]);
    t.z[i] = z[order[i]];
    t.inv_w[i] = inv_w[order[i]];
    t.vertex[i] = refs[order[i]];
  }
  t.area = area;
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
  int64_t min_x = std::max<int64_t>(0, ceil_div(lo_x - kSubpixelHalf, kSubpixelOne));
  int64_t max_x =
      std::min<int64_t>(viewport.width - 1, floor_div(hi_x - kSubpixelHalf, kSubpixelOne));
  int64_t min_y = std::max<int64_t>(0, ceil_div(lo_y - kSubpixelHalf, kSubpixelOne));
  int64_t max_y =
      std::min<int64_t>(viewport.height - 1, floor_div(hi_y - kSubpixelHalf, kSubpixelOne));
  if (min_x > max_x || min_y > max_y) return false;
  t.min_x = int32_t(min_x);
  t.max_x = int32_t(max_x);
  t.min_y = int32_t(min_y);
  t.max_y = int32_t(max_y);
  return true;
}

}  // namespace illum
