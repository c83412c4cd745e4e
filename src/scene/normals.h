#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "illum/math.h"

namespace illum {

// Gouraud's vertex normals (lecture: "average of normals for adjacent
// faces"): for each position index, the normalized sum of the unit normals of
// the triangles that use it. Degenerate triangles contribute nothing; a
// position that no proper triangle uses gets the zero vector.
std::vector<Vec3> average_face_normals(std::span<const Vec3> positions,
                                       std::span<const uint32_t> indices);

// The unit normal of the counter-clockwise triangle (a, b, c); zero when it
// is degenerate.
inline Vec3 face_normal(Vec3 a, Vec3 b, Vec3 c) { return normalize(cross(b - a, c - a)); }

}  // namespace illum
