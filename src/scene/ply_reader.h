// PLY, the Stanford polygon file (Turk, "The PLY Polygon File Format",
// 1994): a text header declaring elements and their typed properties, then
// the elements' instances in ASCII or binary (little- or big-endian).
// Read here rather than through assimp: Debian 12's assimp 5.2 leaks the
// mesh of a malformed file and loops forever on some ASCII headers (both
// found by fuzz/fuzz_ply.cpp), and a reader of the few properties illum
// uses is small and several times faster.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "scene/polygon_soup.h"

namespace illum {

enum class PlyType : std::uint8_t { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::float32;  // a list's items
  bool is_list = false;
  PlyType count_type = PlyType::uint8;  // a list's length
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
};

enum class PlyEncoding { ascii, binary_little_endian, binary_big_endian };

struct PlyHeader {
  PlyEncoding encoding = PlyEncoding::ascii;
  std::vector<PlyElement> elements;
  std::size_t body_offset = 0;  // the first byte after end_header's line
  int body_line = 1;            // the line the body begins on
  // The elements read: the first named "vertex", the first named "face"
  // with a vertex_indices list (-1: none); the rest are read past.
  int vertex_element = -1, face_element = -1;
  std::uint64_t vertices = 0;  // the vertex element's count, or 0
  std::uint64_t faces = 0;     // the face element's count, or 0
};

// Reads and checks the header: the limits are charged from its counts
// before the body is read. Throws InputError naming `name` and the line.
PlyHeader read_ply_header(const std::string& bytes, const std::string& name);

// The vertex element's x, y, z; nx, ny, nz; red, green, blue (or
// diffuse_red, ...: integer ones normalized by their type's largest value
// and decoded from sRGB, float ones used as they are); u, v (or s, t,
// texture_u, texture_v). The face element's vertex_indices (or
// vertex_index) list. Other elements and properties are read past.
// Polygons of fewer than three corners are skipped. Throws InputError for
// a truncated or malformed body, an index out of range, a non-finite
// position, or no polygon at all.
PolygonSoup read_ply_body(const std::string& bytes, const PlyHeader& header,
                          const std::string& name);

}  // namespace illum
