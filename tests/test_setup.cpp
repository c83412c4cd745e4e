// Setup of 16 triangles at once (src/setup/setup_lanes.h) against setup a
// triangle at a time: the same set-up triangles, byte for byte, in the same
// order and tiles, from views that clip, cull back faces, keep them
// (double-sided) and snap tiny triangles to nothing.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "core/thread_pool.h"
#include "render/frame.h"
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
}  // namespace illum
