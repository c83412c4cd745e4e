// Stage 1, vertex processing: every instance's vertices go to world space
// (points by the matrix, normals by its inverse transpose) and to clip space;
// under Gouraud shading each vertex is also lit here.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/thread_pool.h"
#include "cull/cluster_cull.h"
#include "render/frame.h"
#include "shade/equation_terms.h"

namespace illum {

// Gouraud shading keeps this many shadowed lights' vertex terms apart.
inline constexpr int kMaxGouraudShadowedLights = 4;

// The attributes interpolated across a triangle (perspective-correct), in
// two parts kept as separate streams: what every mesh has and every
// shading model reads (32 bytes, half a cache line), and the attributes
// only some meshes have, stored only for those.
struct SurfaceVaryings {
  Vec3 world_position;
  Vec3 world_normal;
  Vec2 uv;
};
struct ExtraVaryings {
  Vec2 uv1;            // the second texture-coordinate set (Mesh::uvs1)
  Vec4 world_tangent;  // xyz tangent, w handedness (illum/scene.h, Mesh)
  Rgb color{1, 1, 1};  // the vertex colour (Mesh::colors), white without
};
struct Varyings {
  SurfaceVaryings surface;
  ExtraVaryings extra;
};

// Gouraud shading's vertex colours, each clamped to [0,1] (spec, "Gouraud
// with a texture"), kept per vertex only as far as the draw needs them:
// for each side lit (the front, and the back of double-sided materials),
// for each group of lights (group 0: I_a k_a and every light without
// shadows; group 1 + j: shadowed light j), the diffuse part and, for a
// textured material, the specular part apart. An untextured material keeps
// the whole clamped colour as its diffuse part.
// A frame that keeps its AOVs also keeps, after the colours, each (side,
// group)'s equation terms (EquationTerms' kTermParts), scaled as the
// colour's clamp scaled their sum: interpolated, they add up to the colour.
struct GouraudLayout {
  int sides = 1, groups = 1, parts = 1;
  bool terms = false;
  // Computed once: stride() is read for every vertex a fragment interpolates.
  int block = 1;

  static GouraudLayout make(int sides, int groups, int parts, bool terms) {
    GouraudLayout l{sides, groups, parts, terms, 0};
    l.block = l.colors() + (terms ? sides * groups * kTermParts : 0);
    return l;
  }
  int colors() const { return sides * groups * parts; }
  int stride() const { return block; }
  // Where a vertex's colour block holds (side, group, part: 0 diffuse, 1 specular).
  int at(int side, int group, int part) const { return (side * groups + group) * parts + part; }
  // Where its terms start, with `terms`.
  int terms_at(int side, int group) const {
    return colors() + (side * groups + group) * kTermParts;
  }
};
inline constexpr int kMaxGouraudColors =
    2 * (1 + kMaxGouraudShadowedLights) * 2 + 2 * (1 + kMaxGouraudShadowedLights) * kTermParts;

// A whole vertex, as clipping makes new ones.
struct ClipVertex {
  Vec4 clip;  // clip-space position
  Varyings varyings;
  Rgb gouraud[kMaxGouraudColors];  // laid out as the draw's GouraudLayout
};

inline Varyings lerp(const Varyings& a, const Varyings& b, float t) {
  const SurfaceVaryings &sa = a.surface, &sb = b.surface;
  const ExtraVaryings &ea = a.extra, &eb = b.extra;
  return {{lerp(sa.world_position, sb.world_position, t), lerp(sa.world_normal, sb.world_normal, t),
           lerp(sa.uv, sb.uv, t)},
          {lerp(ea.uv1, eb.uv1, t), lerp(ea.world_tangent, eb.world_tangent, t),
           lerp(ea.color, eb.color, t)}};
}

inline ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  ClipVertex r;
  r.clip = lerp(a.clip, b.clip, t);
  r.varyings = lerp(a.varyings, b.varyings, t);
  for (int k = 0; k < kMaxGouraudColors; ++k) r.gouraud[k] = lerp(a.gouraud[k], b.gouraud[k], t);
  return r;
}

// A blended draw in a depth-only pass: not drawn at all (spec: blended
// surfaces cast no shadow). Vertex processing and setup both skip it.
inline bool skipped_in_pass(const Material& material, bool depth_only) {
  return depth_only && material.alpha_mode == AlphaMode::blend;
}

// One instance after vertex processing, as parallel streams: triangle setup
// reads only the clip positions, shading only the varyings (and under Gouraud
// the colours), and a depth-only pass writes only the positions.
struct Draw {
  const Instance* instance = nullptr;
  const Material* material = nullptr;
  std::vector<Vec4> clip;
  std::vector<SurfaceVaryings> surface;  // empty in a depth-only pass
  // Empty unless the mesh has a second uv set, tangents or colours: then
  // their defaults (illum/scene.h, Mesh) stand for what the mesh lacks.
  std::vector<ExtraVaryings> extra;
  GouraudLayout gouraud_layout;
  std::vector<Rgb> gouraud;  // gouraud_layout.stride() per vertex, under Gouraud shading only
  // The clusters of triangles to set up and the vertex blocks to process;
  // null: all. The streams above hold stale values in the blocks skipped,
  // which only the triangles of culled clusters use.
  const DrawCulling* culling = nullptr;
  // The world-space varyings (`surface`, `extra`) kept from the frame
  // before for an instance that did not move: the mesh (held, so that no
  // other can take its address) and transform they were made with, and per
  // vertex block whether they are current. Only the clip positions (the
  // camera) and Gouraud's lighting are then made again.
  std::shared_ptr<const Mesh> world_mesh;
  Mat4 world_matrix;
  std::vector<uint8_t> world_current;
  std::size_t kept_blocks = 0;  // current at the frame's start: only re-projected

  std::size_t triangle_count() const { return instance->mesh->triangle_count(); }
  const uint32_t* triangle(std::size_t t) const { return &instance->mesh->indices[3 * t]; }
  ClipVertex vertex(uint32_t i) const {
    ClipVertex v{clip[i], {}, {}};
    if (!surface.empty()) v.varyings.surface = surface[i];
    if (!extra.empty()) v.varyings.extra = extra[i];
    if (!gouraud.empty()) std::copy_n(gouraud_colors(i), gouraud_layout.stride(), v.gouraud);
    return v;
  }
  const Rgb* gouraud_colors(uint32_t i) const {
    return &gouraud[std::size_t(i) * std::size_t(gouraud_layout.stride())];
  }
};

// Fills `draws` (one per instance), reusing the memory it already holds.
// Vertices to clip space by `clip_from_world`; with `shading`, the main
// pass's, also their varyings and (Gouraud) their lit colours; without, a
// depth-only pass, positions alone. With `culling` (one per instance), only
// the vertex blocks it marks used. With `keep_unmoved`, an instance that
// did not move since the last call keeps its world-space varyings
// (Draw::world_current).
void process_vertices(const Scene& scene, const Mat4& clip_from_world, const Frame* shading,
                      const std::vector<DrawCulling>* culling, ThreadPool& pool,
                      std::vector<Draw>& draws, bool keep_unmoved = false);

}  // namespace illum
