// STL, the stereolithography file of 3D Systems (1989): facets of three
// corners, as ASCII text ("solid" ... "endsolid") or binary (an 80-byte
// header, a little-endian count n, then n records of 50 bytes). Read here
// with the PLY reader, and for the same reason: see ply_reader.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "scene/polygon_soup.h"

namespace illum {

// The triangles of a binary STL, or nothing if `bytes` is not one. The size
// decides, not the header: many binary writers begin it with "solid".
std::optional<std::uint64_t> binary_stl_triangles(const std::string& bytes);

// The facets of an ASCII STL (its lines whose first word is "facet"), for
// the limits before the body is read; nothing if it does not begin "solid".
std::optional<std::uint64_t> ascii_stl_facets(const std::string& bytes);

// Every facet as a polygon with corners of its own (no vertex is shared):
// an ASCII facet of more than three vertices is fanned. The stored facet
// normal is not read. Throws InputError naming `name` and the line of a
// malformed vertex, or if there is no facet at all.
PolygonSoup read_stl(const std::string& bytes, const std::string& name);

}  // namespace illum
