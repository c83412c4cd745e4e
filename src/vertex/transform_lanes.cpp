#include "vertex/transform_lanes.h"

#include <cmath>

#include "core/simd_clones.h"

namespace illum {

namespace {

// A matrix's 16 floats held apart: loaded once before the loops, which
// then keep them in registers (broadcast) rather than reloading them
// through the output pointers, which might alias them.
struct MatrixLanes {
  float a[4][4];  // [row][column]
  explicit MatrixLanes(const Mat4& m) {
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) a[r][c] = m(r, c);
  }
  // Row r of Mat4 * Vec4 (illum/math.h), the same sums in the same order.
  ILLUM_INLINE float row(int r, float x, float y, float z, float w) const {
    return a[r][0] * x + a[r][1] * y + a[r][2] * z + a[r][3] * w;
  }
};

template <bool kSurface, bool kUvs>
ILLUM_INLINE inline void transform(const MatrixLanes& world, const MatrixLanes& normal,
                                   const MatrixLanes& clip_from_world,
                                   const Vec3* __restrict positions, const Vec3* __restrict normals,
                                   const Vec2* __restrict uvs, std::size_t count,
                                   Vec4* __restrict clip, SurfaceVaryings* __restrict surface) {
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 q = positions[i];
    // Transform::point: the matrix times (q, 1).
    const float px = world.row(0, q.x, q.y, q.z, 1.0f), py = world.row(1, q.x, q.y, q.z, 1.0f),
                pz = world.row(2, q.x, q.y, q.z, 1.0f);
    clip[i] = {clip_from_world.row(0, px, py, pz, 1.0f), clip_from_world.row(1, px, py, pz, 1.0f),
               clip_from_world.row(2, px, py, pz, 1.0f), clip_from_world.row(3, px, py, pz, 1.0f)};
    if constexpr (kSurface) {
      // Transform::normal: the normal matrix times (n, 0), then normalize().
      const Vec3 n = normals[i];
      const float nx = normal.row(0, n.x, n.y, n.z, 0.0f), ny = normal.row(1, n.x, n.y, n.z, 0.0f),
                  nz = normal.row(2, n.x, n.y, n.z, 0.0f);
      const float len2 = nx * nx + ny * ny + nz * nz;
      const float s = 1.0f / std::sqrt(len2);
      SurfaceVaryings& out = surface[i];
      out.world_position = {px, py, pz};
      out.world_normal = len2 > 0 ? Vec3{nx * s, ny * s, nz * s} : Vec3{};
      // By component: a copy of the whole Vec2 kept the loop scalar.
      out.uv.x = kUvs ? uvs[i].x : 0.0f;
      out.uv.y = kUvs ? uvs[i].y : 0.0f;
    }
  }
}

}  // namespace

ILLUM_LANES void transform_vertex_lanes(const VertexMatrices& m, const Vec3* positions,
                                        const Vec3* normals, const Vec2* uvs, std::size_t count,
                                        Vec4* clip, SurfaceVaryings* surface) {
  const MatrixLanes world(m.world_from_object), normal(m.normal_matrix),
      clip_from_world(m.clip_from_world);
  if (!surface)
    transform<false, false>(world, normal, clip_from_world, positions, normals, uvs, count, clip,
                            surface);
  else if (uvs)
    transform<true, true>(world, normal, clip_from_world, positions, normals, uvs, count, clip,
                          surface);
  else
    transform<true, false>(world, normal, clip_from_world, positions, normals, uvs, count, clip,
                           surface);
}

}  // namespace illum
