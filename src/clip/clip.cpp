#include "clip/clip.h"

#include "core/assert.h"

namespace illum {

int clip_triangle(const ClipVertex& a, const ClipVertex& b, const ClipVertex& c,
                  const ClipPlanes& planes, ClipVertex* out) {
  ClipVertex buffer[2][kMaxClippedVertices];
  ClipVertex* in = buffer[0];
  ClipVertex* next = buffer[1];
  in[0] = a;
  in[1] = b;
  in[2] = c;
  int count = 3;
  unsigned any_outside =
      outcode(a.clip, planes) | outcode(b.clip, planes) | outcode(c.clip, planes);
  for (int plane = 0; plane < kClipPlaneCount && count > 0; ++plane) {
    if (!(any_outside & (1u << plane))) continue;
    int n = 0;
    for (int i = 0; i < count; ++i) {
      const ClipVertex& p = in[i];
      const ClipVertex& q = in[(i + 1) % count];
      float dp = plane_distance(p.clip, plane, planes.guard_band);
      float dq = plane_distance(q.clip, plane, planes.guard_band);
      if (dp >= 0) next[n++] = p;
      if ((dp >= 0) != (dq >= 0)) {
        // Interpolate from the inside end: the same edge gives the same point
        // whichever triangle it belongs to.
        if (dp >= 0)
          next[n++] = lerp(p, q, dp / (dp - dq));
        else
          next[n++] = lerp(q, p, dq / (dq - dp));
      }
    }
    ILLUM_ASSERT(n <= count + 1, "a plane adds at most one vertex to a convex polygon");
    std::swap(in, next);
    count = n;
    if (count < 3) return 0;
  }
  for (int i = 0; i < count; ++i) out[i] = in[i];
  return count;
}

}  // namespace illum
