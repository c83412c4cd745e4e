#include "shade/fragment_stage.h"

#include <algorithm>

#include "scene/normals.h"
#include "shade/illumination.h"

namespace illum {

namespace {

struct Fragment {
  int index;   // in the tile's buffers
  int sx, sy;  // sample coordinates
};

// Spec, flat: "the equation evaluated once with the triangle's geometric
// normal, at the triangle's centroid" (of the whole triangle, before clipping).
Rgb flat_color(const Frame& frame, const Draw& draw, const SetupTriangle& t) {
  const uint32_t* idx = draw.triangle(t.face);
  Vec3 p0 = draw.vertices[idx[0]].varyings.world_position;
  Vec3 p1 = draw.vertices[idx[1]].varyings.world_position;
  Vec3 p2 = draw.vertices[idx[2]].varyings.world_position;
  SurfaceBatch surface;
  surface.count = 1;
  surface.position[0] = (p0 + p1 + p2) / 3.0f;
  Vec3 n = face_normal(p0, p1, p2);
  surface.normal[0] = t.back_facing ? -n : n;
  surface.to_viewer[0] = normalize(frame.eye - surface.position[0]);
  Rgb color;
  illuminate(frame.lights, frame.ambient, *draw.material, surface, &color);
  return color;
}

void shade_batch(const Frame& frame, const Draw& draw, const SetupTriangle& t,
                 const Fragment* fragments, int count, const Rgb& flat, Rgb* colors) {
  Vec3 position[kBatchSize];
  Rgb lit[kBatchSize];
  SurfaceBatch surface;
  const bool phong = frame.shading == ShadingModel::phong;
  const int side = t.back_facing ? 1 : 0;
  for (int i = 0; i < count; ++i) {
    Weights w = perspective_weights(t, fragments[i].sx, fragments[i].sy);
    const Varyings& a = t.vertex[0]->varyings;
    const Varyings& b = t.vertex[1]->varyings;
    const Varyings& c = t.vertex[2]->varyings;
    position[i] = a.world_position * w.b[0] + b.world_position * w.b[1] + c.world_position * w.b[2];
    switch (frame.shading) {
      case ShadingModel::phong: {
        // Phong shading: interpolated normals, renormalized per pixel.
        Vec3 n =
            normalize(a.world_normal * w.b[0] + b.world_normal * w.b[1] + c.world_normal * w.b[2]);
        surface.position[i] = position[i];
        surface.normal[i] = t.back_facing ? -n : n;
        surface.to_viewer[i] = normalize(frame.eye - position[i]);
        break;
      }
      case ShadingModel::gouraud:
        lit[i] = a.gouraud_color[side] * w.b[0] + b.gouraud_color[side] * w.b[1] +
                 c.gouraud_color[side] * w.b[2];
        break;
      case ShadingModel::flat:
        lit[i] = flat;
        break;
    }
  }
  if (phong) {
    surface.count = count;
    illuminate(frame.lights, frame.ambient, *draw.material, surface, lit);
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
    const SetupTriangle& t = setup.triangle(id);
    const Draw& draw = draws[t.draw];
    Rgb flat = frame.shading == ShadingModel::flat ? flat_color(frame, draw, t) : Rgb{};
    for (std::size_t b = begin; b < end; b += kBatchSize) {
      int count = int(std::min<std::size_t>(kBatchSize, end - b));
      for (int k = 0; k < count; ++k) {
        int i = int(keys[b + std::size_t(k)] & 0xffffffffu);
        fragments[k] = {i, tile.x0 + i % kTileSize, tile.y0 + i / kTileSize};
      }
      shade_batch(frame, draw, t, fragments, count, flat, colors);
    }
    begin = end;
  }
}

}  // namespace illum
