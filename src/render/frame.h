// What every stage of one frame reads: the resolved camera, the lights and
// the render target's size. Built once per render; immutable while it runs.
#pragma once

#include <vector>

#include "illum/scene.h"

namespace illum {

struct Frame {
  Camera camera;
  Vec3 eye;  // camera position in world space
  Mat4 clip_from_world;
  std::vector<Light> lights;
  Rgb ambient;  // I_a
  Fog fog;
  ShadingModel shading = ShadingModel::phong;
  Rgb background;
  int width = 0, height = 0;  // of the final image, in pixels
  int samples_per_side = 1;   // k: samples = k * k per pixel
  int sample_width() const { return width * samples_per_side; }
  int sample_height() const { return height * samples_per_side; }
};

Frame make_frame(const Scene& scene, int width, int height, int samples, ShadingModel shading);

}  // namespace illum
