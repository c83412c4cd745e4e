// PLY and STL: scans (the Stanford bunny, dragon, Lucy) come as PLY,
// printed and CAD parts as STL. The files are read by ply_reader.h and
// stl_reader.h; here they are counted, charged and made meshes.
#pragma once

#include <filesystem>
#include <string>

#include "scene/model_loader.h"

namespace illum {

// ASCII and binary PLY: the vertex element's x, y, z, its nx, ny, nz (else
// normals averaged as an OBJ's are), red, green, blue (sRGB, decoded to
// linear mesh.colors) and u, v / s, t; the face element's vertex_indices,
// fan-triangulated. The triangle limit and the memory budget are charged
// from the header's counts before the file is parsed. Throws InputError
// naming the file for anything malformed.
LoadedModel load_ply(const std::filesystem::path& path, const std::string& display_name,
                     const ModelLoadContext& context = {});

// ASCII and binary STL (binary: an 80-byte header, a count n and 84 + 50 n
// bytes, even when the header begins "solid"). Facets are flat: each
// triangle has its own three vertices with its face normal. Counted and
// charged before parsing, as a PLY is.
LoadedModel load_stl(const std::filesystem::path& path, const std::string& display_name,
                     const ModelLoadContext& context = {});

}  // namespace illum
