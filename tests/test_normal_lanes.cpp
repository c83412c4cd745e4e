// Bump and normal mapping in lanes (src/shade/normal_lanes.h) against the
// scalar functions they stand for, bit for bit: the images must not change
// by a byte (docs/performance.md, step 48).
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <random>
#include <vector>

#include "shade/normal_lanes.h"

using namespace illum;

namespace {

bool same(float a, float b) {
  return std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
}

// Random triangles, a few of them with degenerate texture coordinates: all
// three alike (det 0), collinear, a det below the threshold (1e-22) and
// one just above it.
struct Faces {
  std::vector<std::array<Vec3, 3>> p;
  std::vector<std::array<Vec2, 3>> uv;
};

Faces random_faces(std::mt19937& rng, int count, bool degenerate = true) {
  std::uniform_real_distribution<float> value(-10.0f, 10.0f), unit(0.0f, 1.0f);
  Faces f;
  for (int t = 0; t < count; ++t) {
    f.p.push_back({Vec3{value(rng), value(rng), value(rng)},
                   Vec3{value(rng), value(rng), value(rng)},
                   Vec3{value(rng), value(rng), value(rng)}});
    f.uv.push_back(
        {Vec2{unit(rng), unit(rng)}, Vec2{unit(rng), unit(rng)}, Vec2{unit(rng), unit(rng)}});
  }
  if (!degenerate) return f;
  f.uv[1] = {Vec2{0.5f, 0.5f}, Vec2{0.5f, 0.5f}, Vec2{0.5f, 0.5f}};
  f.uv[2] = {Vec2{0.0f, 0.0f}, Vec2{0.25f, 0.5f}, Vec2{0.5f, 1.0f}};
  f.uv[3] = {Vec2{0.0f, 0.0f}, Vec2{1e-11f, 0.0f}, Vec2{0.0f, 1e-11f}};
  f.uv[4] = {Vec2{0.0f, 0.0f}, Vec2{2e-10f, 0.0f}, Vec2{0.0f, 2e-10f}};
  return f;
}

FaceLanes face_lanes(const Faces& f) {
  FaceLanes lanes;
  lanes.count = int(f.p.size());
  for (int t = 0; t < lanes.count; ++t)
    for (int k = 0; k < 3; ++k) {
      for (int d = 0; d < 3; ++d) lanes.p[k][d][t] = f.p[std::size_t(t)][std::size_t(k)][d];
      lanes.uv[k][0][t] = f.uv[std::size_t(t)][std::size_t(k)].x;
      lanes.uv[k][1][t] = f.uv[std::size_t(t)][std::size_t(k)].y;
    }
  return lanes;
}

TangentFrame scalar_frame(const Faces& f, int t) {
  const auto& p = f.p[std::size_t(t)];
  const auto& uv = f.uv[std::size_t(t)];
  return tangent_frame({p[0], p[1], p[2]}, {uv[0], uv[1], uv[2]});
}

}  // namespace

TEST(NormalLanes, FramesAreTheScalarFramesBitForBit) {
  std::mt19937 rng(48);
  const Faces faces = random_faces(rng, kBatchSize);
  FrameLanes frames, validity;
  tangent_frame_lanes(face_lanes(faces), true, frames);
  tangent_frame_lanes(face_lanes(faces), false, validity);
  int invalid = 0;
  for (int t = 0; t < kBatchSize; ++t) {
    const TangentFrame f = scalar_frame(faces, t);
    ASSERT_EQ(frames.valid[t] != 0, f.valid) << t;
    ASSERT_EQ(validity.valid[t] != 0, f.valid) << t;
    invalid += !f.valid;
    if (!f.valid) continue;  // the lanes' frame is then undefined
    for (int d = 0; d < 3; ++d) {
      EXPECT_TRUE(same(frames.dp_du[d][t], f.dp_du[d])) << t << " " << d;
      EXPECT_TRUE(same(frames.dp_dv[d][t], f.dp_dv[d])) << t << " " << d;
    }
  }
  // Alike, collinear and 1e-22; not 4e-20.
  EXPECT_EQ(invalid, 3);
  EXPECT_FALSE(frames.all_valid);
  EXPECT_FALSE(validity.all_valid);
  // Without the degenerate ones.
  FaceLanes valid_only = face_lanes(faces);
  valid_only.count = 1;
  tangent_frame_lanes(valid_only, true, frames);
  EXPECT_TRUE(frames.all_valid);
}

