#include "gallery/plates.h"

#include <cmath>
#include <cstdio>
#include <memory>

#include "gallery/panels.h"
#include "illum/scene_loader.h"
#include "illum/texture.h"
#include "scene/tangents.h"

namespace illum::gallery {

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string vec(double x, double y, double z) {
  return "[" + number(x) + ", " + number(y) + ", " + number(z) + "]";
}

const char* kBackground = R"("image": {"samples": 4, "background": [0.06, 0.06, 0.08]})";

// One sphere at the origin seen from +z, with `material` (JSON), `lights`
// (a JSON array) and the rest of the top level (`extra`).
std::string sphere_scene(const std::string& material, const std::string& lights,
                         const std::string& extra = "", int segments = 64, int rings = 32) {
  return std::string("{") + kBackground +
         R"(, "camera": {"position": [0, 0, 3.6], "target": [0, 0, 0], "fov_y": 40},
    "materials": {"m": )" +
         material + R"(}, "lights": )" + lights + extra + R"(,
    "objects": [{"primitive": "sphere", "material": "m", "segments": )" +
         std::to_string(segments) + R"(, "rings": )" + std::to_string(rings) + "}]}";
}

std::string directional_from(double degrees) {  // around y, 0 = from the viewer
  double r = degrees * M_PI / 180;
  return R"([{"type": "directional", "direction": )" + vec(-std::sin(r), -0.3, -std::cos(r)) + "}]";
}

Plate diffuse_angles() {
  Plate p{"01_diffuse_angles",
          "Ambient + diffuse: a sphere lit from different angles",
          "I = I_a k_a + I_l k_d max(n.s, 0): the lit side turns as the light moves around the "
          "sphere.",
          4,
          {}};
  for (double a : {0.0, 45.0, 90.0, 135.0})
    p.panels.push_back(
        rendered("light at " + number(a) + " degrees",
                 sphere_scene(R"({"model": "lambert", "kd": [0.8, 0.55, 0.3]})",
                              directional_from(a), R"(, "ambient": [0.12, 0.12, 0.12])")));
  return p;
}

Plate ambient() {
  Plate p{"02_ambient",
          "Without and with ambient light",
          "Without I_a, surfaces facing away from the light are black; ambient light lifts "
          "them by I_a k_a.",
          2,
          {}};
  for (double a : {0.0, 0.25})
    p.panels.push_back(
        rendered(a == 0 ? "I_a = 0: the far side is black" : "I_a = 0.25",
                 sphere_scene(R"({"model": "lambert", "kd": [0.3, 0.6, 0.9]})",
                              directional_from(110), R"(, "ambient": )" + vec(a, a, a))));
  return p;
}

// A floor with a row of spheres running away from the camera, lit by a
// point light near the front.
std::string row_scene(const std::string& light_extra, const std::string& extra) {
  std::string objects =
      R"([{"primitive": "plane", "material": "floor", "transform": {"scale": [6, 1, 30], "translate": [0, -1, -10]}})";
  for (int i = 0; i < 6; ++i)
    objects += R"(, {"primitive": "sphere", "material": "ball", "transform": {"translate": )" +
               vec(i % 2 ? 1.2 : -1.2, -0.4, 2 - 4.0 * i) + R"(, "scale": 0.6}})";
  objects += "]";
  return std::string("{") + kBackground +
         R"(, "camera": {"position": [0, 1.2, 6], "target": [0, -0.5, -6], "fov_y": 45},
    "ambient": [0.05, 0.05, 0.05],
    "materials": {"floor": {"model": "lambert", "kd": [0.7, 0.7, 0.7]},
                  "ball": {"model": "blinn-phong", "kd": [0.8, 0.3, 0.2], "ks": [0.4, 0.4, 0.4], "shininess": 40}},
    "lights": [{"type": "point", "position": [0, 2, 4])" +
         light_extra + R"(}])" + extra + R"(, "objects": )" + objects + "}";
}

Plate attenuation() {
  Plate p{"03_attenuation",
          "Distance attenuation",
          "f_att = 1 / (k_c + k_l d + k_q d^2): with k_l or k_q the light fades with distance "
          "from the point light.",
          3,
          {}};
  p.panels.push_back(rendered("f_att = 1", row_scene("", "")));
  p.panels.push_back(
      rendered("1 / (1 + 0.25 d)", row_scene(R"(, "attenuation": [1, 0.25, 0])", "")));
  p.panels.push_back(
      rendered("1 / (1 + 0.05 d^2)", row_scene(R"(, "attenuation": [1, 0, 0.05])", "")));
  return p;
}

Plate fog() {
  Plate p{"04_fog",
          "Atmospheric attenuation: linear fog",
          "Between d_min and d_max the surface colour blends linearly into the fog colour: "
          "100% object at d_min, 100% fog at d_max.",
          3,
          {}};
  p.panels.push_back(rendered("no fog", row_scene("", "")));
  p.panels.push_back(rendered(
      "d_min 6, d_max 24",
      row_scene(
          "", R"(, "fog": {"mode": "linear", "start": 6, "end": 24, "color": [0.5, 0.55, 0.6]})")));
  p.panels.push_back(rendered(
      "d_min 2, d_max 12",
      row_scene(
          "", R"(, "fog": {"mode": "linear", "start": 2, "end": 12, "color": [0.5, 0.55, 0.6]})")));
  return p;
}

Plate ks_p_grid() {
  Plate p{"05_ks_p",
          "Phong's k_s and p",
          "Larger k_s, shinier; larger p, a smaller, more focused highlight (rows: k_s, "
          "columns: p).",
          4,
          {}};
  for (double ks : {0.1, 0.3, 0.6, 1.0})
    for (double n : {3.0, 12.0, 50.0, 250.0})
      p.panels.push_back(
          rendered("k_s " + number(ks) + ", p " + number(n),
                   sphere_scene(R"({"model": "phong", "kd": [0.45, 0.12, 0.1], "ks": )" +
                                    vec(ks, ks, ks) + R"(, "shininess": )" + number(n) + "}",
                                directional_from(25), R"(, "ambient": [0.1, 0.1, 0.1])")));
  return p;
}

Plate phong_blinn() {
  Plate p{"06_phong_blinn",
          "Phong against Blinn-Phong",
          "Blinn-Phong's (n.h)^p replaces Phong's (r.v)^p: the same p gives a wider highlight; "
          "about 4p matches Phong's.",
          3,
          {}};
  auto m = [](const char* model, double n) {
    return std::string(R"({"model": ")") + model +
           R"(", "kd": [0.2, 0.35, 0.6], "ks": [0.7, 0.7, 0.7], "shininess": )" + number(n) + "}";
  };
  std::string light = directional_from(60), extra = R"(, "ambient": [0.08, 0.08, 0.08])";
  p.panels.push_back(rendered("Phong, p = 30", sphere_scene(m("phong", 30), light, extra)));
  p.panels.push_back(
      rendered("Blinn-Phong, p = 30", sphere_scene(m("blinn-phong", 30), light, extra)));
  p.panels.push_back(
      rendered("Blinn-Phong, p = 120", sphere_scene(m("blinn-phong", 120), light, extra)));
  return p;
}

Plate metal_plastic() {
  Plate p{"07_metal_plastic",
          "Simple metal and simple plastic",
          "Metal: k_a and k_d share the material colour, k_s is white. Plastic: k_s carries "
          "the colour too (the lecture's presets).",
          2,
          {}};
  std::string light = directional_from(30), extra = R"(, "ambient": [0.15, 0.15, 0.15])";
  p.panels.push_back(rendered(
      "metal", sphere_scene(R"({"preset": "metal", "color": [0.85, 0.6, 0.2], "shininess": 60})",
                            light, extra)));
  p.panels.push_back(
      rendered("plastic",
               sphere_scene(R"({"preset": "plastic", "color": [0.85, 0.6, 0.2], "shininess": 60})",
                            light, extra)));
  return p;
}

Plate shading_models() {
  Plate p{"08_shading_models",
          "Flat, Gouraud and Phong shading",
          "Flat lights each triangle once, Gouraud each vertex, Phong each pixel: on a coarse "
          "sphere the difference is plain, on a fine one it shrinks.",
          3,
          {}};
  for (int fine = 0; fine < 2; ++fine)
    for (const char* shading : {"flat", "gouraud", "phong"})
      p.panels.push_back(rendered(
          std::string(shading) + (fine ? ", 64 x 32" : ", 10 x 6"),
          sphere_scene(
              R"({"model": "blinn-phong", "kd": [0.3, 0.6, 0.35], "ks": [0.6, 0.6, 0.6], "shininess": 40})",
              directional_from(30),
              std::string(R"(, "ambient": [0.1, 0.1, 0.1], "shading": ")") + shading + "\"",
              fine ? 64 : 10, fine ? 32 : 6)));
  return p;
}

// A floor of 2 x 2 squares (8 triangles) under a point light at (lx, 0.8,
// lz). The light positions below put the mirror point of the highlight at
// the centre of a square, (1, 0, 1), or on the middle vertex (0, 0, 0),
// solved for the half vector to be vertical there.
std::string quad_scene(const char* shading, double lx, double lz) {
  return std::string("{") + kBackground + R"(, "shading": ")" + shading + R"(",
    "camera": {"position": [0, 4.2, 3.2], "target": [0, 0, 0], "fov_y": 45},
    "ambient": [0.05, 0.05, 0.05],
    "materials": {"m": {"model": "blinn-phong", "kd": [0.25, 0.25, 0.45], "ks": [1, 1, 1], "shininess": 120}},
    "lights": [{"type": "point", "position": )" +
         vec(lx, 0.8, lz) + R"(}],
    "objects": [{"primitive": "plane", "material": "m", "subdivisions": 2, "transform": {"scale": 4}}]})";
}

