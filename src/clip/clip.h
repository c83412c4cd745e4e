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

// Outcode bit i set where the vertex is outside plane i.
unsigned outcode(const Vec4& clip, const ClipPlanes& planes);

// Clips triangle (a, b, c) and writes the resulting polygon to `out`
// (counter-clockwise order kept). Returns its vertex count: 0 when nothing is
// left, else 3 to kMaxClippedVertices. A new vertex on an edge is always
// interpolated from the edge's inside end toward its outside end, so two
// triangles sharing an edge get the same vertex.
int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                  const ClipPlanes& planes, ClipVertex* out);

}  // namespace illum
