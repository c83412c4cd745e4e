#include <gtest/gtest.h>

#include <map>

#include "scene/normals.h"
#include "scene/primitives.h"

using namespace illum;

namespace {

void expect_consistent(const Mesh& m, const char* name) {
  ASSERT_EQ(m.normals.size(), m.positions.size()) << name;
  ASSERT_EQ(m.uvs.size(), m.positions.size()) << name;
  ASSERT_EQ(m.indices.size() % 3, 0u) << name;
  for (Vec3 n : m.normals) EXPECT_NEAR(length(n), 1, 1e-5f) << name;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const uint32_t* i = &m.indices[3 * t];
    Vec3 face = face_normal(m.positions[i[0]], m.positions[i[1]], m.positions[i[2]]);
    ASSERT_GT(length(face), 0.5f) << name << ": degenerate triangle " << t;
    // Counter-clockwise from outside: the face normal agrees with the vertex normals.
    for (int k = 0; k < 3; ++k)
      EXPECT_GT(dot(face, m.normals[i[k]]), 0.0f) << name << ": triangle " << t << " is inside out";
  }
}

// A closed surface: every edge, welded by position, is used once in each direction.
void expect_closed(const Mesh& m, const char* name) {
  auto key = [&](uint32_t i) {
    Vec3 p = m.positions[i];
    return std::make_tuple(std::lround(p.x * 1e4), std::lround(p.y * 1e4), std::lround(p.z * 1e4));
  };
  std::map<std::pair<decltype(key(0)), decltype(key(0))>, int> edges;
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      auto a = key(m.indices[3 * t + k]), b = key(m.indices[3 * t + (k + 1) % 3]);
      edges[{a, b}] += 1;
    }
  for (const auto& [edge, count] : edges) {
    EXPECT_EQ(count, 1) << name;
    auto reverse = edges.find({edge.second, edge.first});
    ASSERT_NE(reverse, edges.end()) << name << ": open edge";
  }
}

}  // namespace

TEST(Primitives, SphereIsClosedOutwardAndOnItsRadius) {
  Mesh m = make_sphere(2, 24, 12);
  expect_consistent(m, "sphere");
  expect_closed(m, "sphere");
  for (Vec3 p : m.positions) EXPECT_NEAR(length(p), 2, 1e-5f);
  // Poles have no zero-area triangles: 2 * segments * (rings - 1) triangles.
  EXPECT_EQ(m.triangle_count(), 2u * 24 * 11);
}

TEST(Primitives, CubeIsClosedWithFaceNormals) {
  Mesh m = make_cube(3);
  expect_consistent(m, "cube");
  expect_closed(m, "cube");
  EXPECT_EQ(m.triangle_count(), 12u);
  for (Vec3 p : m.positions)
    EXPECT_NEAR(std::max({std::abs(p.x), std::abs(p.y), std::abs(p.z)}), 1.5f, 1e-6f);
}

TEST(Primitives, PlaneFacesUpAndSpansItsSize) {
  Mesh m = make_plane(4, 3);
  expect_consistent(m, "plane");
  EXPECT_EQ(m.triangle_count(), 18u);
  for (Vec3 n : m.normals) EXPECT_EQ(n, (Vec3{0, 1, 0}));
  for (Vec3 p : m.positions) {
    EXPECT_LE(std::abs(p.x), 2.0f);
    EXPECT_LE(std::abs(p.z), 2.0f);
  }
}

TEST(Primitives, TorusIsClosedAndOutward) {
  Mesh m = make_torus(1, 0.25f, 32, 12);
  expect_consistent(m, "torus");
  expect_closed(m, "torus");
}

TEST(Primitives, CylinderIsClosedAndOutward) {
  Mesh m = make_cylinder(0.5f, 2, 20);
  expect_consistent(m, "cylinder");
  expect_closed(m, "cylinder");
}

TEST(Normals, AveragedNormalsOfACubeCornerPointDiagonally) {
  // Three faces of a cube meeting at the origin corner, sharing vertex 0.
  std::vector<Vec3> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<uint32_t> idx = {0, 2, 1, 0, 3, 2, 0, 1, 3};
  std::vector<Vec3> n = average_face_normals(p, idx);
  float k = -1 / std::sqrt(3.0f);
  EXPECT_NEAR(n[0].x, k, 1e-6f);
  EXPECT_NEAR(n[0].y, k, 1e-6f);
  EXPECT_NEAR(n[0].z, k, 1e-6f);
}

TEST(Normals, AreaDoesNotWeightTheAverage) {
  // The spec sums *unit* face normals: a huge and a tiny face count alike.
  std::vector<Vec3> p = {{0, 0, 0}, {100, 0, 0}, {0, 100, 0}, {0, 0, 0.01f}};
  std::vector<uint32_t> idx = {0, 1, 2, 0, 3, 2};  // normals +z and -x
  std::vector<Vec3> n = average_face_normals(p, idx);
  EXPECT_NEAR(n[0].x, -std::sqrt(0.5f), 1e-5f);
  EXPECT_NEAR(n[0].z, std::sqrt(0.5f), 1e-5f);
}