Plate gouraud_highlights() {
  Plate p{"09_gouraud_highlights",
          "Gouraud's highlight problems",
          "A highlight inside a large polygon, away from its vertices, vanishes under Gouraud "
          "shading; one at a vertex spreads out over the polygons around it.",
          4,
          {}};
  p.panels.push_back(rendered("Phong: highlight inside a square", quad_scene("phong", 1.19, 0.58)));
  p.panels.push_back(rendered("Gouraud: it vanishes", quad_scene("gouraud", 1.19, 0.58)));
  p.panels.push_back(rendered("Phong: highlight on a vertex", quad_scene("phong", 0, -0.61)));
  p.panels.push_back(rendered("Gouraud: it spreads out", quad_scene("gouraud", 0, -0.61)));
  return p;
}

// A flat panel in the x-y plane facing +z, camera in front.
Scene facing_panel_scene(const char* shading, const std::string& light) {
  return scene_from(std::string("{") + kBackground + R"(, "shading": ")" + shading + R"(",
    "camera": {"position": [0, 0, 4.2], "target": [0, 0, 0], "fov_y": 45},
    "ambient": [0.05, 0.05, 0.05],
    "materials": {"m": {"model": "blinn-phong", "kd": [0.5, 0.45, 0.3], "ks": [0.9, 0.9, 0.9], "shininess": 25}},
    "lights": )" + light +
                    R"(,
    "objects": [{"primitive": "cube", "material": "m"}]})");
}

