// The built-in demo: the lecture's reflection models side by side on a
// ground plane, under each of its light types. It is an ordinary scene file,
// parsed like any other.
#include "illum/scene_loader.h"

namespace illum {

std::string_view demo_scene_json() {
  return R"json({
  "format": "illum/1",
  "image": { "width": 960, "height": 540, "background": [0.02, 0.02, 0.035], "samples": 4 },
  "camera": { "position": [0, 3.2, 9.5], "target": [0, 0.9, 0], "fov_y": 40, "near": 0.5, "far": 60 },
  "shading": "phong",
  "ambient": [0.06, 0.06, 0.07],
  "lights": [
    { "type": "directional", "direction": [-0.5, -1.0, -0.6], "color": [1.0, 0.96, 0.9], "intensity": 0.75,
      "shadow": { "resolution": 2048 } },
    { "type": "point", "position": [4.5, 3.0, 3.5], "color": [0.4, 0.6, 1.0], "intensity": 6,
      "attenuation": [1, 0.0, 0.35], "shadow": { "resolution": 1024 } },
    { "type": "spot", "position": [-1.0, 6.0, 3.0], "direction": [0.15, -1.5, -0.9], "cutoff": 38,
      "exponent": 24, "color": [1.0, 0.75, 0.45], "intensity": 1.6,
      "shadow": { "resolution": 2048 } }
  ],
  "materials": {
    "ground":  { "model": "lambert", "kd": [0.32, 0.32, 0.34] },
    "chalk":   { "model": "lambert", "kd": [0.85, 0.82, 0.75] },
    "plastic": { "model": "phong", "preset": "plastic", "color": [0.8, 0.12, 0.1], "shininess": 60 },
    "gold":    { "model": "blinn-phong", "preset": "metal", "color": [0.9, 0.62, 0.18], "shininess": 120 },
    "glaze":   { "model": "blinn-phong", "kd": [0.1, 0.35, 0.7], "ks": [0.6, 0.6, 0.6], "shininess": 200 },
    "copper":  { "model": "cook-torrance", "base_color": [0.95, 0.64, 0.54], "metallic": 1, "roughness": 0.35 },
    "rubber":  { "model": "cook-torrance", "base_color": [0.15, 0.6, 0.25], "metallic": 0, "roughness": 0.6 }
  },
  "objects": [
    { "primitive": "plane", "size": 40, "subdivisions": 8, "material": "ground" },
    { "primitive": "sphere", "radius": 0.9, "segments": 64, "rings": 32, "material": "chalk",
      "transform": { "translate": [-3.6, 0.9, 0] } },
    { "primitive": "sphere", "radius": 0.9, "segments": 64, "rings": 32, "material": "plastic",
      "transform": { "translate": [-1.2, 0.9, 0.4] } },
    { "primitive": "sphere", "radius": 0.9, "segments": 64, "rings": 32, "material": "gold",
      "transform": { "translate": [1.2, 0.9, 0.4] } },
    { "primitive": "sphere", "radius": 0.9, "segments": 64, "rings": 32, "material": "copper",
      "transform": { "translate": [3.6, 0.9, 0] } },
    { "primitive": "torus", "radius": 0.8, "tube": 0.3, "segments": 96, "rings": 32, "material": "glaze",
      "transform": { "translate": [-2.2, 1.1, -2.8], "rotate": [0, 20, 0] } },
    { "primitive": "cube", "size": 1.3, "material": "rubber",
      "transform": { "translate": [0.6, 0.65, -3.0], "rotate": [0, 35, 0] } },
    { "primitive": "cylinder", "radius": 0.55, "height": 1.8, "segments": 64, "material": "plastic",
      "transform": { "translate": [3.0, 0.9, -3.2] } }
  ]
})json";
}

Scene demo_scene() {
  return parse_scene(demo_scene_json(), "(demo scene)", ".");
}

}  // namespace illum
