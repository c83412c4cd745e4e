// Stage 3, triangle setup: clip space to the sample grid, snapped to fixed
// point, oriented, culled, with the edge functions of Pineda (1988) and the
// top-left fill rule of Direct3D / OpenGL. Integer edge functions make
// rasterization exact: across a shared edge every sample belongs to exactly
// one of the two triangles (watertight).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "vertex/vertex_stage.h"

namespace illum {

inline constexpr int kSubpixelBits = 8;  // 1/256 sample, as Direct3D's 8 bits
inline constexpr int64_t kSubpixelOne = int64_t(1) << kSubpixelBits;
inline constexpr int64_t kSubpixelHalf = kSubpixelOne / 2;

// Screen coordinates are kept within +-2^20 samples so that edge functions
// (products of two coordinate differences) fit in 64 bits.
inline constexpr double kMaxScreenCoordinate = double(1 << 20);

// Marks a SetupTriangle vertex that clipping made.
inline constexpr uint32_t kClippedVertex = 1u << 31;

// Fixed-point coordinate of the centre of sample column/row i.
constexpr int64_t sample_centre(int i) {
  return int64_t(i) * kSubpixelOne + kSubpixelHalf;
}

// The samples to visit, inclusive: the sample centres inside a triangle's
// bounding box.
struct SampleBox {
  int32_t min_x, min_y, max_x, max_y;
  bool empty() const { return min_x > max_x || min_y > max_y; }
};

// Division by kSubpixelOne rounding down and up: C++20's >> of a negative
// number is arithmetic, a floor.
constexpr int64_t floor_div_subpixel(int64_t a) {
  return a >> kSubpixelBits;
}
constexpr int64_t ceil_div_subpixel(int64_t a) {
  return -((-a) >> kSubpixelBits);
}

// The smaller and larger of two coordinates without a branch (std::min
// branched here, on comparisons as hard to guess as a coin: 0.5
// mispredictions a triangle). Coordinates are within +-2^28 (the guard
// band), so their difference fits 32 bits.
constexpr int32_t min_of(int32_t a, int32_t b) {
  const int32_t d = a - b;
  return b + (d & (d >> 31));
}
constexpr int32_t max_of(int32_t a, int32_t b) {
  const int32_t d = a - b;
  return a - (d & (d >> 31));
}

// One cache line: setup writes every triangle and every tile it touches
// reads it, so its bytes are the geometry's memory traffic (41 MB a frame
// at 1M triangles as 96 bytes). What is cheap to compute from the
// vertices (the area, the sample box, the fill rule's biases) is not kept.
struct alignas(64) SetupTriangle {
  // Vertices on the sample grid, x right and y down, in 1/256 sample units,
  // ordered so that the area is positive (clockwise on screen).
  int32_t x[3], y[3];
  float z[3];      // window depth in [0, 1]
  float inv_w[3];  // 1 / w_clip, for perspective-correct interpolation
  // The draw's vertex index, or kClippedVertex | index into the chunk's clipped_vertices.
  uint32_t vertex[3];
  uint32_t face_and_side;  // the triangle's index in its mesh; bit 31: a back face

  static constexpr uint32_t kBackFacing = 1u << 31;
  uint32_t face() const { return face_and_side & ~kBackFacing; }
  bool back_facing() const { return face_and_side & kBackFacing; }  // of a double-sided material
  // An unclipped triangle's vertex indices in its mesh's order, read from
  // this cache line rather than the index buffer: setup_unculled_triangle
  // swapped a front face's last two. False for a piece of a clipped one.
  bool mesh_order(uint32_t (&out)[3]) const {
    if ((vertex[0] | vertex[1] | vertex[2]) & kClippedVertex) return false;
    const bool swapped = !back_facing();
    out[0] = vertex[0];
    out[1] = vertex[swapped ? 2 : 1];
    out[2] = vertex[swapped ? 1 : 2];
    return true;
  }

