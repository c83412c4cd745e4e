// Helpers shared by the tests: scenes from JSON text, renders, and a folder
// for the images the tests write (look at them).
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "illum/render.h"
#include "illum/scene_loader.h"

namespace illum::test {

inline Scene scene_from(const std::string& json) {
  return parse_scene(json, "test.json", ".");
}

inline std::filesystem::path output_dir() {
  std::filesystem::path dir = ILLUM_TEST_OUTPUT;
  std::filesystem::create_directories(dir);
  return dir;
}

// Each component of a within eps of b's.
inline void expect_near(Vec3 a, Vec3 b, float eps = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, eps);
  EXPECT_NEAR(a.y, b.y, eps);
  EXPECT_NEAR(a.z, b.z, eps);
}

inline LinearImage render(const Scene& scene, int threads = 2, RenderOptions options = {}) {
  Renderer renderer(threads);
  return renderer.render(scene, options);
}

}  // namespace illum::test
