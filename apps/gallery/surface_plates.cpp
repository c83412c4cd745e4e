// The plates of the spec's "Additions: transparency, emission": a cut-out
// leaf (alpha_mode mask) and its shadow, two crossing glass panes
// (alpha_mode blend, composited per sample back to front), glowing
// surfaces (emission).
#include <algorithm>
#include <cmath>
#include <memory>

#include "gallery/panels.h"
#include "gallery/plates.h"
#include "illum/scene_loader.h"
#include "illum/texture.h"

namespace illum::gallery {

namespace {

constexpr float kPi = 3.14159265358979f;

// A leaf on a square map: the blade between two arcs from stem (v = 0.08)
// to tip (v = 0.95), half-width 0.42 sin(pi t)^0.6 (1 - t)^0.35 at t along
// it (pointed at the tip), with a stem below; and its colour, green with lighter veins. Alpha (the
// grey value of `alpha`) is 1 inside the outline and 0 outside, with a few round holes an insect
// ate. v = 0 is the image's bottom row.
struct LeafMaps {
  std::shared_ptr<const Texture> colour, alpha;
};

LeafMaps leaf_maps() {
  constexpr int kSide = 256;
  std::vector<Rgb> colour, alpha;
  for (int j = 0; j < kSide; ++j)
    for (int i = 0; i < kSide; ++i) {
      const float u = (float(i) + 0.5f) / kSide - 0.5f, v = 1 - (float(j) + 0.5f) / kSide;
      const float t = (v - 0.08f) / 0.87f;
      const float half =
          t > 0 && t < 1 ? 0.42f * std::pow(std::sin(kPi * t), 0.6f) * std::pow(1 - t, 0.35f) : 0;
      const bool stem = v < 0.12f && v > 0.0f && std::abs(u) < 0.012f;
      bool inside = std::abs(u) < half || stem;
      for (const Vec2 hole : {Vec2{0.12f, 0.55f}, Vec2{-0.15f, 0.4f}, Vec2{0.05f, 0.3f}})
        if (std::hypot(u - hole.x, v - hole.y) < 0.035f) inside = false;
      // Veins: the midrib and side veins running up and out from it.
      const float side = std::abs(std::fmod(v - std::abs(u) * 0.8f + 1, 0.09f) - 0.045f);
      const bool vein = std::abs(u) < 0.008f || (side < 0.004f && std::abs(u) < half * 0.9f);
      colour.push_back(vein ? Rgb{0.45f, 0.6f, 0.15f} : Rgb{0.1f, 0.38f, 0.06f});
      alpha.push_back(inside ? Rgb{1, 1, 1} : Rgb{0, 0, 0});
    }
  return {std::make_shared<Texture>(kSide, kSide, std::move(colour)),
          std::make_shared<Texture>(kSide, kSide, std::move(alpha))};
}

// A leaf held over a floor in a directional light from the upper left,
// its shadow cast beside it; `mode` its alpha_mode.
Scene leaf_scene(const std::string& mode, const LeafMaps& maps) {
  Scene s = scene_from(R"({"image": {"samples": 4, "background": [0.06, 0.06, 0.08]},
    "camera": {"position": [0.5, 4.2, 3.4], "target": [-0.4, 0.2, 0], "fov_y": 42},
    "ambient": [0.15, 0.15, 0.15],
    "materials": {
      "leaf": {"model": "blinn-phong", "kd": [1, 1, 1], "ks": [0.2, 0.2, 0.2], "shininess": 30,
               "double_sided": true, "alpha_mode": ")" +
                       mode + R"("},
      "floor": {"model": "lambert", "kd": [0.8, 0.78, 0.72]}},
    "lights": [{"type": "directional", "direction": [-1, -1.3, -0.4],
                "shadow": {"resolution": 2048, "filter": "pcf"}}],
    "objects": [
      {"primitive": "plane", "size": 2, "material": "leaf", "transform": {"translate": [0.4, 1.1, 0], "rotate": [0, 30, 10]}},
      {"primitive": "plane", "size": 10, "material": "floor"}]})");
  Material& leaf = s.materials[s.instances[0].material];
  leaf.texture.image = maps.colour;
  leaf.texture.sampler.filter = TextureFilter::trilinear;
  if (mode != "opaque") {
    leaf.opacity_map.image = maps.alpha;
    leaf.opacity_map.sampler.filter = TextureFilter::bilinear;
  }
  return s;
}

Plate cut_out_leaf() {
  Plate p{"15_alpha_mask",
          "A cut-out leaf and its shadow (alpha_mode mask)",
          "A square whose opacity map is a leaf: samples whose alpha is below the cutoff are "
          "discarded in the camera's pass and in the light's, so the shadow is leaf-shaped too, "
          "holes and all. Right, the same square opaque.",
          2,
          {}};
  const LeafMaps maps = leaf_maps();
  p.panels.push_back(
      rendered("mask: the leaf and its leaf-shaped shadow", leaf_scene("mask", maps)));
  p.panels.push_back(
      rendered("opaque: the square and its square shadow", leaf_scene("opaque", maps)));
  return p;
}

// Two glass panes crossing on a vertical line, a tinted blue and an amber
// one, before a red sphere and a white cube on a floor; `mode` their
// alpha_mode.
std::string glass_scene(const std::string& mode) {
  const std::string glass = R"(, "double_sided": true, "opacity": 0.5, "alpha_mode": ")" + mode;
  return R"({"image": {"samples": 4, "background": [0.06, 0.06, 0.08]},
    "camera": {"position": [1, 3.4, 3.9], "target": [0, 0.7, -0.3], "fov_y": 42},
    "ambient": [0.15, 0.15, 0.15],
    "materials": {
      "blue": {"model": "blinn-phong", "kd": [0.15, 0.4, 1], "ks": [0.8, 0.8, 0.8], "shininess": 80)" +
         glass + R"("},
      "amber": {"model": "blinn-phong", "kd": [1, 0.55, 0.05], "ks": [0.8, 0.8, 0.8], "shininess": 80)" +
         glass + R"("},
      "red": {"model": "blinn-phong", "kd": [0.85, 0.1, 0.08], "ks": [0.4, 0.4, 0.4], "shininess": 40},
      "white": {"model": "blinn-phong", "kd": [0.9, 0.9, 0.85], "ks": [0.2, 0.2, 0.2], "shininess": 20},
      "floor": {"model": "lambert", "kd": [0.6, 0.6, 0.58]}},
    "lights": [{"type": "directional", "direction": [-0.5, -1, -0.35], "shadow": {"resolution": 2048}},
               {"type": "directional", "direction": [0.6, -0.4, -1], "color": [0.45, 0.45, 0.45]}],
    "objects": [
      {"primitive": "plane", "size": 2, "material": "blue", "transform": {"translate": [0, 1, 0], "rotate": [90, 45, 0]}},
      {"primitive": "plane", "size": 2, "material": "amber", "transform": {"translate": [0, 1, 0], "rotate": [90, -45, 0]}},
      {"primitive": "sphere", "material": "red", "transform": {"translate": [-0.2, 0.5, -1.5], "scale": 0.5}},
      {"primitive": "cube", "material": "white", "transform": {"translate": [1.3, 0.35, -0.9], "rotate": [0, 30, 0], "scale": 0.7}},
      {"primitive": "plane", "size": 10, "material": "floor"}]})";
}