  // Edge function of the edge opposite vertex i at fixed-point (px, py):
  // positive inside; vertex i's barycentric weight is edge(i) / area.
  int64_t edge(int i, int64_t px, int64_t py) const {
    int a = (i + 1) % 3, b = (i + 2) % 3;
    return int64_t(x[b] - x[a]) * (py - y[a]) - int64_t(y[b] - y[a]) * (px - x[a]);
  }
  // Twice the triangle's area, positive.
  int64_t area() const { return edge(0, x[0], y[0]); }
  // The top-left rule's bias of the edge opposite vertex i: 0 for a top or
  // left edge, -1 otherwise. Clockwise on a y-down screen, left edges go up
  // and top edges go right. (Bitwise, not branches: an edge's direction is
  // as hard to guess as a coin.)
  int edge_bias(int i) const {
    const int a = (i + 1) % 3, b = (i + 2) % 3;
    const int64_t dx = x[b] - x[a], dy = y[b] - y[a];
    return -int(!((dy < 0) | ((dy == 0) & (dx > 0))));
  }
  // Whether the sample centre (px, py) is covered, by the top-left rule.
  bool covers(int64_t px, int64_t py) const {
    return edge(0, px, py) + edge_bias(0) >= 0 && edge(1, px, py) + edge_bias(1) >= 0 &&
           edge(2, px, py) + edge_bias(2) >= 0;
  }
  // The sample centres in the bounding box of the vertices (sample i's
  // centre is at i + 1/2), before any clamping to the viewport.
  SampleBox box() const {
    const int64_t lo_x = min_of(x[0], min_of(x[1], x[2])), hi_x = max_of(x[0], max_of(x[1], x[2]));
    const int64_t lo_y = min_of(y[0], min_of(y[1], y[2])), hi_y = max_of(y[0], max_of(y[1], y[2]));
    return {int32_t(ceil_div_subpixel(lo_x - kSubpixelHalf)),
            int32_t(ceil_div_subpixel(lo_y - kSubpixelHalf)),
            int32_t(floor_div_subpixel(hi_x - kSubpixelHalf)),
            int32_t(floor_div_subpixel(hi_y - kSubpixelHalf))};
  }
};
static_assert(sizeof(SetupTriangle) == 64);

// The vector instructions that setup and the walk of small triangles run
// in: SSE2, the baseline, or AVX-512 (16 lanes: 16 triangles set up at
// once, a block of 4 x 4 samples per vector) where the processor has it.
// Both give the same triangles, samples and depths.
enum class RasterLanes { baseline, avx512 };
RasterLanes best_raster_lanes();  // this processor's widest

struct Viewport {
  int width, height;  // in samples
};

// A vertex on the sample grid: the viewport transform, snapped, done once per
// vertex and shared by every triangle that uses it.
struct ScreenVertex {
  int32_t x, y;  // 1/256 sample units, y down
  float z;       // window depth, clamped to [0, 1]
  float inv_w;   // 1 / w_clip
};

// A snapped coordinate: rounded to nearest, ties to even, as std::llrint
// rounds in the default mode. Adding and taking away 1.5 * 2^52 leaves the
// nearest integer below 2^51, which the conversion keeps exactly; unlike
// llrint it vectorizes without AVX-512DQ (the viewport pass,
// setup/screen_lanes.h). The guard band keeps a vertex inside it within
// 2^28; outside it (never snapped for a triangle) and for NaN, 0, as
// llrint's result in 32 bits is for NaN.
inline int32_t snap_to_grid(double v) {
  constexpr double kShift = 0x1.8p52;
  return std::abs(v) < 0x1p30 ? int32_t((v + kShift) - kShift) : 0;
}

// Meaningful only for a vertex inside the guard band with w > 0 (clipping
// made sure); any other gives some vertex, without undefined behaviour.
// Inline: the viewport pass runs it for every vertex of the frame.
inline ScreenVertex to_screen(const Vec4& p, Viewport viewport) {
  ScreenVertex v;
  double inv_w = 1.0 / double(p.w);
  // Viewport transform (GL 2.1, 2.11.1) with y flipped: row 0 is the top.
  double sx = (double(p.x) * inv_w * 0.5 + 0.5) * viewport.width;
  double sy = (0.5 - double(p.y) * inv_w * 0.5) * viewport.height;
  v.x = snap_to_grid(sx * double(kSubpixelOne));
  v.y = snap_to_grid(sy * double(kSubpixelOne));
  v.z = std::clamp(float(double(p.z) * inv_w * 0.5 + 0.5), 0.0f, 1.0f);
  v.inv_w = float(inv_w);
  return v;
}

// Twice the signed area of the snapped triangle (a, b, c); with y down, a
// face counter-clockwise in the camera's view is positive.
inline int64_t twice_signed_area(const ScreenVertex& a, const ScreenVertex& b,
                                 const ScreenVertex& c) {
  return (int64_t(b.x) - a.x) * (int64_t(c.y) - a.y) - (int64_t(c.x) - a.x) * (int64_t(b.y) - a.y);
}

// Whether a triangle of that area is culled: degenerate after snapping, or
// a back face (GL's glCullFace(GL_BACK)) where back faces are not drawn.
inline bool culled_by_area(int64_t twice_area, bool double_sided) {
  return twice_area == 0 || (twice_area > 0 && !double_sided);
}

// Sets up a triangle from its snapped vertices, as below; `box` is its
// sample box clamped to the viewport.
bool setup_triangle(const ScreenVertex (&v)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& out, SampleBox& box);
// The same, for a triangle that is not culled_by_area(twice_signed_area(v...)),
// which the caller has found.
bool setup_unculled_triangle(const ScreenVertex (&v)[3], const uint32_t (&refs)[3],
                             int64_t twice_area, Viewport viewport, SetupTriangle& out,
                             SampleBox& box);

// Sets up the (already clipped) triangle with clip-space positions clip[0..2]
// and vertex references refs[0..2], counter-clockwise when front-facing.
// Returns false when it is culled, degenerate after snapping, or covers no
// sample centre of the viewport.
bool setup_triangle(const Vec4 (&clip)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& out, SampleBox& box);
bool setup_triangle(const Vec4 (&clip)[3], const uint32_t (&refs)[3], bool double_sided,
                    Viewport viewport, SetupTriangle& out);

}  // namespace illum