// Left: one quad (-2..0) x (-1..1); right: two quads (0..2) x (-1..0) and
// (0..2) x (0..1). The right side's vertex (0, 0) lies on the left quad's
// edge without being its vertex: a T-vertex. `split` adds it to the left
// side too.
std::shared_ptr<const Mesh> t_vertex_mesh(bool split) {
  auto m = std::make_shared<Mesh>();
  m->positions = {{-2, -1, 0}, {0, -1, 0}, {0, 1, 0}, {-2, 1, 0},
                  {2, -1, 0},  {2, 0, 0},  {0, 0, 0}, {2, 1, 0}};
  m->indices = {4, 5, 6, 4, 6, 1, 6, 5, 7, 6, 7, 2};  // the right side
  if (split)
    m->indices.insert(m->indices.end(), {0, 1, 6, 0, 6, 3, 3, 6, 2});
  else
    m->indices.insert(m->indices.end(), {0, 1, 2, 0, 2, 3});
  m->normals.assign(m->positions.size(), {0, 0, 1});
  return m;
}

Plate t_vertices() {
  Plate p{"10_t_vertices",
          "T-vertices",
          "The right side's middle vertex lies on the left polygon's edge without being one of "
          "its vertices: Gouraud colours differ across the edge.",
          3,
          {}};
  const std::string light = R"([{"type": "point", "position": [0, 0, 1.2]}])";
  auto with_mesh = [&](const char* shading, bool split) {
    Scene s = facing_panel_scene(shading, light);
    s.instances[0].mesh = t_vertex_mesh(split);
    return s;
  };
  p.panels.push_back(rendered("Gouraud: a seam at the T-vertex", with_mesh("gouraud", false)));
  p.panels.push_back(rendered("Gouraud, the vertex shared", with_mesh("gouraud", true)));
  p.panels.push_back(rendered("Phong shading", with_mesh("phong", false)));
  return p;
}

