// Stage 2, clipping in homogeneous clip space (Sutherland-Hodgman; Blinn &
// Newell 1978). Triangles are clipped against the near and far planes and
// against a guard band around the viewport that keeps screen coordinates in
// the range of the fixed-point rasterizer; the viewport itself is handled by
// the rasterizer's scissor, so most triangles are never cut.
#pragma once

#include "vertex/vertex_stage.h"

namespace illum {

// A convex polygon: 3 vertices in, at most 3 + one per plane out.
inline constexpr int kMaxClippedVertices = 9;

struct ClipPlanes {
  float guard_band;  // |x|, |y| <= guard_band * w
};

inline constexpr int kClipPlaneCount = 6;

// Signed distance (up to scale) of a clip-space point to plane i; >= 0 inside.
inline float plane_distance(const Vec4& p, int plane, float g) {
  switch (plane) {
    case 0:
      return p.z + p.w;  // near: z >= -w
    case 1:
      return p.w - p.z;  // far: z <= w
    case 2:
      return p.x + g * p.w;  // left guard band
    case 3:
      return g * p.w - p.x;  // right
    case 4:
      return p.y + g * p.w;  // bottom
    default:
      return g * p.w - p.y;  // top
  }
}

// Outcode bit i set where the vertex is outside plane i. Inline: the
// viewport pass computes one for every vertex of the frame.
inline unsigned outcode(const Vec4& clip, const ClipPlanes& planes) {
  unsigned code = 0;
  for (int i = 0; i < kClipPlaneCount; ++i)
    if (plane_distance(clip, i, planes.guard_band) < 0) code |= 1u << i;
  return code;
}

// Clips triangle (a, b, c) and writes the resulting polygon to `out`
// (counter-clockwise order kept). Returns its vertex count: 0 when nothing is
// left, else 3 to kMaxClippedVertices. A new vertex on an edge is always
// interpolated from the edge's inside end toward its outside end, so two
// triangles sharing an edge get the same vertex.
int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                  const ClipPlanes& planes, ClipVertex* out);

}  // namespace illum
