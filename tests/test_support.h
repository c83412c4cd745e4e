// Helpers shared by the tests: scenes from JSON text, renders, and a folder
// for the images the tests write (look at them).
#pragma once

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

inline LinearImage render(const Scene& scene, int threads = 2, RenderOptions options = {}) {
  Renderer renderer(threads);
  return renderer.render(scene, options);
}

}  // namespace illum::test
