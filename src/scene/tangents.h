// Per-vertex tangents for tangent-space normal maps, generated as MikkTSpace
// does (Mikkelsen 2008, "Simulation of Wrinkled Surfaces Revisited", ch. 2-3;
// the reference mikktspace.c that Blender and the glTF tools use).
#pragma once

#include "illum/scene.h"

namespace illum {

// A copy of `mesh` with `tangents` filled, one per vertex: xyz the unit
// tangent along increasing u, orthogonal to the vertex normal; w = +1 or -1,
// the handedness, so that cross(normal, xyz) * w points along increasing v
// (glTF 2.0, 3.7.2.1). As MikkTSpace:
// - each triangle's dP/du, projected into the plane of each corner's normal
//   and normalized, counts toward that corner's vertex with the corner's
//   angle as its weight;
// - a triangle's orientation is whether (n, dP/du, dP/dv) is right-handed; a
//   vertex shared by triangles of both orientations (a mirrored uv seam) is
//   split in two;
// - triangles without a usable uv area take the tangent of their vertex from
//   the other triangles, or any unit vector orthogonal to the normal.
// The uv are those of `uv_set` (Mesh::uv_set), the normal map's. A mesh
// without them gets no tangents.
Mesh with_generated_tangents(const Mesh& mesh, int uv_set = 0);

}  // namespace illum
