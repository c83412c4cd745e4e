#include <cmath>

#include "illum/scene.h"

namespace illum {

Scene::Bounds Scene::world_bounds() const {
  Bounds b;
  for (const Instance& inst : instances)
    for (Vec3 p : inst.mesh->positions) {
      Vec3 w = inst.world_from_object.point(p);
      b.lo = min(b.lo, w);
      b.hi = max(b.hi, w);
    }
  return b;
}

Camera resolve_camera(const Scene& scene, int width, int height) {
  if (scene.camera) return *scene.camera;
  // Spec, "Default camera": frame the bounding sphere of the world box.
  Camera cam;
  Scene::Bounds b = scene.world_bounds();
  if (b.empty()) return cam;
  Vec3 centre = (b.lo + b.hi) * 0.5f;
  float radius = length(b.hi - b.lo) * 0.5f;
  if (radius <= 0) radius = 1;
  float aspect = float(width) / float(height);
  float half_fov_y = radians(cam.fov_y) * 0.5f;
  float half_fov_x = std::atan(std::tan(half_fov_y) * aspect);
  float d = radius / std::sin(std::min(half_fov_x, half_fov_y));
  cam.target = centre;
  cam.position = centre + Vec3{0, 0, d};
  cam.up = {0, 1, 0};
  cam.near = std::max((d - radius) / 2, d / 1000);
  cam.far = 1.5f * (d + radius);
  return cam;
}

std::vector<Light> resolve_lights(const Scene& scene, const Camera& camera) {
  if (scene.lights) return *scene.lights;
  // Spec, "Default light": from the camera's upper left, behind the camera.
  Vec3 forward = normalize(camera.target - camera.position);
  Vec3 right = normalize(cross(forward, camera.up));
  Vec3 up = cross(right, forward);
  Vec3 s = normalize(-right + up - forward);
  return {Light{DirectionalLight{s, {1, 1, 1}}, std::nullopt}};
}

}  // namespace illum
