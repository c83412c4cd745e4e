// What every stage of one frame reads: the resolved camera, the lights and
// the render target's size. Built once per render; immutable while it runs.
#pragma once

#include <vector>

#include "illum/scene.h"

namespace illum {

struct ShadowMap;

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
  // Rasterization state: the shadow pass draws both sides of every face and
  // offsets depths as glPolygonOffset does.
  bool cull_back_faces = true;
  bool depth_only = false;     // a shadow pass: positions only, no varyings
  float depth_bias = 0;        // added to every depth
  float depth_slope_bias = 0;  // times the triangle's largest depth slope per sample
  // One entry per light: its shadow map, or nullptr.
  std::vector<const ShadowMap*> shadows;
  // The lights split by whether they cast shadows: Gouraud and flat shading
  // light the first group at once and each shadowed light on its own, to be
  // scaled per pixel by its lit fraction (spec, "Gouraud with shadows").
  std::vector<Light> unshadowed_lights;
  std::vector<Light> shadowed_lights;
  std::vector<const ShadowMap*> shadowed_maps;  // parallel to shadowed_lights
  int sample_width() const { return width * samples_per_side; }
  int sample_height() const { return height * samples_per_side; }
};

Frame make_frame(const Scene& scene, int width, int height, int samples, ShadingModel shading);

}  // namespace illum
