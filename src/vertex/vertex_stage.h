// Stage 1, vertex processing: every instance's vertices go to world space
// (points by the matrix, normals by its inverse transpose) and to clip space;
// under Gouraud shading each vertex is also lit here.
#pragma once

#include <vector>

#include "core/thread_pool.h"
#include "render/frame.h"

namespace illum {

// Gouraud shading keeps this many shadowed lights' vertex terms apart.
inline constexpr int kMaxGouraudShadowedLights = 4;

// The attributes interpolated across a triangle (perspective-correct).
struct Varyings {
  Vec3 world_position;
  Vec3 world_normal;
  Vec2 uv;
  Vec2 uv1;            // the second texture-coordinate set (Mesh::uvs1)
  Vec4 world_tangent;  // xyz tangent, w handedness (illum/scene.h, Mesh)
  Rgb color{1, 1, 1};  // the vertex colour (Mesh::colors), white without
};

// Gouraud shading's vertex colours, each clamped to [0,1] (spec, "Gouraud
// with a texture"): diffuse[s][0] is I_a k_a plus the diffuse terms of every
// light without shadows, diffuse[s][1 + j] shadowed light j's diffuse term;
// specular[s][k] likewise. An untextured material keeps the whole clamped
// colour in `diffuse` and zero specular. Side 0 is lit from the front, side 1
// from the back (double-sided materials).
struct GouraudColors {
  Rgb diffuse[2][1 + kMaxGouraudShadowedLights];
  Rgb specular[2][1 + kMaxGouraudShadowedLights];
};

// A whole vertex, as clipping makes new ones.
struct ClipVertex {
  Vec4 clip;  // clip-space position
  Varyings varyings;
  GouraudColors gouraud;
};

inline Varyings lerp(const Varyings& a, const Varyings& b, float t) {
  return {lerp(a.world_position, b.world_position, t),
          lerp(a.world_normal, b.world_normal, t),
          {a.uv.x + (b.uv.x - a.uv.x) * t, a.uv.y + (b.uv.y - a.uv.y) * t},
          {a.uv1.x + (b.uv1.x - a.uv1.x) * t, a.uv1.y + (b.uv1.y - a.uv1.y) * t},
          lerp(a.world_tangent, b.world_tangent, t),
          lerp(a.color, b.color, t)};
}

inline ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  ClipVertex r;
  r.clip = lerp(a.clip, b.clip, t);
  r.varyings = lerp(a.varyings, b.varyings, t);
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k <= kMaxGouraudShadowedLights; ++k) {
      r.gouraud.diffuse[s][k] = lerp(a.gouraud.diffuse[s][k], b.gouraud.diffuse[s][k], t);
      r.gouraud.specular[s][k] = lerp(a.gouraud.specular[s][k], b.gouraud.specular[s][k], t);
    }
  return r;
}

// One instance after vertex processing, as parallel streams: triangle setup
// reads only the clip positions, shading only the varyings (and under Gouraud
// the colours), and a depth-only pass writes only the positions.
struct Draw {
  const Instance* instance = nullptr;
  const Material* material = nullptr;
  std::vector<Vec4> clip;
  std::vector<Varyings> varyings;      // empty in a depth-only pass
  std::vector<GouraudColors> gouraud;  // filled under Gouraud shading only

  std::size_t triangle_count() const { return instance->mesh->triangle_count(); }
  const uint32_t* triangle(std::size_t t) const { return &instance->mesh->indices[3 * t]; }
  ClipVertex vertex(uint32_t i) const {
    ClipVertex v{clip[i], varyings.empty() ? Varyings{} : varyings[i], {}};
    if (!gouraud.empty()) v.gouraud = gouraud[i];
    return v;
  }
};

// Fills `draws` (one per instance), reusing the memory it already holds.
void process_vertices(const Scene& scene, const Frame& frame, ThreadPool& pool,
                      std::vector<Draw>& draws);

}  // namespace illum
