#include "scene/assimp_loader.h"

#include <assimp/scene.h>
#include <assimp/Importer.hpp>

#include <algorithm>
#include <charconv>
#include <cstring>
#include <sstream>

#include "core/read_file.h"
#include "illum/error.h"
#include "illum/image.h"
#include "scene/normals.h"

namespace illum {

namespace {

// A PLY header is a few lines; one that runs on is not a PLY file, and the
// search for its end must not read a whole scan.
constexpr std::size_t kMaxPlyHeaderBytes = std::size_t(1) << 16;

struct PlyHeader {
  std::uint64_t vertices = 0, faces = 0;
  // 8-bit colours are sRGB-encoded, as scanners and three.js's PLYLoader
  // take them; float ones are used as they are.
  bool byte_colors = false;
};

std::uint64_t parse_count(const std::string& text, const std::string& name, int line) {
  std::uint64_t n = 0;
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
  if (ec != std::errc() || end != text.data() + text.size() || text.empty())
    throw InputError(name, "line " + std::to_string(line),
                     "element count \"" + text + "\" is not a whole number");
  return n;
}

// What the header declares, read here so that the triangle limit and the
// memory budget are charged before assimp parses the body.
PlyHeader read_ply_header(const std::string& bytes, const std::string& name) {
  if (!bytes.starts_with("ply\n") && !bytes.starts_with("ply\r\n"))
    throw InputError(name, "", "not a PLY file: it does not begin with a \"ply\" line");
  std::size_t end = bytes.find("end_header");
  if (end == std::string::npos || end > kMaxPlyHeaderBytes)
    throw InputError(name, "", "the PLY header has no end_header line in its first 64 KiB");
  std::istringstream lines(bytes.substr(0, end));
  PlyHeader header;
  std::string line, element;
  for (int number = 1; std::getline(lines, line); ++number) {
    std::istringstream words(line);
    std::string word, type, property;
    words >> word;
    if (word == "element") {
      std::string count;
      words >> element >> count;
      if (element == "vertex") header.vertices = parse_count(count, name, number);
      if (element == "face") header.faces = parse_count(count, name, number);
    } else if (word == "property" && element == "vertex") {
      words >> type >> property;
      bool colour = property == "red" || property == "green" || property == "blue";
      if (colour && (type == "uchar" || type == "uint8")) header.byte_colors = true;
    }
  }
  return header;
}

// Binary STL: 80 header bytes, a little-endian triangle count n, 50 bytes
// per triangle. The size decides, not the header: many binary writers begin
// it with "solid". Returns the triangles of a binary file, or nothing.
std::optional<std::uint64_t> binary_stl_triangles(const std::string& bytes) {
  if (bytes.size() < 84) return std::nullopt;
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | std::uint8_t(bytes[80 + i]);
  if (bytes.size() != 84 + 50 * std::uint64_t(n)) return std::nullopt;
  return n;
}

// ASCII STL: the lines whose first word is "facet" (any case).
std::uint64_t ascii_stl_facets(const std::string& bytes) {
  std::uint64_t facets = 0;
  std::size_t at = 0;
  while (at < bytes.size()) {
    std::size_t start = bytes.find_first_not_of(" \t\r\n", at);
    if (start == std::string::npos) break;
    if (bytes.size() - start >= 5 && strncasecmp(bytes.data() + start, "facet", 5) == 0) ++facets;
    at = bytes.find('\n', start);
    if (at == std::string::npos) break;
  }
  return facets;
}

void check_triangles(std::uint64_t triangles, const ModelLoadContext& context,
                     const std::string& name) {
  if (triangles > context.max_triangles)
    throw InputError(name, "",
                     "has " + std::to_string(triangles) + " triangles, over the limit of " +
                         std::to_string(context.max_triangles) + " (see --max-triangles)");
}

const aiScene& import(Assimp::Importer& importer, const std::string& bytes, const char* hint,
                      const std::string& name) {
  // No post-processing: polygons are fan-triangulated and normals made here,
  // by the rules an OBJ follows.
  const aiScene* scene = importer.ReadFileFromMemory(bytes.data(), bytes.size(), 0, hint);
  if (!scene) {
    std::string error = importer.GetErrorString();
    throw InputError(name, "", error.empty() ? "not a readable file" : error);
  }
  return *scene;
}

// The meshes' vertices side by side and their polygons, each of three or
// more corners (points and lines are skipped), as indices into them.
struct Gathered {
  std::vector<Vec3> positions, normals;  // normals: empty unless every vertex has one
  std::vector<Vec2> uvs;                 // empty unless every vertex has one
  std::vector<Rgb> colors;               // empty unless every vertex has one
  std::vector<uint32_t> corners, start{0};
  std::size_t triangles = 0;
};

void gather_vertices(const aiMesh& m, bool byte_colors, const std::string& name, Gathered& g) {
  for (unsigned i = 0; i < m.mNumVertices; ++i) {
    Vec3 p{m.mVertices[i].x, m.mVertices[i].y, m.mVertices[i].z};
    if (!is_finite(p))
      throw InputError(name, "vertex " + std::to_string(g.positions.size()),
                       "coordinates must be finite");
    g.positions.push_back(p);
    if (m.HasNormals()) g.normals.push_back({m.mNormals[i].x, m.mNormals[i].y, m.mNormals[i].z});
    if (m.HasTextureCoords(0))
      g.uvs.push_back({m.mTextureCoords[0][i].x, m.mTextureCoords[0][i].y});
    if (m.HasVertexColors(0)) {
      Rgb c{m.mColors[0][i].r, m.mColors[0][i].g, m.mColors[0][i].b};
      if (!is_finite(c)) c = {1, 1, 1};
      c = {std::max(c.x, 0.0f), std::max(c.y, 0.0f), std::max(c.z, 0.0f)};
      if (byte_colors)
        c = {linear_from_srgb(std::min(c.x, 1.0f)), linear_from_srgb(std::min(c.y, 1.0f)),
             linear_from_srgb(std::min(c.z, 1.0f))};
      g.colors.push_back(c);
    }
  }
}

// The arrays sized once: grown by push_back, a 1M-vertex scan spent a
// fifth of its load in the copies and page faults of reallocation.
void reserve(const aiScene& scene, Gathered& g) {
  std::size_t vertices = 0, corners = 0, faces = 0;
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh& m = *scene.mMeshes[mi];
    vertices += m.mNumVertices;
    faces += m.mNumFaces;
    for (unsigned f = 0; f < m.mNumFaces; ++f) corners += m.mFaces[f].mNumIndices;
  }
  g.positions.reserve(vertices);
  // Untouched, the reserve of an absent property costs no pages.
  g.normals.reserve(vertices);
  g.uvs.reserve(vertices);
  g.colors.reserve(vertices);
  g.corners.reserve(corners);
  g.start.reserve(faces + 1);
}

Gathered gather(const aiScene& scene, bool byte_colors, const std::string& name) {
  Gathered g;
  reserve(scene, g);
  for (unsigned mi = 0; mi < scene.mNumMeshes; ++mi) {
    const aiMesh& m = *scene.mMeshes[mi];
    // Points and lines (a point cloud, pond.0.ply) are not drawn: their
    // vertices are not read, so a NaN among them does not refuse the file.
    if (!(m.mPrimitiveTypes & (aiPrimitiveType_TRIANGLE | aiPrimitiveType_POLYGON))) continue;
    const std::size_t base = g.positions.size();
    gather_vertices(m, byte_colors, name, g);
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices < 3) continue;
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= m.mNumVertices)
          throw InputError(name, "face " + std::to_string(f), "vertex index out of range");
        g.corners.push_back(uint32_t(base + face.mIndices[k]));
      }
      g.start.push_back(uint32_t(g.corners.size()));
      g.triangles += face.mNumIndices - 2;
    }
  }
  // A property some meshes lack is dropped for all: a mesh's arrays are
  // empty or one per position.
  if (g.normals.size() != g.positions.size()) g.normals.clear();
  if (g.uvs.size() != g.positions.size()) g.uvs.clear();
  if (g.colors.size() != g.positions.size()) g.colors.clear();
  if (g.triangles == 0) throw InputError(name, "", "the file has no faces");
  return g;
}

