#include "shade/fragment_stage.h"

#include <algorithm>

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
// clipping). Returns I_a k_a plus the unshadowed lights; each shadowed light's
// term goes to `terms`, for the per-pixel shadow test to scale.
Rgb flat_color(const Frame& frame, const Draw& draw, const SetupTriangle& t, Vec3& face,
               std::vector<Rgb>& terms) {
  const uint32_t* idx = draw.triangle(t.face);
  Vec3 p0 = draw.varyings[idx[0]].world_position;
  Vec3 p1 = draw.varyings[idx[1]].world_position;
  Vec3 p2 = draw.varyings[idx[2]].world_position;
  SurfaceBatch surface;
  surface.count = 1;
  surface.position[0] = (p0 + p1 + p2) / 3.0f;
  Vec3 n = face_normal(p0, p1, p2);
  face = t.back_facing ? -n : n;
  surface.normal[0] = face;
  surface.to_viewer[0] = normalize(frame.eye - surface.position[0]);
  Rgb color;
  illuminate(frame.unshadowed_lights, frame.ambient, *draw.material, surface, &color);
  terms.resize(frame.shadowed_lights.size());
  for (std::size_t j = 0; j < terms.size(); ++j) {
    LightSums sums;
    sum_lights(std::span(&frame.shadowed_lights[j], 1), draw.material->brdf, surface, sums);
    terms[j] = sums.diffuse[0] + sums.specular[0];
  }
  return color;
}

void shade_batch(const Frame& frame, const Draw& draw, const SetupChunk& chunk,
                 const SetupTriangle& t, const Fragment* fragments, int count, Rgb flat,
                 Vec3 flat_normal, ShadingScratch& scratch, Rgb* colors) {
  Vec3 position[kBatchSize];
  Vec3 normal[kBatchSize];
  Weights weights[kBatchSize];
  const TriangleVertices vertices{draw, chunk};
  const Varyings& a = vertices.varyings(t.vertex[0]);
  const Varyings& b = vertices.varyings(t.vertex[1]);
  const Varyings& c = vertices.varyings(t.vertex[2]);
  const std::size_t shadowed = frame.shadowed_maps.size();
  for (int i = 0; i < count; ++i) {
    Weights w = perspective_weights(t, fragments[i].sx, fragments[i].sy);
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
      illuminate(frame.lights, frame.ambient, *draw.material, surface, lit,
                 shadowed ? std::span<const float* const>(scratch.light_visibility)
                          : std::span<const float* const>());
      break;
    }
    case ShadingModel::gouraud: {
      const int side = t.back_facing ? 1 : 0;
      const Rgb* ga = vertices.gouraud(t.vertex[0]).side[side];
      const Rgb* gb = vertices.gouraud(t.vertex[1]).side[side];
      const Rgb* gc = vertices.gouraud(t.vertex[2]).side[side];
      for (int i = 0; i < count; ++i) {
        const Weights& w = weights[i];
        auto interpolate = [&](int k) { return ga[k] * w.b[0] + gb[k] * w.b[1] + gc[k] * w.b[2]; };
        Rgb color = interpolate(0);
        // Spec: each shadowed light's vertex terms, interpolated on their own,
        // scaled by the pixel's lit fraction.
        for (std::size_t j = 0; j < shadowed; ++j)
          color += interpolate(1 + int(j)) * visibility(j, i);
        lit[i] = shadowed ? clamp01(color) : color;
      }
      break;
    }
    case ShadingModel::flat:
      for (int i = 0; i < count; ++i) {
        Rgb color = flat;
        for (std::size_t j = 0; j < shadowed; ++j)
          color += scratch.flat_terms[j] * visibility(j, i);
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
    Rgb flat{};
    Vec3 flat_normal{};
    if (frame.shading == ShadingModel::flat)
      flat = flat_color(frame, draw, t, flat_normal, scratch.flat_terms);
    for (std::size_t b = begin; b < end; b += kBatchSize) {
      int count = int(std::min<std::size_t>(kBatchSize, end - b));
      for (int k = 0; k < count; ++k) {
        int i = int(keys[b + std::size_t(k)] & 0xffffffffu);
        fragments[k] = {i, tile.x0 + i % kTileSize, tile.y0 + i / kTileSize};
      }
      shade_batch(frame, draw, chunk, t, fragments, count, flat, flat_normal, scratch, colors);
    }
    begin = end;
  }
}

}  // namespace illum
