// What a PLY or STL file holds once read: vertices and polygons, before
// they become a Mesh. The readers fill it; ply_stl_loader.cpp builds the
// mesh by the rules an OBJ follows.
#pragma once

#include <cstdint>
#include <vector>

#include "illum/math.h"

namespace illum {

struct PolygonSoup {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;  // empty, or one per position
  std::vector<Vec2> uvs;      // empty, or one per position
  std::vector<Rgb> colors;    // empty, or one per position (linear)
  // Polygon f has the corners corners[start[f]] .. corners[start[f+1]-1],
  // each an index into positions; every polygon has three or more.
  std::vector<std::uint32_t> corners;
  std::vector<std::uint32_t> start{0};
  std::size_t triangles = 0;  // after fan triangulation

  std::size_t polygon_count() const { return start.size() - 1; }
  void end_polygon() {
    triangles += corners.size() - start.back() - 2;
    start.push_back(std::uint32_t(corners.size()));
  }
};

}  // namespace illum