// A corrugated strip: ridges along z at every other vertex of a regular grid
// in x, so that each vertex's two faces slope equally up and down and their
// average normal is straight up.
std::shared_ptr<const Mesh> corrugated_mesh() {
  auto m = std::make_shared<Mesh>();
  const int columns = 12, rows = 2;
  for (int j = 0; j <= rows; ++j)
    for (int i = 0; i <= columns; ++i)
      m->positions.push_back(
          {-2.4f + 0.4f * float(i), i % 2 ? 0.25f : 0.0f, -1.5f + 1.5f * float(j)});
  for (int j = 0; j < rows; ++j)
    for (int i = 0; i < columns; ++i) {
      uint32_t a = uint32_t(j * (columns + 1) + i), b = a + 1, c = a + columns + 1, d = c + 1;
      m->indices.insert(m->indices.end(), {a, c, b, b, c, d});
    }
  // The lecture's averaged vertex normals: interior ones all come out +y.
  m->normals.assign(m->positions.size(), {0, 1, 0});
  for (std::size_t v = 0; v < m->positions.size(); ++v) {
    int i = int(v % (columns + 1));
    if (i == 0 || i == columns) {  // the edge columns see one slope only
      float s = (i == 0) == (i % 2 == 0) ? -1.0f : 1.0f;
      m->normals[v] = normalize(Vec3{s * 0.25f, 0.4f, 0});
    }
  }
  return m;
}

Plate parallel_normals() {
  Plate p{"11_parallel_normals",
          "A regular mesh whose vertex normals are all parallel",
          "Averaged vertex normals of this corrugated mesh all point straight up: Gouraud and "
          "Phong shading see a flat surface; flat shading shows the ridges.",
          3,
          {}};
  for (const char* shading : {"flat", "gouraud", "phong"}) {
    Scene s = scene_from(std::string("{") + kBackground + R"(, "shading": ")" + shading + R"(",
      "camera": {"position": [0, 3.2, 3.6], "target": [0, 0, 0], "fov_y": 45},
      "ambient": [0.08, 0.08, 0.08],
      "materials": {"m": {"model": "blinn-phong", "kd": [0.6, 0.5, 0.35], "ks": [0.3, 0.3, 0.3], "shininess": 20}},
      "lights": [{"type": "directional", "direction": [-1, -0.6, -0.3]}],
      "objects": [{"primitive": "cube", "material": "m"}]})");
    s.instances[0].mesh = corrugated_mesh();
    p.panels.push_back(rendered(std::string(shading) + " shading", std::move(s)));
  }
  return p;
}

