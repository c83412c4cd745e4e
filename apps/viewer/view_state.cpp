#include "viewer/view_state.h"

#include <cmath>
#include <cstdio>

#include "brdf/brdf_registry.h"

namespace illum::viewer {

namespace {

constexpr float kPitchLimit = 1.55f;       // just short of straight up or down
constexpr float kRadiansPerPixel = 0.01f;  // orbiting
constexpr float kLightStep = 10 * kPi / 180;

Vec3 rotate_about_y(Vec3 v, float a) {
  return {v.x * std::cos(a) + v.z * std::sin(a), v.y, -v.x * std::sin(a) + v.z * std::cos(a)};
}

// Tilts v toward or away from +y by a, keeping its azimuth.
Vec3 tilt(Vec3 v, float a) {
  float r = std::hypot(v.x, v.z), len = length(v);
  if (len == 0) return v;
  float elevation = std::clamp(std::atan2(v.y, r) + a, -kPitchLimit, kPitchLimit);
  float azimuth = std::atan2(v.x, v.z);
  return Vec3{std::sin(azimuth) * std::cos(elevation), std::sin(elevation),
              std::cos(azimuth) * std::cos(elevation)} *
         len;
}

template <std::size_t... I>
const char* model_name(int index, std::index_sequence<I...>) {
  const char* names[] = {std::variant_alternative_t<I, Brdf>::kModel.data()...};
  return names[index];
}

const char* model_name(int index) {
  return model_name(index, std::make_index_sequence<std::variant_size_v<Brdf>>());
}

const char* shading_name(ShadingModel s) {
  return s == ShadingModel::flat ? "flat" : s == ShadingModel::gouraud ? "Gouraud" : "Phong";
}

}  // namespace

OrbitCamera OrbitCamera::from(const Camera& c) {
  OrbitCamera o;
  o.target = c.target;
  Vec3 offset = c.position - c.target;
  o.distance = std::max(length(offset), 1e-3f);
  o.yaw = std::atan2(offset.x, offset.z);
  // A model framed from straight above (`--elevation 90`) starts just short
  // of it, as orbiting stops, since the orbit keeps +y up.
  o.pitch = std::clamp(std::asin(std::clamp(offset.y / o.distance, -1.0f, 1.0f)), -kPitchLimit,
                       kPitchLimit);
  o.fov_y = c.fov_y;
  o.near = c.near;
  o.far = c.far;
  return o;
}

Camera OrbitCamera::camera() const {
  Camera c;
  c.target = target;
  c.position = target + Vec3{std::sin(yaw) * std::cos(pitch), std::sin(pitch),
                             std::cos(yaw) * std::cos(pitch)} *
                            distance;
  c.up = {0, 1, 0};
  c.fov_y = fov_y;
  // The near and far planes keep their ratio to the distance as it zooms.
  c.near = near;
  c.far = std::max(far, distance * 4);
  return c;
}

void OrbitCamera::orbit(float dx, float dy) {
  yaw -= dx * kRadiansPerPixel;
  pitch = std::clamp(pitch + dy * kRadiansPerPixel, -kPitchLimit, kPitchLimit);
}

void OrbitCamera::pan(float dx, float dy, int viewport_height) {
  Camera c = camera();
  Vec3 forward = normalize(c.target - c.position);
  Vec3 right = normalize(cross(forward, c.up));
  Vec3 up = cross(right, forward);
  // One pixel moves the target by the width of a pixel at its distance.
  float per_pixel = 2 * distance * std::tan(radians(fov_y) / 2) / float(viewport_height);
  target += (right * -dx + up * dy) * per_pixel;
}

void OrbitCamera::zoom(float steps) {
  distance = std::max(distance * std::pow(0.9f, steps), near * 2);
}

ViewState initial_state(const Scene& scene, int width, int height) {
  ViewState s;
  Camera camera = resolve_camera(scene, width, height);
  s.camera = s.home = OrbitCamera::from(camera);
  s.shading = scene.shading;
  s.lights = resolve_lights(scene, camera);
  return s;
}

bool press(ViewState& s, int key) {
  auto move_light = [&](float yaw, float pitch) {
    if (s.lights.empty()) return false;
    // The light orbits the camera's target, as the camera does.
    const Vec3 centre = s.camera.target;
    s.lights[std::size_t(s.selected_light)].move(
        [&](Vec3 p) { return centre + tilt(rotate_about_y(p - centre, yaw), pitch); },
        [&](Vec3 d) { return normalize(tilt(rotate_about_y(d, yaw), pitch)); });
    return true;
  };
  switch (key) {
    case '1':
      s.shading = ShadingModel::flat;
      return true;
    case '2':
      s.shading = ShadingModel::gouraud;
      return true;
    case '3':
      s.shading = ShadingModel::phong;
      return true;
    case 'm':
      s.model = s.model + 1 >= int(std::variant_size_v<Brdf>) ? -1 : s.model + 1;
      return true;
    case 's':
      s.shadows = !s.shadows;
      return true;
    case 'f':
      s.fog = !s.fog;
      return true;
    case 't':
      s.maps = !s.maps;
      return true;
    case 'h':
      s.help = !s.help;
      return true;
    case 'r':
      s.camera = s.home;
      return true;
    case 'a':
      s.shown = s.shown + 1 >= int(std::size(kViewerAovs)) ? -1 : s.shown + 1;
      return true;
    case 'l':
      if (s.lights.size() < 2) return false;
      s.selected_light = (s.selected_light + 1) % int(s.lights.size());
      return true;
    case kLeft:
      return move_light(-kLightStep, 0);
    case kRight:
      return move_light(kLightStep, 0);
    case kUp:
      return move_light(0, kLightStep);
    case kDown:
      return move_light(0, -kLightStep);
    default:
      return false;
  }
}

std::optional<Aov> shown_aov(const ViewState& s) {
  if (s.shown < 0) return std::nullopt;
  return kViewerAovs[s.shown];
}

Scene view_scene(const Scene& base, const ViewState& s) {
  Scene scene = base;
  scene.camera = s.camera.camera();
  scene.shading = s.shading;
  scene.lights = s.lights;
  if (!s.shadows)
    for (Light& light : *scene.lights) light.shadow.reset();
  if (!s.fog) scene.fog.mode = FogMode::none;
  for (Material& m : scene.materials) {
    if (s.model >= 0) {
      MaterialCoefficients c = std::visit([](const auto& b) { return b.coefficients(); }, m.brdf);
      m.brdf = *make_brdf(model_name(s.model), c);
    }
    if (!s.maps) m.texture = m.bump = m.normal_map = m.specular_map = m.metallic_roughness = {};
  }
  return scene;
}

std::vector<std::string> help_lines() {
  return {"mouse: left drag orbits, right drag pans, wheel zooms",
          "1 2 3   flat / Gouraud / Phong shading",
          "m       next reflection model for every material",
          "s       shadows on / off",
          "f       fog on / off",
          "t       texture, bump and normal maps on / off",
          "l       select the next light; arrows move it",
          "a       show the next term: ambient, diffuse, specular, ..., the image",
          "r       reset the camera",
          "h       this help;  q or Esc quits"};
}

std::string status_line(const ViewState& s, double frame_ms, std::size_t triangles) {
  char buf[256];
  const std::string shown = s.shown < 0 ? "" : "  showing " + std::string(aov_name(*shown_aov(s)));
  std::snprintf(buf, sizeof buf, "%.1f ms  %zu triangles  %s  %s  light %d/%zu%s%s%s%s", frame_ms,
                triangles, shading_name(s.shading),
                s.model < 0 ? "own models" : model_name(s.model), s.selected_light + 1,
                s.lights.size(), s.shadows ? "" : "  no shadows", s.fog ? "" : "  no fog",
                s.maps ? "" : "  no maps", shown.c_str());
  return buf;
}

}  // namespace illum::viewer
