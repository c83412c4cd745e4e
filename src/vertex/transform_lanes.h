// Vertex processing's transforms, a block of vertices at a time in vector
// lanes (AVX2 and AVX-512 clones, core/simd_clones.h): the operations of
// Transform::point, Transform::normal and Mat4 * Vec4, in their order, so
// each vertex gets the floats that one at a time gives it.
#pragma once

#include <cstddef>

#include "illum/math.h"
#include "vertex/vertex_stage.h"

namespace illum {

// A draw's matrices for one frame's pass.
struct VertexMatrices {
  const Mat4& world_from_object;
  const Mat4& normal_matrix;  // the inverse transpose of world_from_object
  const Mat4& clip_from_world;
};

// clip[i] = clip_from_world * (world_from_object . positions[i]), and
// with `surface` its world position, its normal (the normal matrix's,
// renormalized) and its uv (0, 0 without `uvs`), for i < count.
void transform_vertex_lanes(const VertexMatrices& m, const Vec3* positions, const Vec3* normals,
                            const Vec2* uvs, std::size_t count, Vec4* clip,
                            SurfaceVaryings* surface);

}  // namespace illum