std::string shadow_scene(bool shadows) {
  return std::string("{") + kBackground +
         R"(, "camera": {"position": [3.5, 3, 5], "target": [0, 0.3, 0], "fov_y": 40},
    "ambient": [0.12, 0.12, 0.12],
    "materials": {"floor": {"model": "lambert", "kd": [0.75, 0.75, 0.7]},
                  "red": {"model": "blinn-phong", "kd": [0.8, 0.2, 0.15], "ks": [0.4, 0.4, 0.4], "shininess": 40},
                  "blue": {"model": "blinn-phong", "kd": [0.2, 0.35, 0.8], "ks": [0.4, 0.4, 0.4], "shininess": 40}},
    "lights": [{"type": "spot", "position": [-2, 4.5, 1.5], "direction": [2, -4.5, -1.5], "cutoff": 40,
                "shadow": {"enabled": )" +
         (shadows ? "true" : "false") + R"(, "resolution": 1024}}],
    "objects": [
      {"primitive": "plane", "material": "floor", "transform": {"scale": 8}},
      {"primitive": "cube", "material": "red", "transform": {"translate": [-0.6, 0.5, 0]}},
      {"primitive": "sphere", "material": "blue", "transform": {"translate": [0.9, 0.6, 0.4], "scale": 0.6}}]})";
}

// The light's depth map of `scene`, scaled to the panel (nearest texel).
Panel depth_map(std::string label, Scene scene) {
  auto shared = std::make_shared<const Scene>(std::move(scene));
  return {std::move(label), [shared](Renderer& renderer, int width, int height) {
            RenderOptions options;
            options.width = 64;
            options.height = 48;
            renderer.render(*shared, options);
            std::vector<NamedImage> maps = renderer.shadow_map_images();
            Image8 out{width, height, std::vector<uint8_t>(std::size_t(width) * height * 3, 0)};
            if (maps.empty()) return out;
            const Image8& map = maps[0].image;
            int side = std::min(width, height);
            for (int y = 0; y < side; ++y)
              for (int x = 0; x < side; ++x) {
                const uint8_t* texel = map.at(x * map.width / side, y * map.height / side);
                uint8_t* p =
                    &out.rgb[(std::size_t(y) * width + std::size_t(x + (width - side) / 2)) * 3];
                p[0] = texel[0], p[1] = texel[1], p[2] = texel[2];
              }
            return out;
          }};
}

Plate shadow_buffer() {
  Plate p{"12_shadow_buffer",
          "Shadow buffering",
          "The scene seen from the light keeps each texel's nearest depth; a point farther from "
          "the light than its texel's depth is in shadow.",
          3,
          {}};
  p.panels.push_back(depth_map("the light's depth map", scene_from(shadow_scene(true))));
  p.panels.push_back(rendered("shadowed", shadow_scene(true)));
  p.panels.push_back(rendered("without shadows", shadow_scene(false)));
  return p;
}

std::shared_ptr<const Texture> checker_texture() {
  std::vector<Rgb> texels;
  for (int j = 0; j < 128; ++j)
    for (int i = 0; i < 128; ++i)
      texels.push_back((i / 16 + j / 16) % 2 ? Rgb{0.9f, 0.85f, 0.7f} : Rgb{0.15f, 0.3f, 0.6f});
  return std::make_shared<Texture>(128, 128, std::move(texels));
}

std::shared_ptr<const Texture> height_texture() {  // ripples in u and v
  std::vector<Rgb> texels;
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) {
      float h = 0.5f + 0.25f * std::sin(float(i) * 2 * kPi / 16) +
                0.25f * std::sin(float(j) * 2 * kPi / 32);
      texels.push_back({h, h, h});
    }
  return std::make_shared<Texture>(256, 256, std::move(texels));
}