namespace {

// One batch's fragments, as perturb_normals gathers them.
struct Batch {
  int count = 0;
  int face[kBatchSize];
  int32_t back[kBatchSize];
  const ExtraVaryings* corners[3][kBatchSize];
  WeightLanes w;
  Vec3 given[kBatchSize];
  Rgb texel[kBatchSize];
  BumpSlopes slopes[kBatchSize];
};

// Runs of one to three fragments a triangle, as rasterized, the first
// eight on triangles 0 to 7 (the degenerate ones); fragment 0's normal
// zero, and fragment 5's tangent along its normal, fragment 6's zero.
Batch random_batch(std::mt19937& rng, int count, std::vector<ExtraVaryings>& vertices) {
  std::uniform_real_distribution<float> value(-1.0f, 1.0f), unit(0.0f, 1.0f);
  Batch b;
  b.count = count;
  for (int i = 0, t = 0; i < count; ++i) {
    if (i > 0 && unit(rng) < 0.5f) t = (t + 1) % kBatchSize;
    b.face[i] = i < 8 ? i : t;
    b.back[i] = unit(rng) < 0.4f ? 1 : 0;
    for (int k = 0; k < 3; ++k) {
      b.corners[k][i] = &vertices[std::size_t(3 * i + k)];
      b.w.b[k][i] = unit(rng);
    }
    b.given[i] = normalize(Vec3{value(rng), value(rng), value(rng)});
    b.texel[i] = {unit(rng), unit(rng), unit(rng)};
    b.slopes[i] = {4 * value(rng), 4 * value(rng)};
  }
  b.given[0] = {};
  if (count > 6) {
    b.given[5] = {0, 0, 1};
    for (int k = 0; k < 3; ++k) vertices[std::size_t(15 + k)].world_tangent = {0, 0, 2, 1};
    for (int k = 0; k < 3; ++k) vertices[std::size_t(18 + k)].world_tangent = {};
  }
  return b;
}

// The lanes against perturbed_normal on the front side, turned back;
// returns how many normals the maps changed.
int check_batch(const NormalMapping& mapping, const Faces& faces, const FrameLanes& frames,
                const Batch& b) {
  VectorLanes normal = VectorLanes::of(b.given, b.count);
  NormalInputs in;
  in.count = b.count;
  in.face = b.face;
  in.back_facing = b.back;
  in.tangent_corners = &b.corners;
  in.weights = &b.w;
  in.texel = b.texel;
  in.slopes = b.slopes;
  perturb_normal_lanes(mapping, frames, in, normal);
  int changed = 0;
  for (int i = 0; i < b.count; ++i) {
    const Vec4 tangent = b.corners[0][i]->world_tangent * b.w.b[0][i] +
                         b.corners[1][i]->world_tangent * b.w.b[1][i] +
                         b.corners[2][i]->world_tangent * b.w.b[2][i];
    const Vec3 front = b.back[i] ? -b.given[i] : b.given[i];
    const Vec3 n = perturbed_normal(mapping, front, scalar_frame(faces, b.face[i]), tangent,
                                    b.texel[i], b.slopes[i]);
    const Vec3 expected = b.back[i] ? -n : n;
    for (int d = 0; d < 3; ++d)
      EXPECT_TRUE(same(normal[i][d], expected[d]))
          << mapping.normal_map << mapping.vertex_tangents << mapping.bump << " " << b.count << " "
          << i << " " << d << ": " << normal[i][d] << " != " << expected[d];
    changed += !(normal[i] == b.given[i]);
  }
  return changed;
}

}  // namespace

// Every combination of maps, front and back faces, batches of 64 and tails,
// a zero normal and a tangent along the normal (Gram-Schmidt's zero
// vector); batches with degenerate triangles and without (the lanes' loop
// without the selects).
TEST(NormalLanes, PerturbedNormalsAreTheScalarOnesBitForBit) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> value(-1.0f, 1.0f), unit(0.0f, 1.0f);
  const NormalMapping mappings[] = {
      {true, true, false}, {true, false, false}, {false, false, true},
      {true, true, true},  {true, false, true},
  };
  int changed = 0, compared = 0;
  for (bool degenerate : {true, false}) {
    const Faces faces = random_faces(rng, kBatchSize, degenerate);
    FrameLanes frames;
    tangent_frame_lanes(face_lanes(faces), true, frames);
    ASSERT_EQ(frames.all_valid, !degenerate);
    std::vector<ExtraVaryings> vertices(3 * kBatchSize);
    for (ExtraVaryings& v : vertices)
      v.world_tangent = {value(rng), value(rng), value(rng), unit(rng) < 0.5f ? -1.0f : 1.0f};
    for (const NormalMapping& mapping : mappings)
      for (int count : {kBatchSize, 13, 3, 1}) {
        changed += check_batch(mapping, faces, frames, random_batch(rng, count, vertices));
        compared += count;
      }
  }
  // The maps turned most normals: the comparison is not of inputs passed through.
  EXPECT_GT(changed, compared * 3 / 4);
}
