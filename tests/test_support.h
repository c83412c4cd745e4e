// Helpers shared by the tests: scenes from JSON text, renders, and a folder
// for the images the tests write (look at them).
#pragma once

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include "illum/error.h"
#include "illum/render.h"
#include "illum/scene_loader.h"

// Skips the test where a folder of models it reads is not on this machine
// (Debian's assimp-testmodels, ../shared/realworld).
#define ILLUM_REQUIRE_FOLDER(folder)                                                      \
  if (!std::filesystem::is_directory(folder)) GTEST_SKIP() << (folder) << " is not here"; \
  static_assert(true)

namespace illum::test {

inline Scene scene_from(const std::string& json) {
  return parse_scene(json, "test.json", ".");
}

// The message of the InputError that parsing `json` throws.
inline std::string error_of(const std::string& json) {
  try {
    scene_from(json);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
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

// A shell command's exit status (-1 when a signal ended it) and what it
// printed; the command redirects its stderr where it wants it read too.
struct CommandResult {
  int status;
  std::string out;
};
inline CommandResult run_command(const std::string& command) {
  FILE* p = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), p)) out.append(buf.data(), n);
  int status = pclose(p);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

// The message of the InputError that `f` throws; empty when it throws none.
inline std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace illum::test
