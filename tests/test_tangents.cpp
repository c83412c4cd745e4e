// MikkTSpace-style tangent generation (src/scene/tangents.h).
#include <gtest/gtest.h>

#include <cmath>

#include "scene/primitives.h"
#include "scene/tangents.h"
#include "test_support.h"

namespace illum {
namespace {

// The triangle's dP/dv, worked out from its corners here.
Vec3 triangle_dp_dv(const Mesh& m, std::size_t t) {
  const uint32_t* i = &m.indices[3 * t];
  Vec3 e1 = m.positions[i[1]] - m.positions[i[0]], e2 = m.positions[i[2]] - m.positions[i[0]];
  Vec2 a = m.uvs[i[0]], b = m.uvs[i[1]], c = m.uvs[i[2]];
  float du1 = b.x - a.x, dv1 = b.y - a.y, du2 = c.x - a.x, dv2 = c.y - a.y;
  return (e2 * du1 - e1 * du2) * (1 / (du1 * dv2 - du2 * dv1));
}

// Every tangent is unit and orthogonal to its normal, and every corner's
// bitangent cross(n, t) w points along its triangle's dP/dv.
void expect_valid_frames(const Mesh& m) {
  ASSERT_EQ(m.tangents.size(), m.positions.size());
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    EXPECT_NEAR(length(m.tangents[v].xyz()), 1, 1e-5) << v;
    EXPECT_NEAR(dot(m.tangents[v].xyz(), m.normals[v]), 0, 1e-5) << v;
  }
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    Vec3 dp_dv = triangle_dp_dv(m, t);
    if (!(length(dp_dv) > 1e-6f)) continue;
    for (int c = 0; c < 3; ++c) {
      uint32_t v = m.indices[3 * t + std::size_t(c)];
      Vec3 bitangent = cross(m.normals[v], m.tangents[v].xyz()) * m.tangents[v].w;
      EXPECT_GT(dot(bitangent, normalize(dp_dv)), 0.1f) << "triangle " << t << " corner " << c;
    }
  }
}

TEST(Tangents, SphereTangentsFollowTheLongitudeDirection) {
  Mesh sphere = make_sphere(1, 32, 16);
  Mesh m = with_generated_tangents(sphere);
  EXPECT_EQ(m.positions.size(), sphere.positions.size());  // no mirrored seams
  expect_valid_frames(m);
  // three.js's sphere: u = phi / 2 pi around y, P = (-cos phi sin theta, ..,
  // sin phi sin theta), so dP/du points along (sin phi, 0, cos phi).
  for (std::size_t v = 0; v < m.positions.size(); ++v) {
    Vec3 p = m.positions[v];
    if (std::hypot(p.x, p.z) < 0.2f) continue;  // the poles have no longitude
    float phi = m.uvs[v].x * 2 * kPi;
    Vec3 along{std::sin(phi), 0, std::cos(phi)};
    EXPECT_GT(dot(m.tangents[v].xyz(), along), 0.995f) << v;
    EXPECT_EQ(m.tangents[v].w, 1);
  }
}

TEST(Tangents, EveryPrimitiveGetsValidFrames) {
  for (const Mesh& mesh :
       {make_cube(1), make_plane(2, 3), make_torus(1, 0.4f, 24, 8), make_cylinder(1, 2, 16)})
    expect_valid_frames(with_generated_tangents(mesh));
}

TEST(Tangents, AMirroredUvSeamSplitsItsVertices) {
  // Two triangles sharing the edge x = 0, the right one's u mirrored: the
  // two shared vertices are split, the left frame right-handed and the
  // right one left-handed.
  Mesh m;
  m.positions = {{-1, 0, 0}, {0, 0, 0}, {0, 1, 0}, {1, 0, 0}};
  m.normals = {{0, 0, 1}, {0, 0, 1}, {0, 0, 1}, {0, 0, 1}};
  m.uvs = {{0, 0}, {1, 0}, {1, 1}, {0, 0}};
  m.indices = {0, 1, 2, 1, 3, 2};
  Mesh out = with_generated_tangents(m);
  ASSERT_EQ(out.positions.size(), 6u);
  expect_valid_frames(out);
  for (int c = 0; c < 3; ++c) {
    const Vec4& left = out.tangents[out.indices[std::size_t(c)]];
    const Vec4& right = out.tangents[out.indices[3 + std::size_t(c)]];
    test::expect_near(left.xyz(), {1, 0, 0});
    EXPECT_EQ(left.w, 1);
    test::expect_near(right.xyz(), {-1, 0, 0});
    EXPECT_EQ(right.w, -1);
  }
}

TEST(Tangents, CornersAreWeightedByTheirAngle) {
  // Vertex 0 is a 90-degree corner of triangle A, whose dP/du is +x, and a
  // 45-degree corner of triangle B, whose uv = (y, -x) makes dP/du = +y.
  // Both are right-handed, so the tangent is normalize(90 x + 45 y).
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 1, 0}, {-1, 1, 0}};
  m.normals.assign(5, {0, 0, 1});
  m.uvs = {{0, 0}, {1, 0}, {0, 1}, {1, 0}, {1, 1}};
  m.indices = {0, 1, 2, 0, 3, 4};
  Mesh out = with_generated_tangents(m);
  expect_valid_frames(out);
  ASSERT_EQ(out.positions.size(), 5u);
  test::expect_near(out.tangents[0].xyz(), normalize(Vec3{2, 1, 0}));
  test::expect_near(out.tangents[1].xyz(), {1, 0, 0});
  test::expect_near(out.tangents[4].xyz(), {0, 1, 0});
}

TEST(Tangents, DegenerateUvFallsBackToAnOrthogonalUnitVector) {
  Mesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  m.normals.assign(3, {0, 0, 1});
  m.uvs.assign(3, {0.5f, 0.5f});
  m.indices = {0, 1, 2};
  Mesh out = with_generated_tangents(m);
  ASSERT_EQ(out.tangents.size(), 3u);
  for (const Vec4& t : out.tangents) {
    EXPECT_NEAR(length(t.xyz()), 1, 1e-5);
    EXPECT_NEAR(t.xyz().z, 0, 1e-5);
  }
}

}  // namespace
}  // namespace illum