// The scene with its objects listed in reverse and each mesh's triangles
// in reverse order.
Scene reversed(Scene s) {
  std::reverse(s.instances.begin(), s.instances.end());
  for (Instance& instance : s.instances) {
    auto mesh = std::make_shared<Mesh>(*instance.mesh);
    const std::size_t n = mesh->triangle_count();
    for (std::size_t t = 0; t < n / 2; ++t)
      std::swap_ranges(&mesh->indices[3 * t], &mesh->indices[3 * t + 3],
                       &mesh->indices[3 * (n - 1 - t)]);
    instance.mesh = mesh;
  }
  return s;
}

Plate glass_panes() {
  Plate p{"16_alpha_blend",
          "Two crossing glass panes (alpha_mode blend)",
          "Each sample composites the panes in front of it back to front by their depth there, "
          "C = a C_src + (1 - a) C_behind, whatever order the triangles come in: on each side of "
          "the line where they cross, the nearer pane tints the farther, and drawn in reverse "
          "order the picture is the same. They cast no shadow. Right, the same panes opaque.",
          3,
          {}};
  p.panels.push_back(rendered("blend, opacity 0.5", scene_from(glass_scene("blend"))));
  p.panels.push_back(
      rendered("blend, drawn in reverse order", reversed(scene_from(glass_scene("blend")))));
  p.panels.push_back(rendered("opaque", scene_from(glass_scene("opaque"))));
  return p;
}

// A glowing torus over a sphere lit by one dim light; then the sphere with
// a checked emission map; no light reaches either from the glow (emission
// is the surface's own, added after the lights).
Plate emission() {
  Plate p{"17_emission",
          "Emission: surfaces that glow",
          "I = I_a k_a + sum of the lights + emission: the emission is added after the lights, "
          "whatever they are, so a glowing surface shows its colour even unlit; an emission map "
          "scales it per texel.",
          2,
          {}};
  const std::string scene = R"({"image": {"samples": 4, "background": [0.02, 0.02, 0.03]},
    "camera": {"position": [0, 1.2, 4], "target": [0, 0.1, 0], "fov_y": 40},
    "ambient": [0.05, 0.05, 0.05],
    "materials": {
      "glow": {"model": "lambert", "kd": [0.2, 0.2, 0.2], "emission": [1, 0.55, 0.15]},
      "ball": {"model": "blinn-phong", "kd": [0.5, 0.5, 0.55], "ks": [0.3, 0.3, 0.3], "shininess": 30},
      "floor": {"model": "lambert", "kd": [0.4, 0.4, 0.4]}},
    "lights": [{"type": "directional", "direction": [-1, -1, -0.5], "color": [0.35, 0.35, 0.4]}],
    "objects": [
      {"primitive": "torus", "radius": 0.7, "tube": 0.12, "material": "glow", "transform": {"translate": [0, 0.9, 0], "rotate": [70, 0, 0]}},
      {"primitive": "sphere", "material": "ball", "transform": {"translate": [0, 0.45, 0], "scale": 0.45}},
      {"primitive": "plane", "size": 10, "material": "floor"}]})";
  p.panels.push_back(rendered("a glowing ring, a lit ball", scene_from(scene)));
  Scene mapped = scene_from(scene);
  Material& ball = mapped.materials[mapped.instances[1].material];
  std::vector<Rgb> texels;
  for (int j = 0; j < 64; ++j)
    for (int i = 0; i < 128; ++i)
      texels.push_back((i / 8 + j / 8) % 2 ? Rgb{0, 0, 0} : Rgb{1, 1, 1});
  ball.emission = {0.2f, 0.7f, 1.0f};
  ball.emission_map.image = std::make_shared<Texture>(128, 64, std::move(texels));
  p.panels.push_back(rendered("the ball with a checked emission map", std::move(mapped)));
  return p;
}

}  // namespace

std::vector<Plate> surface_plates() {
  return {cut_out_leaf(), glass_panes(), emission()};
}

}  // namespace illum::gallery
