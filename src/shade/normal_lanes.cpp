#include "shade/normal_lanes.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/simd_clones.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace illum {

TangentFrame tangent_frame(const Vec3 (&p)[3], const Vec2 (&uv)[3]) {
  Vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
  float du1 = uv[1].x - uv[0].x, dv1 = uv[1].y - uv[0].y, du2 = uv[2].x - uv[0].x,
        dv2 = uv[2].y - uv[0].y;
  float det = du1 * dv2 - du2 * dv1;
  if (std::abs(det) < 1e-20f) return {};
  float r = 1 / det;
  return {(e1 * dv2 - e2 * dv1) * r, (e2 * du1 - e1 * du2) * r, true};
}

// A tangent-space normal map (glTF 2.0, 3.9.3: +x along the tangent, +y
// along cross(n, tangent) * handedness - up the image -, +z the surface
// normal), the interpolated tangent made orthogonal to the shading normal n
// (Gram-Schmidt), as MikkTSpace's per-pixel reconstruction does.
Vec3 mapped_normal(Vec3 n, Vec4 tangent, Rgb texel) {
  Vec3 t_axis = normalize(tangent.xyz() - n * dot(n, tangent.xyz()));
  Vec3 b_axis = cross(n, t_axis) * tangent.w;
  Vec3 t = texel * 2.0f - Rgb{1, 1, 1};
  return normalize(t_axis * t.x + b_axis * t.y + n * t.z);
}

Vec4 triangle_tangent(const TangentFrame& f, Vec3 n) {
  float handedness = dot(cross(n, f.dp_du), f.dp_dv) < 0 ? -1.0f : 1.0f;
  return {f.dp_du.x, f.dp_du.y, f.dp_du.z, handedness};
}

// Blinn 1978: the surface displaced by h(u, v) along its normal n has the
// normal P'_u x P'_v = P_u x P_v + h_u (n x P_v) + h_v (P_u x n).
Vec3 bump_normal(Vec3 n, const TangentFrame& f, BumpSlopes slopes) {
  // Blinn's normal is P_u x P_v. Where the texture is mirrored on the
  // surface (a negative scale, u running backwards) that points against n,
  // and the height's terms turn with it: else a bump becomes a dent.
  const Vec3 uv_normal = cross(f.dp_du, f.dp_dv);
  const float handedness = dot(uv_normal, n) < 0 ? -1.0f : 1.0f;
  Vec3 base = n * length(uv_normal);
  return normalize(base + cross(n, f.dp_dv) * (slopes.h_u * handedness) +
                   cross(f.dp_du, n) * (slopes.h_v * handedness));
}

Vec3 perturbed_normal(const NormalMapping& mapping, Vec3 n, const TangentFrame& frame, Vec4 tangent,
                      Rgb texel, BumpSlopes slopes) {
  if (!frame.valid) return n;
  if (mapping.normal_map)
    n = mapped_normal(n, mapping.vertex_tangents ? tangent : triangle_tangent(frame, n), texel);
  if (mapping.bump) n = bump_normal(n, frame, slopes);
  return n;
}

