// The spec's built-in primitives, generated as three.js generates its
// geometries (same vertex layout, analytic normals, texture coordinates with
// (0,0) at the bottom left), except that the plane lies in x-z facing +y, the
// ground of a y-up world. Every mesh is centred on the origin.
#pragma once

#include "illum/scene.h"

namespace illum {

Mesh make_sphere(float radius, int segments, int rings);
Mesh make_cube(float size);
Mesh make_plane(float size, int subdivisions);
Mesh make_torus(float radius, float tube, int segments, int rings);
Mesh make_cylinder(float radius, float height, int segments);

}  // namespace illum
