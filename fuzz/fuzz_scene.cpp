// The scene parser, then a small render of whatever parses: bad scenes must
// end in one InputError, good ones must render without undefined behaviour.
#include <cstdint>
#include <string_view>

#include "fuzz_support.h"
#include "illum/error.h"
#include "illum/render.h"
#include "illum/scene_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  Scene scene;
  try {
    // Meshes and textures within a budget, as `illum render --max-memory`.
    LoadLimits limits;
    limits.max_memory = std::uint64_t(256) << 20;
    scene = parse_scene(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.json",
                        fuzz::work_dir(), limits);
  } catch (const InputError&) {
    return 0;
  }
  // A thumbnail with small shadow maps, so that each input stays fast.
  scene.image.width = 16;
  scene.image.height = 12;
  scene.image.samples = 1;
  if (scene.lights)
    for (Light& light : *scene.lights)
      if (light.shadow) light.shadow->resolution = 32;
  if (scene.instances.size() > 64 || [&] {
        std::size_t triangles = 0;
        for (const Instance& i : scene.instances) triangles += i.mesh->triangle_count();
        return triangles > 200000;
      }())
    return 0;
  Renderer renderer(1);
  renderer.render(scene, {});
  return 0;
}