namespace {

// The operations of Vec3's functions on lanes' components, in their order.
struct V3 {
  float x, y, z;
};
ILLUM_INLINE inline float dot3(V3 a, V3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
ILLUM_INLINE inline V3 cross3(V3 a, V3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
ILLUM_INLINE inline V3 scaled(V3 a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
ILLUM_INLINE inline V3 plus(V3 a, V3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
// normalize(): len2 = (x x + y y) + z z, then v * (1 / sqrt(len2)), or 0.
ILLUM_INLINE inline V3 unit(V3 a) {
  const float len2 = dot3(a, a);
  const float s = 1.0f / std::sqrt(len2);
  return {len2 > 0 ? a.x * s : 0.0f, len2 > 0 ? a.y * s : 0.0f, len2 > 0 ? a.z * s : 0.0f};
}
ILLUM_INLINE inline V3 negated_if(bool flip, V3 a) {
  return {flip ? -a.x : a.x, flip ? -a.y : a.y, flip ? -a.z : a.z};
}

// The fragments' inputs, one lane a fragment: the frame of each one's
// triangle copied out of the triangles' lanes, so that the loop below reads
// only consecutive floats.
struct FragmentLanes {
  float n[3][kBatchSize];        // the normal as given (the lit side's)
  float tangent[4][kBatchSize];  // the vertex tangents interpolated
  float texel[3][kBatchSize];
  float h_u[kBatchSize], h_v[kBatchSize];
  float dp_du[3][kBatchSize], dp_dv[3][kBatchSize];
};

#if defined(__SSE2__)
static_assert(sizeof(Vec3) == 12);
static_assert(offsetof(ExtraVaryings, world_tangent) + 16 <= sizeof(ExtraVaryings));

// _mm_shuffle_ps's immediate for lanes (a, b) of the first operand and
// (c, d) of the second.
constexpr int lanes(int a, int b, int c, int d) {
  return _MM_SHUFFLE(d, c, b, a);
}
#endif

// Vec3s into lanes: four of them (x0 y0 z0 x1 | y1 z1 x2 y2 | z2 x3 y3 z3)
// in three loads and seven shuffles (SSE2), where the compiler's loop took
// a load and a store a float.
ILLUM_INLINE inline void gather_vec3s(const Vec3* in, int count, float (&out)[3][kBatchSize]) {
  int i = 0;
#if defined(__SSE2__)
  for (; i + 4 <= count; i += 4) {
    const float* from = &in[i].x;
    const __m128 a = _mm_loadu_ps(from), b = _mm_loadu_ps(from + 4), c = _mm_loadu_ps(from + 8);
    const __m128 x23 = _mm_shuffle_ps(b, c, lanes(2, 2, 1, 1));  // x2 x2 x3 x3
    const __m128 y01 = _mm_shuffle_ps(a, b, lanes(1, 1, 0, 0));  // y0 y0 y1 y1
    const __m128 y23 = _mm_shuffle_ps(b, c, lanes(3, 3, 2, 2));  // y2 y2 y3 y3
    const __m128 z01 = _mm_shuffle_ps(a, b, lanes(2, 2, 1, 1));  // z0 z0 z1 z1
    _mm_storeu_ps(&out[0][i], _mm_shuffle_ps(a, x23, lanes(0, 3, 0, 2)));
    _mm_storeu_ps(&out[1][i], _mm_shuffle_ps(y01, y23, lanes(0, 2, 0, 2)));
    _mm_storeu_ps(&out[2][i], _mm_shuffle_ps(z01, c, lanes(0, 2, 0, 3)));
  }
#endif
  for (; i < count; ++i) {
    out[0][i] = in[i].x;
    out[1][i] = in[i].y;
    out[2][i] = in[i].z;
  }
}

// (t0 w0 + t1 w1) + t2 w2, as BatchCorners::at adds Vec4s.
ILLUM_INLINE inline void gather_tangents(const ExtraVaryings* const (&corners)[3][kBatchSize],
                                         const WeightLanes& w, int count, FragmentLanes& out) {
  float t[3][4][kBatchSize];
  int i = 0;
#if defined(__SSE2__)
  // Four fragments' rows transposed (SSE2), as gather_varyings does.
  for (; i + 4 <= count; i += 4)
    for (int k = 0; k < 3; ++k) {
      const ExtraVaryings* const* c = &corners[k][i];
      __m128 a0 = _mm_loadu_ps(&c[0]->world_tangent.x), a1 = _mm_loadu_ps(&c[1]->world_tangent.x);
      __m128 a2 = _mm_loadu_ps(&c[2]->world_tangent.x), a3 = _mm_loadu_ps(&c[3]->world_tangent.x);
      _MM_TRANSPOSE4_PS(a0, a1, a2, a3);
      _mm_storeu_ps(&t[k][0][i], a0);
      _mm_storeu_ps(&t[k][1][i], a1);
      _mm_storeu_ps(&t[k][2][i], a2);
      _mm_storeu_ps(&t[k][3][i], a3);
    }
#endif
  for (; i < count; ++i)
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 4; ++d) t[k][d][i] = corners[k][i]->world_tangent[d];
  for (int d = 0; d < 4; ++d)
    for (int j = 0; j < count; ++j)
      out.tangent[d][j] = t[0][d][j] * w.b[0][j] + t[1][d][j] * w.b[1][j] + t[2][d][j] * w.b[2][j];
}

ILLUM_INLINE inline void gather_fragments(const NormalMapping& mapping, const FrameLanes& frames,
                                          const NormalInputs& in, const VectorLanes& normal,
                                          FragmentLanes& out) {
  const int count = in.count;
  std::copy_n(normal.x, count, out.n[0]);
  std::copy_n(normal.y, count, out.n[1]);
  std::copy_n(normal.z, count, out.n[2]);
  if (mapping.normal_map) {
    gather_vec3s(in.texel, count, out.texel);
    if (mapping.vertex_tangents) gather_tangents(*in.tangent_corners, *in.weights, count, out);
  }
  if (mapping.bump)
    for (int i = 0; i < count; ++i) {
      out.h_u[i] = in.slopes[i].h_u;
      out.h_v[i] = in.slopes[i].h_v;
    }
  if (mapping.reads_derivatives())
    for (int d = 0; d < 3; ++d)
      for (int i = 0; i < count; ++i) {
        out.dp_du[d][i] = frames.dp_du[d][in.face[i]];
        out.dp_dv[d][i] = frames.dp_dv[d][in.face[i]];
      }
}

// mapped_normal, with triangle_tangent's tangent without vertex tangents.
template <bool kVertexTangents>
ILLUM_INLINE inline V3 mapped_lane(const FragmentLanes& f, int i, V3 n) {
  V3 tangent;
  float handedness;
  if constexpr (kVertexTangents) {
    tangent = {f.tangent[0][i], f.tangent[1][i], f.tangent[2][i]};
    handedness = f.tangent[3][i];
  } else {
    tangent = {f.dp_du[0][i], f.dp_du[1][i], f.dp_du[2][i]};
    const V3 dp_dv{f.dp_dv[0][i], f.dp_dv[1][i], f.dp_dv[2][i]};
    handedness = dot3(cross3(n, tangent), dp_dv) < 0 ? -1.0f : 1.0f;
  }
  const float along = dot3(n, tangent);
  const V3 t_axis =
      unit({tangent.x - n.x * along, tangent.y - n.y * along, tangent.z - n.z * along});
  const V3 b_axis = scaled(cross3(n, t_axis), handedness);
  const V3 t{f.texel[0][i] * 2.0f - 1.0f, f.texel[1][i] * 2.0f - 1.0f, f.texel[2][i] * 2.0f - 1.0f};
  return unit(plus(plus(scaled(t_axis, t.x), scaled(b_axis, t.y)), scaled(n, t.z)));
}

// bump_normal.
ILLUM_INLINE inline V3 bumped_lane(const FragmentLanes& f, int i, V3 n) {
  const V3 dp_du{f.dp_du[0][i], f.dp_du[1][i], f.dp_du[2][i]};
  const V3 dp_dv{f.dp_dv[0][i], f.dp_dv[1][i], f.dp_dv[2][i]};
  const V3 uv_normal = cross3(dp_du, dp_dv);
  const float handedness = dot3(uv_normal, n) < 0 ? -1.0f : 1.0f;
  const V3 base = scaled(n, std::sqrt(dot3(uv_normal, uv_normal)));
  return unit(plus(plus(base, scaled(cross3(n, dp_dv), f.h_u[i] * handedness)),
                   scaled(cross3(dp_du, n), f.h_v[i] * handedness)));
}

// The fragments' flags are read where they are (32 bits, as the floats),
// the frame's validity through the fragment's triangle (a gather).
template <bool kNormalMap, bool kVertexTangents, bool kBump, bool kSomeInvalid>
ILLUM_INLINE inline void perturb(const FrameLanes& frames, const NormalInputs& in,
                                 FragmentLanes& f) {
  const int count = in.count;
  for (int i = 0; i < count; ++i) {
    const V3 given{f.n[0][i], f.n[1][i], f.n[2][i]};
    const bool back = in.back_facing[i] != 0;
    // Bump and normal maps act on the front side's normal, then the side
    // being lit is chosen again.
    V3 n = negated_if(back, given);
    if constexpr (kNormalMap) n = mapped_lane<kVertexTangents>(f, i, n);
    if constexpr (kBump) n = bumped_lane(f, i, n);
    n = negated_if(back, n);
    if constexpr (kSomeInvalid) {
      const bool valid = frames.valid[in.face[i]] != 0;
      n = {valid ? n.x : given.x, valid ? n.y : given.y, valid ? n.z : given.z};
    }
    f.n[0][i] = n.x;
    f.n[1][i] = n.y;
    f.n[2][i] = n.z;
  }
}

// Where every triangle's frame is valid (nearly every batch), without the
// gather of each fragment's validity and the selects.
template <bool kNormalMap, bool kVertexTangents, bool kBump>
ILLUM_INLINE inline void perturb(const FrameLanes& frames, const NormalInputs& in,
                                 FragmentLanes& f) {
  if (frames.all_valid)
    perturb<kNormalMap, kVertexTangents, kBump, false>(frames, in, f);
  else
    perturb<kNormalMap, kVertexTangents, kBump, true>(frames, in, f);
}

// tangent_frame's operations, one lane a triangle.
template <bool kDerivatives>
ILLUM_INLINE inline void frames_of(const FaceLanes& __restrict faces, int count,
                                   FrameLanes& __restrict out) {
  int32_t all_valid = 1;
  for (int t = 0; t < count; ++t) {
    const float du1 = faces.uv[1][0][t] - faces.uv[0][0][t];
    const float dv1 = faces.uv[1][1][t] - faces.uv[0][1][t];
    const float du2 = faces.uv[2][0][t] - faces.uv[0][0][t];
    const float dv2 = faces.uv[2][1][t] - faces.uv[0][1][t];
    const float det = du1 * dv2 - du2 * dv1;
    // Where degenerate, the frame is left as it comes out (not zero, as
    // tangent_frame's): no fragment on the triangle reads it. Without the
    // selects the loop has no branch, and vectorizes.
    out.valid[t] = int32_t(!(std::abs(det) < 1e-20f));
    all_valid &= out.valid[t];
    if constexpr (!kDerivatives) continue;
    const float r = 1 / det;
    for (int d = 0; d < 3; ++d) {
      const float e1 = faces.p[1][d][t] - faces.p[0][d][t];
      const float e2 = faces.p[2][d][t] - faces.p[0][d][t];
      out.dp_du[d][t] = (e1 * dv2 - e2 * dv1) * r;
      out.dp_dv[d][t] = (e2 * du1 - e1 * du2) * r;
    }
  }
  out.all_valid = all_valid != 0;
}

}  // namespace

ILLUM_LANES void tangent_frame_lanes(const FaceLanes& faces, bool derivatives, FrameLanes& out) {
  if (derivatives)
    frames_of<true>(faces, faces.count, out);
  else
    frames_of<false>(faces, faces.count, out);
}

ILLUM_LANES void perturb_normal_lanes(const NormalMapping& mapping, const FrameLanes& frames,
                                      const NormalInputs& in, VectorLanes& normal) {
  FragmentLanes f;
  gather_fragments(mapping, frames, in, normal, f);
  if (mapping.normal_map && mapping.vertex_tangents && mapping.bump)
    perturb<true, true, true>(frames, in, f);
  else if (mapping.normal_map && mapping.vertex_tangents)
    perturb<true, true, false>(frames, in, f);
  else if (mapping.normal_map && mapping.bump)
    perturb<true, false, true>(frames, in, f);
  else if (mapping.normal_map)
    perturb<true, false, false>(frames, in, f);
  else if (mapping.bump)
    perturb<false, false, true>(frames, in, f);
  std::copy_n(f.n[0], in.count, normal.x);
  std::copy_n(f.n[1], in.count, normal.y);
  std::copy_n(f.n[2], in.count, normal.z);
}

}  // namespace illum
