#include "shade/fragment_stage.h"

#include <algorithm>

#include "illum/texture.h"
#include "scene/normals.h"
#include "shade/illumination.h"
#include "shadow/shadow_map.h"

namespace illum {

namespace {

struct Fragment {
  int index;   // in the tile's buffers
  int sx, sy;  // sample coordinates
};

// Spec, flat: "the equation evaluated once with the triangle's geometric
// normal, at the triangle's centroid" (of the whole triangle, before
// clipping). Fills scratch.flat_diffuse / flat_specular: [0] I_a k_a and the
// unshadowed lights, [1 + j] shadowed light j, for the per-pixel texel and
// shadow test to scale. Returns the (possibly flipped) geometric normal.
Vec3 light_flat_triangle(const Frame& frame, const Draw& draw, const SetupTriangle& t,
                         ShadingScratch& scratch) {
  const uint32_t* idx = draw.triangle(t.face);
  Vec3 p0 = draw.varyings[idx[0]].world_position;
  Vec3 p1 = draw.varyings[idx[1]].world_position;
  Vec3 p2 = draw.varyings[idx[2]].world_position;
  SurfaceBatch surface;
  surface.count = 1;
  surface.position[0] = (p0 + p1 + p2) / 3.0f;
  Vec3 n = face_normal(p0, p1, p2);
  surface.normal[0] = t.back_facing ? -n : n;
  surface.to_viewer[0] = normalize(frame.eye - surface.position[0]);
  const std::size_t groups = 1 + frame.shadowed_lights.size();
  scratch.flat_diffuse.resize(groups);
  scratch.flat_specular.resize(groups);
  illuminate_split(frame.unshadowed_lights, frame.ambient, *draw.material, surface,
                   &scratch.flat_diffuse[0], &scratch.flat_specular[0]);
  for (std::size_t j = 1; j < groups; ++j) {
    LightSums sums;
    sum_lights(std::span(&frame.shadowed_lights[j - 1], 1), draw.material->brdf, surface, sums);
    scratch.flat_diffuse[j] = sums.diffuse[0];
    scratch.flat_specular[j] = sums.specular[0];
  }
  return surface.normal[0];
}

Vec2 interpolate_uv(const Varyings& a, const Varyings& b, const Varyings& c, const Weights& w) {
  return {a.uv.x * w.b[0] + b.uv.x * w.b[1] + c.uv.x * w.b[2],
          a.uv.y * w.b[0] + b.uv.y * w.b[1] + c.uv.y * w.b[2]};
}

void shade_batch(const Frame& frame, const Draw& draw, const SetupChunk& chunk,
                 const SetupTriangle& t, const Fragment* fragments, int count, Vec3 flat_normal,
                 ShadingScratch& scratch, Rgb* colors) {
  Vec3 position[kBatchSize];
  Vec3 normal[kBatchSize];
  Weights weights[kBatchSize];
  Rgb texel[kBatchSize];
  const TriangleVertices vertices{draw, chunk};
  const Varyings& a = vertices.varyings(t.vertex[0]);
  const Varyings& b = vertices.varyings(t.vertex[1]);
  const Varyings& c = vertices.varyings(t.vertex[2]);
  const std::size_t shadowed = frame.shadowed_maps.size();
  const Material& material = *draw.material;
  const Texture* texture = material.texture_map.get();
  for (int i = 0; i < count; ++i) {
    const int sx = fragments[i].sx, sy = fragments[i].sy;
    Weights w = perspective_weights(t, sx, sy);
    weights[i] = w;
    position[i] = a.world_position * w.b[0] + b.world_position * w.b[1] + c.world_position * w.b[2];
    if (frame.shading == ShadingModel::flat) {
      normal[i] = flat_normal;
    } else if (frame.shading == ShadingModel::phong || shadowed > 0) {
      // Phong shading: interpolated normals, renormalized per pixel.
      Vec3 n =
          normalize(a.world_normal * w.b[0] + b.world_normal * w.b[1] + c.world_normal * w.b[2]);
      normal[i] = t.back_facing ? -n : n;
    }
    if (texture) {
      // The level of detail from the change of uv to the next sample right
      // and down, evaluated on the triangle's plane (GL 4.6, section 8.14.1).
      Vec2 uv = interpolate_uv(a, b, c, w);
      Vec2 right = interpolate_uv(a, b, c, perspective_weights(t, sx + 1, sy));
      Vec2 down = interpolate_uv(a, b, c, perspective_weights(t, sx, sy + 1));
      float lod = texture->lod({right.x - uv.x, right.y - uv.y}, {down.x - uv.x, down.y - uv.y});
      texel[i] = texture->sample(uv, lod, material.texture_sampler);
    } else {
      texel[i] = {1, 1, 1};
    }
  }
  // The shadow test is per pixel in every shading model.
  for (std::size_t j = 0; j < shadowed; ++j)
    for (int i = 0; i < count; ++i)
      scratch.visibility[j * kBatchSize + std::size_t(i)] =
          frame.shadowed_maps[j]->lit_fraction(position[i], normal[i]);
  auto visibility = [&](std::size_t j, int i) {
    return scratch.visibility[j * kBatchSize + std::size_t(i)];
  };

  Rgb lit[kBatchSize];
  switch (frame.shading) {
    case ShadingModel::phong: {
      SurfaceBatch surface;
      surface.count = count;
      for (int i = 0; i < count; ++i) {
        surface.position[i] = position[i];
        surface.normal[i] = normal[i];
        surface.to_viewer[i] = normalize(frame.eye - position[i]);
      }
      Rgb diffuse[kBatchSize], specular[kBatchSize];
      illuminate_split(frame.lights, frame.ambient, material, surface, diffuse, specular,
                       shadowed ? std::span<const float* const>(scratch.light_visibility)
                                : std::span<const float* const>());
      // Spec: the texel multiplies k_d and k_a.
      for (int i = 0; i < count; ++i) lit[i] = texel[i] * diffuse[i] + specular[i];
      break;
    }
    case ShadingModel::gouraud: {
      const int side = t.back_facing ? 1 : 0;
      const GouraudColors& ga = vertices.gouraud(t.vertex[0]);
      const GouraudColors& gb = vertices.gouraud(t.vertex[1]);
      const GouraudColors& gc = vertices.gouraud(t.vertex[2]);
      for (int i = 0; i < count; ++i) {
        const Weights& w = weights[i];
        // Spec: per pixel I = clamp(T * primary + secondary); each shadowed
        // light's vertex terms interpolated on their own and scaled by the
        // pixel's lit fraction.
        auto term = [&](int k) {
          Rgb d = ga.diffuse[side][k] * w.b[0] + gb.diffuse[side][k] * w.b[1] +
                  gc.diffuse[side][k] * w.b[2];
          Rgb s = ga.specular[side][k] * w.b[0] + gb.specular[side][k] * w.b[1] +
                  gc.specular[side][k] * w.b[2];
          return texel[i] * d + s;
        };
        Rgb color = term(0);
        for (std::size_t j = 0; j < shadowed; ++j) color += term(1 + int(j)) * visibility(j, i);
        lit[i] = shadowed || texture ? clamp01(color) : color;
      }
      break;
    }
    case ShadingModel::flat:
      // Spec: "the colour is lit at the centroid; the texel, the shadow test
      // and fog are per pixel".
      for (int i = 0; i < count; ++i) {
        Rgb color = texel[i] * scratch.flat_diffuse[0] + scratch.flat_specular[0];
        for (std::size_t j = 1; j <= shadowed; ++j)
          color += (texel[i] * scratch.flat_diffuse[j] + scratch.flat_specular[j]) *
                   visibility(j - 1, i);
        lit[i] = color;
      }
      break;
  }
  // Fog is per pixel in every shading model, from the eye-to-surface distance.
  for (int i = 0; i < count; ++i)
    colors[fragments[i].index] = apply_fog(frame.fog, lit[i], length(position[i] - frame.eye));
}

}  // namespace

void shade_tile(const Frame& frame, const std::vector<Draw>& draws, const SetupFrame& setup,
                const TileBuffer& tile, ShadingScratch& scratch, Rgb* colors) {
  // Group the visible samples by triangle: sort (triangle id, sample index).
  std::vector<uint64_t>& keys = scratch.keys;
  keys.clear();
  // Each shadowed light's row of lit fractions, and for Phong shading the
  // same rows by light index (null for lights without shadows).
  const std::size_t shadowed = frame.shadowed_maps.size();
  scratch.visibility.resize(shadowed * kBatchSize);
  scratch.light_visibility.assign(frame.lights.size(), nullptr);
  for (std::size_t l = 0, j = 0; l < frame.lights.size(); ++l)
    if (frame.shadows[l]) scratch.light_visibility[l] = &scratch.visibility[j++ * kBatchSize];
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      int i = y * kTileSize + x;
      if (tile.triangle[i] == kNoTriangle)
        colors[i] = frame.background;
      else
        keys.push_back(uint64_t(tile.triangle[i]) << 32 | uint32_t(i));
    }
  std::sort(keys.begin(), keys.end());

  Fragment fragments[kBatchSize];
  for (std::size_t begin = 0; begin < keys.size();) {
    uint32_t id = uint32_t(keys[begin] >> 32);
    std::size_t end = begin;
    while (end < keys.size() && uint32_t(keys[end] >> 32) == id) ++end;
    const SetupChunk& chunk = setup.chunk_of(id);
    const SetupTriangle& t = chunk.triangles[id - chunk.first_id];
    const Draw& draw = draws[t.draw];
    Vec3 flat_normal{};
    if (frame.shading == ShadingModel::flat)
      flat_normal = light_flat_triangle(frame, draw, t, scratch);
    for (std::size_t b = begin; b < end; b += kBatchSize) {
      int count = int(std::min<std::size_t>(kBatchSize, end - b));
      for (int k = 0; k < count; ++k) {
        int i = int(keys[b + std::size_t(k)] & 0xffffffffu);
        fragments[k] = {i, tile.x0 + i % kTileSize, tile.y0 + i / kTileSize};
      }
      shade_batch(frame, draw, chunk, t, fragments, count, flat_normal, scratch, colors);
    }
    begin = end;
  }
}

}  // namespace illum
