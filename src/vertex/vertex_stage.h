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
  // Gouraud colours, clamped to [0,1]; [side][0] is I_a k_a plus every light
  // without shadows, [side][1 + j] the term of shadowed light j. Side 0 is
  // lit from the front, side 1 from the back (double-sided materials).
  Rgb gouraud[2][1 + kMaxGouraudShadowedLights];
};

struct ClipVertex {
  Vec4 clip;  // clip-space position
  Varyings varyings;
};

inline ClipVertex lerp(const ClipVertex& a, const ClipVertex& b, float t) {
  ClipVertex r;
  r.clip = lerp(a.clip, b.clip, t);
  r.varyings.world_position = lerp(a.varyings.world_position, b.varyings.world_position, t);
  r.varyings.world_normal = lerp(a.varyings.world_normal, b.varyings.world_normal, t);
  r.varyings.uv = {a.varyings.uv.x + (b.varyings.uv.x - a.varyings.uv.x) * t,
                   a.varyings.uv.y + (b.varyings.uv.y - a.varyings.uv.y) * t};
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k <= kMaxGouraudShadowedLights; ++k)
      r.varyings.gouraud[s][k] = lerp(a.varyings.gouraud[s][k], b.varyings.gouraud[s][k], t);
  return r;
}

// One instance after vertex processing.
struct Draw {
  const Instance* instance = nullptr;
  const Material* material = nullptr;
  std::vector<ClipVertex> vertices;
  std::size_t triangle_count() const { return instance->mesh->triangle_count(); }
  const uint32_t* triangle(std::size_t t) const { return &instance->mesh->indices[3 * t]; }
};

// Fills `draws` (one per instance), reusing the memory it already holds.
void process_vertices(const Scene& scene, const Frame& frame, ThreadPool& pool,
                      std::vector<Draw>& draws);

}  // namespace illum
