// Triangle setup of 16 triangles at once, in AVX-512 lanes: what
// setup_chunk does for each triangle none of whose vertices is outside the
// guard band (the outcode tests, culled_by_area, setup_unculled_triangle),
// with the same integers, so that each kept triangle and its box are the
// ones a triangle at a time gives. One at a time, that was a chain of
// dependent loads, compares and copies per triangle, a third of a
// 1M-triangle frame's setup.
#pragma once

#include <cstdint>

#include "setup/setup_stage.h"

namespace illum {

inline constexpr int kSetupLanes = 16;

struct alignas(64) SetUpSixteen {
  SetupTriangle triangles[kSetupLanes];  // face_and_side has the back-face bit alone
  int32_t min_x[kSetupLanes], min_y[kSetupLanes], max_x[kSetupLanes], max_y[kSetupLanes];
  unsigned kept = 0;  // bit j: triangle j is kept (not culled, covers a sample)

  SampleBox box(int j) const { return {min_x[j], min_y[j], max_x[j], max_y[j]}; }
};

// Sets up the 16 triangles whose vertex indices are indices[0..48), as
// setup_chunk would, into `out`; false, with `out` unspecified, when one of
// them needs clipping (then the caller sets them up one at a time). Only
// where best_raster_lanes() is RasterLanes::avx512. `screen.outcodes` holds
// 3 bytes more than the vertices (read 4 at a time).
bool set_up_sixteen(const uint32_t* indices, const ScreenVertices& screen, bool double_sided,
                    Viewport viewport, SetUpSixteen& out);

}  // namespace illum
