// What `illum view` shows, apart from the window: an orbiting camera and the
// switches its keys flip, applied to the loaded scene for each frame. No SDL
// here, so that tests can drive it.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "illum/aov.h"
#include "illum/scene.h"

namespace illum::viewer {

// A camera on a sphere around `target` (yaw about +y, pitch above the
// horizon), as three.js's OrbitControls.
struct OrbitCamera {
  Vec3 target;
  float distance = 5, yaw = 0, pitch = 0;  // radians
  float fov_y = 45, near = 0.1f, far = 100;

  static OrbitCamera from(const Camera& camera);
  Camera camera() const;
  void orbit(float dx, float dy);  // pixels of mouse motion
  void pan(float dx, float dy, int viewport_height);
  void zoom(float steps);  // wheel steps, positive toward the target
};

struct ViewState {
  OrbitCamera camera, home;  // home: where `r` returns
  ShadingModel shading = ShadingModel::phong;
  int model = -1;  // -1: each material's own; else an index into Brdf's alternatives
  bool shadows = true, fog = true, maps = true, help = false;
  std::vector<Light> lights;
  int selected_light = 0;
  int shown = -1;  // what the window shows: -1 the image, else kViewerAovs[shown]
};

// What `a` cycles through after the image: the equation's terms one by
// one, then what the surface is.
inline constexpr Aov kViewerAovs[] = {Aov::ambient,     Aov::diffuse, Aov::specular, Aov::emission,
                                      Aov::environment, Aov::albedo,  Aov::normal,   Aov::depth};

// The AOV the window shows, if not the image.
std::optional<Aov> shown_aov(const ViewState& state);

ViewState initial_state(const Scene& scene, int width, int height);

// The keys the viewer knows, by the character on them; arrows as below.
enum Key : int { kLeft = 1000, kRight, kUp, kDown };

// Applies a key press; returns whether the picture changes.
bool press(ViewState& state, int key);

// The scene to render for `state`: a copy of `base` (meshes and images
// shared) with the camera, shading, models, lights and switches applied.
Scene view_scene(const Scene& base, const ViewState& state);

// The help text, a line each, and the status line.
std::vector<std::string> help_lines();
std::string status_line(const ViewState& state, double frame_ms, std::size_t triangles);

}  // namespace illum::viewer
