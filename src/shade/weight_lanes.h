// Perspective-correct weights for a batch of fragments at once, and the
// surface they interpolate, in lanes. The weights are
// the same floats as perspective_weights and
// perspective_weights_and_neighbours (src/raster/rasterizer.h), which the
// fragment stage called for every sample (about 90 instructions of the 150
// a plain Gouraud sample took, docs/performance.md).
#pragma once

#include "core/batch.h"
#include "shade/fragment_stage.h"
#include "texture/texture_lanes.h"

namespace illum {

// Weight k of fragment i at b[k][i] (structure of arrays).
struct WeightLanes {
  float b[3][kBatchSize];
  Weights operator[](int i) const { return {{b[0][i], b[1][i], b[2][i]}}; }
};

// perspective_weights(*f.triangle, f.sx, f.sy) for each of `count` fragments.
void perspective_weight_lanes(const Fragment* fragments, int count, WeightLanes& here);

// perspective_weights_and_neighbours for each of `count` fragments.
void neighbour_weight_lanes(const Fragment* fragments, int count, WeightLanes& here,
                            WeightLanes& right, WeightLanes& down);

// Each fragment's world position and normal, its corners' varyings under
// the weights, with the operations of Vec3's corners.at(...) and
// normalize() in the same order (the same floats), into position[i] and
// normal[i] (not yet turned to the side being lit); with `eye`, also the
// unit vector toward it into to_viewer[i].
void interpolate_surface_lanes(const SurfaceVaryings* const (&corners)[3][kBatchSize],
                               const WeightLanes& weights, int count, const Vec3* eye,
                               VectorLanes& position, VectorLanes& normal, VectorLanes& to_viewer);

// A texture-coordinate set at each fragment's three corners, one lane a
// fragment: [corner][u or v][fragment].
struct CornerUvLanes {
  float uv[3][2][kBatchSize];
};

// Each fragment's texture coordinates under the weights `here`, and their
// changes toward the next sample right and down (under `right` and `down`),
// with the operations of Vec2's corners.at(...) in the same order (the same
// floats), into out[0 .. count).
void uv_derivative_lanes(const CornerUvLanes& corners, const WeightLanes& here,
                         const WeightLanes& right, const WeightLanes& down, int count,
                         UvLanes& out);

}  // namespace illum
