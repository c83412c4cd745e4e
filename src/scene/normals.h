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

// The same for polygons, each counting once however it is triangulated
// (an OBJ face): polygon f has corners corners[start[f] .. start[f+1]).
std::vector<Vec3> average_polygon_normals(std::span<const Vec3> positions,
                                          std::span<const uint32_t> corners,
                                          std::span<const uint32_t> start);

// Newell's normal of a polygon (Sutherland et al. 1974): exact for planar
// polygons, a least-squares plane for warped ones. Unit length, or zero.
Vec3 polygon_normal(std::span<const Vec3> positions, std::span<const uint32_t> corners);

// The unit normal of the counter-clockwise triangle (a, b, c); zero when it
// is degenerate.
inline Vec3 face_normal(Vec3 a, Vec3 b, Vec3 c) {
  return normalize(cross(b - a, c - a));
}

}  // namespace illum
