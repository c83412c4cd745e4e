#include "scene/ply_stl_loader.h"

#include <cmath>

#include "core/read_file.h"
#include "illum/error.h"
#include "scene/normals.h"
#include "scene/ply_reader.h"
#include "scene/stl_reader.h"

namespace illum {

namespace {

void check_triangles(std::uint64_t triangles, const ModelLoadContext& context,
                     const std::string& name) {
  if (triangles > context.max_triangles)
    throw InputError(name, "",
                     "has " + std::to_string(triangles) + " triangles, over the limit of " +
                         std::to_string(context.max_triangles) + " (see --max-triangles)");
}

std::uint64_t mesh_estimate(std::uint64_t vertices, std::uint64_t triangles, bool colors) {
  return mesh_bytes_estimate(vertices, triangles) +
         (colors ? saturating_product(vertices, sizeof(Rgb)) : 0);
}

// An indexed mesh sharing the file's vertices: its normals where the file
// gives them (a zero or non-finite one falls back), else averaged over the
// polygons that share a vertex, each once, as an OBJ's are.
Mesh shared_vertex_mesh(PolygonSoup&& g) {
  Mesh mesh;
  std::vector<Vec3> averaged = average_polygon_normals(g.positions, g.corners, g.start);
  mesh.normals = std::move(averaged);
  for (std::size_t i = 0; i < g.normals.size(); ++i)
    if (is_finite(g.normals[i]) && dot(g.normals[i], g.normals[i]) > 0)
      mesh.normals[i] = normalize(g.normals[i]);
  mesh.uvs = g.uvs.empty() ? std::vector<Vec2>(g.positions.size()) : std::move(g.uvs);
  for (Vec2& uv : mesh.uvs)
    if (!std::isfinite(uv.x) || !std::isfinite(uv.y)) uv = {};
  mesh.colors = std::move(g.colors);
  mesh.indices.reserve(3 * g.triangles);
  for (std::size_t f = 0; f + 1 < g.start.size(); ++f)
    for (uint32_t k = g.start[f] + 1; k + 1 < g.start[f + 1]; ++k)
      mesh.indices.insert(mesh.indices.end(),
                          {g.corners[g.start[f]], g.corners[k], g.corners[k + 1]});
  mesh.positions = std::move(g.positions);
  return mesh;
}

// Flat facets: three vertices per triangle, each with the triangle's normal
// made from its corners (the facet normal a file stores is often zero or
// stale; the winding is what every STL reader agrees on).
Mesh flat_mesh(const PolygonSoup& g) {
  Mesh mesh;
  mesh.positions.reserve(3 * g.triangles);
  mesh.normals.reserve(3 * g.triangles);
  for (std::size_t f = 0; f + 1 < g.start.size(); ++f)
    for (uint32_t k = g.start[f] + 1; k + 1 < g.start[f + 1]; ++k) {
      Vec3 a = g.positions[g.corners[g.start[f]]], b = g.positions[g.corners[k]],
           c = g.positions[g.corners[k + 1]];
      Vec3 n = face_normal(a, b, c);
      for (Vec3 p : {a, b, c}) {
        mesh.indices.push_back(uint32_t(mesh.positions.size()));
        mesh.positions.push_back(p);
        mesh.normals.push_back(n);
      }
    }
  mesh.uvs.resize(mesh.positions.size());
  return mesh;
}

LoadedModel one_part(Mesh&& mesh) {
  LoadedModel model;
  model.parts.push_back({std::move(mesh), -1});
  return model;
}

}  // namespace

LoadedModel load_ply(const std::filesystem::path& path, const std::string& name,
                     const ModelLoadContext& context) {
  const std::string bytes = context.files.read(path, name, kMaxModelFileBytes);
  const PlyHeader header = read_ply_header(bytes, name);
  // Every face is at least one triangle: the header bounds the count from
  // below before anything is parsed, the faces' sizes exactly after.
  check_triangles(header.faces, context, name);
  const bool colors = true;  // charged whether or not the file has them: a bound
  if (context.memory)
    context.memory->charge(mesh_estimate(header.vertices, header.faces, colors),
                           "the model's meshes", name);
  PolygonSoup g = read_ply_body(bytes, header, name);
  check_triangles(g.triangles, context, name);
  if (context.memory && g.triangles > header.faces)
    context.memory->charge(mesh_estimate(0, g.triangles - header.faces, false),
                           "the model's meshes", name);
  return one_part(shared_vertex_mesh(std::move(g)));
}

LoadedModel load_stl(const std::filesystem::path& path, const std::string& name,
                     const ModelLoadContext& context) {
  const std::string bytes = context.files.read(path, name, kMaxModelFileBytes);
  std::optional<std::uint64_t> triangles = binary_stl_triangles(bytes);
  if (!triangles) triangles = ascii_stl_facets(bytes);
  if (!triangles)
    throw InputError(name, "",
                     "not an STL file: neither ASCII (beginning \"solid\") nor binary "
                     "(84 + 50 n bytes for n triangles)");
  check_triangles(*triangles, context, name);
  if (context.memory)
    context.memory->charge(mesh_estimate(3 * *triangles, *triangles, false), "the model's meshes",
                           name);
  PolygonSoup g = read_stl(bytes, name);
  // An ASCII facet of more than three vertices is a polygon: counted again.
  check_triangles(g.triangles, context, name);
  if (context.memory && g.triangles > *triangles)
    context.memory->charge(
        mesh_estimate(3 * (g.triangles - *triangles), g.triangles - *triangles, false),
        "the model's meshes", name);
  return one_part(flat_mesh(g));
}

}  // namespace illum
