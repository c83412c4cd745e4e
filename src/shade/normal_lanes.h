// Bump and normal mapping for a batch of fragments in lanes: each
// triangle's tangent frame once, then the perturbed normal of every
// fragment in structure-of-arrays loops. The scalar functions below are
// the reference: the lanes do their IEEE operations in their order, so give
// the same floats (tests/test_normal_lanes.cpp). perturb_normals did them
// one fragment at a time, the frame again at every change of triangle
// (every 3.6 samples of bench/textured.json's batches): 190 instructions a
// sample, 15% of that scene's (docs/performance.md, step 48).
#pragma once

#include <cstdint>

#include "core/batch.h"
#include "illum/math.h"
#include "shade/weight_lanes.h"
#include "vertex/vertex_stage.h"

namespace illum {

// The surface's derivatives along the texture coordinates, dP/du and dP/dv,
// from the whole (unclipped) triangle: the tangent frame of bump and normal
// mapping. Zero where the triangle's uv are degenerate.
struct TangentFrame {
  Vec3 dp_du, dp_dv;
  bool valid = false;
};

// The frame of the triangle with corners p and texture coordinates uv.
TangentFrame tangent_frame(const Vec3 (&p)[3], const Vec2 (&uv)[3]);

// A bump map's height derivatives h_u, h_v at a fragment (central
// differences of the scaled height map, src/shade/fragment_stage.cpp).
struct BumpSlopes {
  float h_u = 0, h_v = 0;
};

// The normal n (the front side's, unit) turned by a tangent-space normal
// map's texel, along `tangent` (xyz, w the handedness).
Vec3 mapped_normal(Vec3 n, Vec4 tangent, Rgb texel);

// For a mesh without tangents, the tangent at a pixel is the triangle's
// dP/du, with its handedness.
Vec4 triangle_tangent(const TangentFrame& f, Vec3 n);

// Blinn's bumped normal from n, the frame and the height's slopes.
Vec3 bump_normal(Vec3 n, const TangentFrame& f, BumpSlopes slopes);

// What turns a batch's normals: a normal map (along the vertex tangents, or
// without them the triangle's dP/du), then a bump map.
struct NormalMapping {
  bool normal_map = false;
  bool vertex_tangents = false;
  bool bump = false;
  // Whether the frame's dP/du and dP/dv are read, or only its validity.
  bool reads_derivatives() const { return bump || (normal_map && !vertex_tangents); }
};

// One fragment's front-side normal n perturbed (unchanged where the
// frame is not valid): the scalar reference of the lanes.
Vec3 perturbed_normal(const NormalMapping& mapping, Vec3 n, const TangentFrame& frame, Vec4 tangent,
                      Rgb texel, BumpSlopes slopes);

// A batch's triangles, one lane a triangle: corner k's position and
// texture coordinates, component d at [k][d][t]; the positions only where
// the frames' derivatives are made.
struct FaceLanes {
  int count = 0;
  float p[3][3][kBatchSize];
  float uv[3][2][kBatchSize];
};

// Each triangle's frame, component d at [d][t]; where not valid (not 0),
// dP/du and dP/dv are undefined.
struct FrameLanes {
  float dp_du[3][kBatchSize], dp_dv[3][kBatchSize];
  int32_t valid[kBatchSize];  // 32 bits, as the floats: one vector's lanes
  bool all_valid = false;
};

// tangent_frame of each of faces' triangles; without `derivatives`, only
// whether it is valid.
void tangent_frame_lanes(const FaceLanes& faces, bool derivatives, FrameLanes& out);

// What the batch's fragments bring: the triangle (a lane of the frames),
// the side, the corners' tangents with the weights, the texels and slopes.
struct NormalInputs {
  int count = 0;
  const int* face = nullptr;             // fragment i lies on frames' lane face[i]
  const int32_t* back_facing = nullptr;  // not 0: the normal faces the back side
  const ExtraVaryings* const (*tangent_corners)[3][kBatchSize] = nullptr;  // vertex tangents
  const WeightLanes* weights = nullptr;                                    // with tangent_corners
  const Rgb* texel = nullptr;                                              // the normal map's
  const BumpSlopes* slopes = nullptr;                                      // the bump map's
};

// For each fragment i, normal[i] (facing the side being lit) perturbed as
// perturbed_normal does on the front side's, then turned back to its side.
void perturb_normal_lanes(const NormalMapping& mapping, const FrameLanes& frames,
                          const NormalInputs& in, VectorLanes& normal);

}  // namespace illum