std::shared_ptr<const Texture> dome_normal_texture() {  // a grid of bumps, tangent space
  std::vector<Rgb> texels;
  for (int j = 0; j < 256; ++j)
    for (int i = 0; i < 256; ++i) {
      float cx = float(i % 32) / 32 - 0.5f, cy = float(j % 32) / 32 - 0.5f;
      Vec3 n{0, 0, 1};
      if (cx * cx + cy * cy < 0.16f) n = normalize(Vec3{cx * 2, -cy * 2, 1});
      texels.push_back(n * 0.5f + Rgb{0.5f, 0.5f, 0.5f});
    }
  return std::make_shared<Texture>(256, 256, std::move(texels));
}

Plate texture_bump() {
  Plate p{"13_texture_bump",
          "Texture mapping and bump mapping",
          "An image map gives the colour of each point; a bump map's gradient (Blinn 1978) or "
          "a normal map perturbs the normal without changing the geometry.",
          4,
          {}};
  auto sphere = [] {
    return scene_from(sphere_scene(
        R"({"model": "blinn-phong", "kd": [0.8, 0.8, 0.8], "ks": [0.4, 0.4, 0.4], "shininess": 40})",
        directional_from(35), R"(, "ambient": [0.1, 0.1, 0.1])"));
  };
  p.panels.push_back(rendered("plain", sphere()));
  Scene textured = sphere();
  textured.materials.back().texture.image = checker_texture();
  p.panels.push_back(rendered("texture map", std::move(textured)));
  Scene bumped = sphere();
  bumped.materials.back().bump.image = height_texture();
  bumped.materials.back().bump_scale = 0.05f;
  p.panels.push_back(rendered("bump map", std::move(bumped)));
  // Normal maps read the mesh's tangents, which loading makes for a file's
  // maps: here they are made for the procedural one.
  Scene mapped = sphere();
  mapped.materials.back().normal_map.image = dome_normal_texture();
  mapped.instances[0].mesh =
      std::make_shared<const Mesh>(with_generated_tangents(*mapped.instances[0].mesh));
  p.panels.push_back(rendered("normal map", std::move(mapped)));
  return p;
}

Plate cook_torrance() {
  Plate p{"14_cook_torrance",
          "Cook-Torrance against Phong",
          "Top, Phong with k_s fixed: as p grows the highlight shrinks but its peak stays, so "
          "energy is lost. Bottom, Cook-Torrance: as roughness falls the highlight narrows and "
          "brightens, the reflected energy bounded.",
          4,
          {}};
  std::string light = directional_from(35), extra = R"(, "ambient": [0.05, 0.05, 0.05])";
  for (double n : {5.0, 20.0, 80.0, 320.0})
    p.panels.push_back(rendered(
        "Phong, p " + number(n),
        sphere_scene(
            R"({"model": "phong", "kd": [0.1, 0.1, 0.1], "ks": [0.6, 0.6, 0.6], "shininess": )" +
                number(n) + "}",
            light, extra)));
  for (double r : {0.7, 0.4, 0.2, 0.1})
    p.panels.push_back(rendered(
        "Cook-Torrance, roughness " + number(r),
        sphere_scene(
            R"({"model": "cook-torrance", "base_color": [0.95, 0.95, 0.95], "metallic": 1, "roughness": )" +
                number(r) + "}",
            light, extra)));
  return p;
}

}  // namespace

std::vector<Plate> lecture_plates() {
  return {diffuse_angles(),     ambient(),      attenuation(),      fog(),
          ks_p_grid(),          phong_blinn(),  metal_plastic(),    shading_models(),
          gouraud_highlights(), t_vertices(),   parallel_normals(), shadow_buffer(),
          texture_bump(),       cook_torrance()};
}

std::vector<Plate> gallery_plates() {
  std::vector<Plate> plates = lecture_plates();
  for (Plate& p : surface_plates()) plates.push_back(std::move(p));
  for (Plate& p : environment_plates()) plates.push_back(std::move(p));
  for (Plate& p : equation_plates()) plates.push_back(std::move(p));
  return plates;
}

}  // namespace illum::gallery
