#include <gtest/gtest.h>

#include "clip/clip.h"

using namespace illum;

namespace {

ClipVertex vertex(float x, float y, float z, float w) {
  ClipVertex v;
  v.clip = {x, y, z, w};
  v.varyings.surface.world_position = {x, y, z};  // to check attribute interpolation
  return v;
}

const ClipPlanes kPlanes{4.0f};

}  // namespace

TEST(Clip, InsideTriangleIsUnchanged) {
  ClipVertex out[kMaxClippedVertices];
  ClipVertex a = vertex(0, 0, 0, 1), b = vertex(1, 0, 0, 1), c = vertex(0, 1, 0.5f, 1);
  ASSERT_EQ(clip_triangle(a, b, c, kPlanes, out), 3);
  EXPECT_EQ(out[0].clip.x, 0);
  EXPECT_EQ(out[1].clip.x, 1);
  EXPECT_EQ(out[2].clip.z, 0.5f);
}

TEST(Clip, TriangleBehindTheEyeVanishes) {
  ClipVertex out[kMaxClippedVertices];
  EXPECT_EQ(
      clip_triangle(vertex(0, 0, -2, 1), vertex(1, 0, -3, 1), vertex(0, 1, -2, 1), kPlanes, out),
      0);
}

TEST(Clip, NearPlaneCutsOneVertexOffIntoAQuad) {
  ClipVertex out[kMaxClippedVertices];
  // c is in front of the near plane (z < -w).
  ClipVertex a = vertex(0, 0, 0, 1), b = vertex(1, 0, 0, 1), c = vertex(0, 1, -3, 1);
  int n = clip_triangle(a, b, c, kPlanes, out);
  ASSERT_EQ(n, 4);
  for (int i = 0; i < n; ++i) {
    EXPECT_GE(out[i].clip.z + out[i].clip.w, -1e-6f);
    // Attributes move with the position: world_position was set equal to it.
    EXPECT_FLOAT_EQ(out[i].varyings.surface.world_position.z, out[i].clip.z);
    EXPECT_FLOAT_EQ(out[i].varyings.surface.world_position.y, out[i].clip.y);
  }
}

TEST(Clip, SharedEdgeGivesBitIdenticalVerticesInBothTriangles) {
  // Edge (p, q) crosses the near plane; the two triangles walk it in
  // opposite directions.
  ClipVertex p = vertex(0.3f, -0.7f, 0.2f, 1), q = vertex(-0.4f, 0.9f, -2.7f, 1.1f);
  ClipVertex r = vertex(0.9f, 0.8f, 0.1f, 1), s = vertex(-0.9f, -0.8f, 0.3f, 1);
  ClipVertex first[kMaxClippedVertices], second[kMaxClippedVertices];
  int n1 = clip_triangle(p, q, r, kPlanes, first);
  int n2 = clip_triangle(q, p, s, kPlanes, second);
  ASSERT_GT(n1, 0);
  ASSERT_GT(n2, 0);
  // The new vertex on (p, q) lies exactly on the near plane in both.
  auto on_edge = [&](const ClipVertex* poly, int n) {
    for (int i = 0; i < n; ++i) {
      const Vec4& v = poly[i].clip;
      bool is_original =
          (v.x == p.clip.x && v.y == p.clip.y) || (v.x == q.clip.x && v.y == q.clip.y) ||
          (v.x == r.clip.x && v.y == r.clip.y) || (v.x == s.clip.x && v.y == s.clip.y);
      // Points on segment p-q: collinear in x-y with p and q.
      float cross_z =
          (q.clip.x - p.clip.x) * (v.y - p.clip.y) - (q.clip.y - p.clip.y) * (v.x - p.clip.x);
      if (!is_original && std::abs(cross_z) < 1e-5f) return v;
    }
    return Vec4{NAN, NAN, NAN, NAN};
  };
  Vec4 a = on_edge(first, n1), b = on_edge(second, n2);
  EXPECT_EQ(a.x, b.x);
  EXPECT_EQ(a.y, b.y);
  EXPECT_EQ(a.z, b.z);
  EXPECT_EQ(a.w, b.w);
}

TEST(Clip, GuardBandClipsOnlyFarOutsideTriangles) {
  ClipVertex out[kMaxClippedVertices];
  // Spans x in [-3, 3]w: inside the guard band of 4, so not cut.
  EXPECT_EQ(
      clip_triangle(vertex(-3, 0, 0, 1), vertex(3, 0, 0, 1), vertex(0, 1, 0, 1), kPlanes, out), 3);
  // Reaches x = 10w: cut at the guard band.
  int n = clip_triangle(vertex(-3, 0, 0, 1), vertex(10, 0, 0, 1), vertex(0, 1, 0, 1), kPlanes, out);
  ASSERT_EQ(n, 4);
  for (int i = 0; i < n; ++i) EXPECT_LE(out[i].clip.x, 4.0f * out[i].clip.w + 1e-5f);
}

TEST(Clip, Outcodes) {
  EXPECT_EQ(outcode({0, 0, 0, 1}, kPlanes), 0u);
  EXPECT_EQ(outcode({0, 0, -2, 1}, kPlanes), 1u);  // near
  EXPECT_EQ(outcode({0, 0, 2, 1}, kPlanes), 2u);   // far
  EXPECT_EQ(outcode({5, 0, 0, 1}, kPlanes), 8u);   // right guard band
}