std::uint64_t mesh_estimate(std::uint64_t vertices, std::uint64_t triangles, bool colors) {
  return mesh_bytes_estimate(vertices, triangles) +
         (colors ? saturating_product(vertices, sizeof(Rgb)) : 0);
}

// An indexed mesh sharing the file's vertices: its normals where the file
// gives them (a zero or non-finite one falls back), else averaged over the
// polygons that share a vertex, each once, as an OBJ's are.
Mesh shared_vertex_mesh(Gathered&& g) {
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
Mesh flat_mesh(const Gathered& g) {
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
  Assimp::Importer importer;
  Gathered g = gather(import(importer, bytes, "ply", name), header.byte_colors, name);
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
  if (!triangles) {
    std::size_t start = bytes.find_first_not_of(" \t\r\n");
    if (start == std::string::npos || strncasecmp(bytes.data() + start, "solid", 5) != 0)
      throw InputError(name, "",
                       "not an STL file: neither ASCII (beginning \"solid\") nor binary "
                       "(84 + 50 n bytes for n triangles)");
    triangles = ascii_stl_facets(bytes);
  }
  check_triangles(*triangles, context, name);
  if (context.memory)
    context.memory->charge(mesh_estimate(3 * *triangles, *triangles, false), "the model's meshes",
                           name);
  Assimp::Importer importer;
  Gathered g = gather(import(importer, bytes, "stl", name), false, name);
  // An ASCII facet of more than three vertices is a polygon: counted again.
  check_triangles(g.triangles, context, name);
  if (context.memory && g.triangles > *triangles)
    context.memory->charge(
        mesh_estimate(3 * (g.triangles - *triangles), g.triangles - *triangles, false),
        "the model's meshes", name);
  return one_part(flat_mesh(g));
}

}  // namespace illum
