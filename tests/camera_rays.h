// The camera's rays as the tests trace them against exact geometry (the
// alpha-mask and transparency tests), and a pixel's answer kept only where
// it holds across the pixel: away from edges, where sampling may differ.
#pragma once

#include <optional>

#include "render/frame.h"

namespace illum::test {

struct Ray {
  Vec3 origin, dir;
};

// The camera's ray through image point (px, py), in pixels from the top left.
inline Ray camera_ray(const Frame& frame, const Mat4& world_from_clip, float px, float py) {
  float nx = px / float(frame.raster.width) * 2 - 1;
  float ny = 1 - py / float(frame.raster.height) * 2;
  Vec4 p0 = world_from_clip * Vec4{nx, ny, -1, 1}, p1 = world_from_clip * Vec4{nx, ny, 1, 1};
  Vec3 origin = p0.xyz() / p0.w;
  return {origin, normalize(p1.xyz() / p1.w - origin)};
}

// `at(x, y)` at pixel (x, y)'s centre, or nullopt where it differs at any
// point `reach` pixels away diagonally (an edge or an intersection).
template <class F>
std::optional<int> steady(int x, int y, float reach, F&& at) {
  const float cx = float(x) + 0.5f, cy = float(y) + 0.5f;
  const int here = at(cx, cy);
  for (float dx : {-reach, reach})
    for (float dy : {-reach, reach})
      if (at(cx + dx, cy + dy) != here) return std::nullopt;
  return here;
}

}  // namespace illum::test
