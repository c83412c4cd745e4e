// Setup of 16 triangles at once (src/setup/setup_lanes.h) against setup a
// triangle at a time: the same set-up triangles, byte for byte, in the same
// order and tiles, from views that clip, cull back faces, keep them
// (double-sided) and snap tiny triangles to nothing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "render/frame.h"
#include "setup/screen_lanes.h"
#include "setup/setup_stage.h"
#include "test_support.h"
#include "vertex/vertex_stage.h"

namespace illum {
namespace {

struct SetupCounts {
  std::size_t kept = 0, clipped = 0, back_faces = 0;
};

void expect_same_chunks(const SetupFrame& one, const SetupFrame& sixteen, SetupCounts& counts) {
  ASSERT_EQ(one.chunks.size(), sixteen.chunks.size());
  for (std::size_t c = 0; c < one.chunks.size(); ++c) {
    const SetupChunk &a = one.chunks[c], &b = sixteen.chunks[c];
    ASSERT_EQ(a.triangles.size(), b.triangles.size()) << "chunk " << c;
    for (std::size_t t = 0; t < a.triangles.size(); ++t) {
      ASSERT_EQ(std::memcmp(&a.triangles[t], &b.triangles[t], sizeof(SetupTriangle)), 0)
          << "chunk " << c << ", triangle " << t;
      counts.back_faces += a.triangles[t].back_facing();
    }
    EXPECT_EQ(a.tile_start, b.tile_start);
    EXPECT_EQ(a.tile_triangles, b.tile_triangles);
    ASSERT_EQ(a.clipped_vertices.size(), b.clipped_vertices.size());
    counts.kept += a.triangles.size();
    counts.clipped += a.clipped_vertices.size();
  }
}

TEST(Setup, SixteenTrianglesAtATimeSetUpWhatOneAtATimeSetsUp) {
  if (best_raster_lanes() == RasterLanes::baseline)
    GTEST_SKIP() << "this processor sets triangles up one at a time only";
  ThreadPool pool(2);
  const Scene scene = test::scene_from(R"({"image": {"width": 64, "height": 48},
    "camera": {"position": [0, 0, 3], "target": [0, 0, 0]},
    "lights": [{"type": "point", "position": [2, 3, 4]}],
    "materials": {"m": {"kd": [0.8, 0.5, 0.3]}},
    "objects": [{"primitive": "torus", "radius": 1, "tube": 0.4, "segments": 150, "rings": 70,
                 "material": "m", "transform": {"rotate": [30, 10, 0]}}]})");
  // From outside; close enough that the near plane cuts the tube; inside
  // the tube; and far away, where most triangles snap to nothing.
  const Vec3 eyes[] = {{0.5f, 1.2f, 3.2f}, {0.2f, 0.3f, 1.45f}, {1.0f, 0.0f, 0.0f}, {0, 0, 60}};
  SetupCounts counts;
  for (const Vec3& eye : eyes)
    for (const Viewport size : {Viewport{640, 480}, Viewport{37, 23}})
      for (bool cull_back_faces : {true, false}) {
        SCOPED_TRACE(testing::Message()
                     << "eye " << eye.x << " " << eye.y << " " << eye.z << ", " << size.width << "x"
                     << size.height << (cull_back_faces ? "" : ", double-sided"));
        RasterPass pass;
        pass.width = size.width;
        pass.height = size.height;
        pass.cull_back_faces = cull_back_faces;
        pass.clip_from_world = perspective(45, float(size.width) / float(size.height), 0.1f, 100) *
                               look_at(eye, {0, 0, 0}, {0, 1, 0});
        std::vector<Draw> draws;
        process_vertices(scene, pass.clip_from_world, nullptr, nullptr, pool, draws);
        SetupFrame one, sixteen;
        setup_frame(draws, pass, pool, one, RasterLanes::baseline);
        setup_frame(draws, pass, pool, sixteen, RasterLanes::avx512);
        expect_same_chunks(one, sixteen, counts);
      }
  EXPECT_GT(counts.kept, 50000u);
  EXPECT_GT(counts.clipped, 100u);
  EXPECT_GT(counts.back_faces, 10000u);
}

}  // namespace

// The viewport pass in lanes (setup/screen_lanes.h) against outcode() and
// to_screen() one vertex at a time, bit for bit: points inside the guard
// band, beyond each of its planes and the near and far planes, behind the
// eye, at w = 0 (NaN after the division), and samples exactly half-way
// between two snapped positions (ties go to even).
TEST(Setup, ScreenVertexLanesAreOutcodeAndToScreenBitForBit) {
  const Viewport viewport{1920, 1080};
  const ClipPlanes planes{float(2 * kMaxScreenCoordinate / 1920 - 1)};
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> near_one(-1.5f, 1.5f), far_out(-3000.0f, 3000.0f),
      w(-0.5f, 4.0f);
  std::vector<Vec4> clip;
  for (int i = 0; i < 300; ++i) {
    const float cw = w(rng);
    const bool outside = i % 5 == 0;
    clip.push_back({(outside ? far_out(rng) : near_one(rng)) * cw, near_one(rng) * cw,
                    near_one(rng) * cw, cw});
  }
  clip.push_back({0, 0, 0, 0});
  // x = -1 + 2 k / (1920 * 256 * 2): the sample grid's half steps, exact in float.
  for (int k = 1; k < 40; k += 2) clip.push_back({-1 + float(k) / (1920 * 256), 0.25f, 0.5f, 1});
  std::vector<uint8_t> codes(clip.size());
  std::vector<ScreenVertex> screen(clip.size());
  screen_vertex_lanes(clip.data(), clip.size(), planes, viewport, codes.data(), screen.data());
  int wrong = 0, inside = 0;
  for (std::size_t i = 0; i < clip.size(); ++i) {
    const unsigned code = outcode(clip[i], planes);
    wrong += codes[i] != code;
    if (code != 0) continue;
    ++inside;
    const ScreenVertex v = to_screen(clip[i], viewport);
    wrong += v.x != screen[i].x || v.y != screen[i].y ||
             std::memcmp(&v.z, &screen[i].z, sizeof v.z) != 0 ||
             std::memcmp(&v.inv_w, &screen[i].inv_w, sizeof v.inv_w) != 0;
  }
  EXPECT_EQ(wrong, 0);
  EXPECT_GT(inside, 150);  // about half the points are inside, each compared
  EXPECT_LT(inside, int(clip.size()) - 50);
}

// snap_to_grid is std::llrint (ties to even) within the guard band's
// range, half-integers and negative values included, and 0 for NaN.
TEST(Setup, SnapToGridRoundsAsLlrint) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> value(-double(1 << 28), double(1 << 28));
  std::vector<double> values = {0.0, -0.0, 0.5, 1.5, 2.5, -0.5, -1.5, -2.5, 0.49999999999999994};
  for (int i = 0; i < 2000; ++i) {
    const double v = value(rng);
    values.push_back(v);
    values.push_back(std::floor(v) + 0.5);
  }
  int wrong = 0;
  for (double v : values) wrong += snap_to_grid(v) != int32_t(std::llrint(v));
  EXPECT_EQ(wrong, 0);
  EXPECT_EQ(snap_to_grid(std::nan("")), 0);
}

}  // namespace illum
