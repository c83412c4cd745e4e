// What the stages of one frame read, split as llvmpipe splits its setup
// context from its rasterizer state: a RasterPass says how triangles reach
// a target (projection, size, culling, depth offset), which the shadow
// pass and the main pass each have; a Frame adds what shading the main
// pass needs (camera, lights, fog, shadow maps). Built once per render;
// immutable while it runs.
#pragma once

#include <optional>
#include <vector>

#include "environment/environment_lighting.h"
#include "illum/scene.h"

namespace illum {

struct ShadowMap;

struct RasterPass {
  Mat4 clip_from_world;
  int width = 0, height = 0;  // of the target, in pixels
  int samples_per_side = 1;   // k: samples = k * k per pixel
  // Back faces are culled unless the material is double-sided, in the
  // shadow pass as in the main one (spec, Conventions): a face the camera
  // cannot see from behind does not stop light from behind either.
  bool cull_back_faces = true;
  // A shadow pass: the target keeps depths and their slopes, offset as
  // glPolygonOffset does.
  bool depth_only = false;
  float depth_bias = 0;        // added to every depth
  float depth_slope_bias = 0;  // times the triangle's largest depth slope per sample
  int sample_width() const { return width * samples_per_side; }
  int sample_height() const { return height * samples_per_side; }
};

// The lights split by whether they cast shadows: Gouraud and flat shading
// light the first group at once and each shadowed light on its own, to be
// scaled per pixel by its lit fraction (spec, "Gouraud with shadows").
struct LightGroups {
  std::vector<Light> unshadowed;
  std::vector<Light> shadowed;
  std::vector<const ShadowMap*> maps;  // parallel to `shadowed`
};

// The camera's ray through each sample, for a background that shows the
// environment: corner + (sx + 1/2) step_x + (sy + 1/2) step_y, unnormalized.
struct SampleRays {
  Vec3 corner, step_x, step_y;
  Vec3 through(int sx, int sy) const {
    return corner + step_x * (float(sx) + 0.5f) + step_y * (float(sy) + 0.5f);
  }
};

struct Frame {
  RasterPass raster;  // the main pass's
  Camera camera;
  Vec3 eye;  // camera position in world space
  std::vector<Light> lights;
  Rgb ambient;  // I_a
  Fog fog;
  ShadingModel shading = ShadingModel::phong;
  Rgb background;
  // The environment, where the scene has one, made ready by the renderer.
  std::optional<EnvironmentLight> environment;
  SampleRays rays;
  std::vector<const ShadowMap*> shadows;  // per light: its shadow map, or nullptr
  LightGroups groups;
  // The shading stages keep the AOVs (illum/aov.h) as well as the colour.
  bool keeps_aovs = false;
  Vec3 view_axis;  // unit, the camera's: depth is dot(p - eye, view_axis)
};

Frame make_frame(const Scene& scene, int width, int height, int samples, ShadingModel shading);

}  // namespace illum
