// The plates of the spec's "Additions: environment light": spheres lit by
// nothing but a map of a sky over a checkered ground with a sun, Cook-
// Torrance by roughness and metallic, the Phong family by exponent.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "gallery/panels.h"
#include "gallery/plates.h"

namespace illum::gallery {

namespace {

// The map: a sky from pale at the horizon to blue overhead, a sun of
// radiance 40 (3 degrees across) up and to the left behind the viewer, and a
// ground of grey checks, 512 x 256 texels. Its features are what the
// reflections must show, sharp or blurred.
std::shared_ptr<const EnvironmentMap> sun_and_checks_map() {
  auto map = std::make_shared<EnvironmentMap>();
  map->width = 512;
  map->height = 256;
  const float pi = 3.14159265f;
  const Vec3 sun = normalize(Vec3{-0.5f, 0.55f, 0.65f});
  for (int y = 0; y < map->height; ++y)
    for (int x = 0; x < map->width; ++x) {
      const float phi = 2 * pi * ((float(x) + 0.5f) / 512 - 0.5f);
      const float theta = pi * (0.5f - (float(y) + 0.5f) / 256);
      const Vec3 d{std::cos(theta) * std::sin(phi), std::sin(theta),
                   -std::cos(theta) * std::cos(phi)};
      Rgb c;
      if (d.y >= 0) {
        c = lerp(Rgb{0.85f, 0.9f, 1.0f}, Rgb{0.2f, 0.35f, 0.75f}, std::sqrt(d.y));
        if (dot(d, sun) > std::cos(1.5f * pi / 180)) c = Rgb{40, 37, 32};
      } else {
        const bool odd = (int(std::floor(phi * 6 / pi)) + int(std::floor(theta * 6 / pi))) % 2;
        c = odd ? Rgb{0.5f, 0.45f, 0.4f} : Rgb{0.08f, 0.08f, 0.08f};
      }
      map->radiance.push_back(c);
    }
  return map;
}

// One sphere, no lights, no ambient: the environment alone, seen behind it.
Scene sphere_in(const std::shared_ptr<const EnvironmentMap>& map, const std::string& material) {
  Scene s = scene_from(R"({"image": {"samples": 4},
    "camera": {"position": [0, 0.3, 3.6], "target": [0, 0, 0], "fov_y": 40},
    "ambient": [0, 0, 0], "lights": [], "environment": {"color": [1, 1, 1]},
    "materials": {"m": )" +
                       material +
                       R"(},
    "objects": [{"primitive": "sphere", "material": "m", "segments": 96, "rings": 48}]})");
  s.environment->map = map;
  s.environment->path = "gallery: sun and checks";
  return s;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

Plate cook_torrance_in_an_environment() {
  Plate p{"18_environment_cook_torrance",
          "Cook-Torrance in an environment",
          "No lights: a sky, a sun and a checkered ground reflected. Top, metals: the mirror "
          "shows the checks and the sun; as roughness grows the reflection blurs, its energy "
          "kept. Bottom, the same dielectric: a faint reflection over its diffuse colour.",
          4,
          {}};
  const auto map = sun_and_checks_map();
  for (double metallic : {1.0, 0.0})
    for (double r : {0.05, 0.25, 0.5, 0.85})
      p.panels.push_back(
          rendered(std::string(metallic > 0 ? "metal" : "dielectric") + ", roughness " + number(r),
                   sphere_in(map, R"({"model": "cook-torrance", "base_color": [0.95, 0.75, 0.45],
                "metallic": )" + number(metallic) +
                                      R"(, "roughness": )" + number(r) + "}")));
  return p;
}

Plate phong_family_in_an_environment() {
  Plate p{"19_environment_blinn_phong",
          "Blinn-Phong and Phong in an environment",
          "The same map through the lecture's lobes: k_s times the environment averaged over "
          "cos^p about the mirror direction. Top, Blinn-Phong; bottom, Phong, whose lobe of the "
          "same p is four times narrower: as p grows the reflection sharpens.",
          4,
          {}};
  const auto map = sun_and_checks_map();
  for (const char* model : {"blinn-phong", "phong"})
    for (double shininess : {5.0, 30.0, 200.0, 1000.0})
      p.panels.push_back(
          rendered(std::string(model) + ", p " + number(shininess),
                   sphere_in(map, std::string(R"({"model": ")") + model +
                                      R"(", "kd": [0.15, 0.05, 0.02], "ks": [0.7, 0.7, 0.7],
                "shininess": )" + number(shininess) +
                                      "}")));
  return p;
}

}  // namespace

std::vector<Plate> environment_plates() {
  return {cook_torrance_in_an_environment(), phong_family_in_an_environment()};
}

}  // namespace illum::gallery
