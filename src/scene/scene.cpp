#include <cmath>
#include <set>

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
  // Spec, "Additions: framing a model": the same d, from azimuth and
  // elevation; (0, 0) is the default camera's +z, bit for bit.
  float az = radians(scene.framing.azimuth), el = radians(scene.framing.elevation);
  Vec3 offset{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)};
  cam.target = centre;
  cam.position = centre + offset * d;
  // +y is up but for a view from (nearly) straight above or below, where
  // gluLookAt has no up: there the image's up is the limit of +y's as the
  // elevation nears 90 degrees, the side away from the camera (three.js's
  // OrbitControls and Blender's top view show the same; docs/spec-notes.md).
  cam.up = std::abs(scene.framing.elevation) < 89
               ? Vec3{0, 1, 0}
               : Vec3{-std::sin(el) * std::sin(az), std::cos(el), -std::sin(el) * std::cos(az)};
  cam.near = std::max((d - radius) / 2, d / 1000);
  cam.far = 1.5f * (d + radius);
  return cam;
}

SceneSize scene_size(const Scene& scene) {
  SceneSize size;
  for (const Instance& inst : scene.instances) size.triangles += inst.mesh->triangle_count();
  std::set<const Texture*> seen;
  for (const Material& m : scene.materials)
    for (const TextureMap* map :
         {&m.texture, &m.bump, &m.normal_map, &m.specular_map, &m.metallic_roughness,
          &m.emission_map, &m.occlusion_map, &m.opacity_map})
      if (map->image && seen.insert(map->image.get()).second)
        size.texture_bytes += map->image->byte_size();
  size.textures = seen.size();
  return size;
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
