// The JSON scene format, version 1 (shared/spec/scene-format.md): every key,
// its default and its range. Anything the spec does not allow is an
// InputError naming the JSON path.
#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "brdf/brdf_registry.h"
#include "core/file_access.h"
#include "core/file_names.h"
#include "core/memory_budget.h"
#include "core/read_file.h"
#include "environment/environment_map.h"
#include "illum/error.h"
#include "illum/scene_loader.h"
#include "light/light_registry.h"
#include "scene/animation.h"
#include "scene/json_object.h"
#include "scene/model_loader.h"
#include "scene/primitives.h"
#include "scene/scene_parts.h"
#include "scene/tangents.h"

namespace illum {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Limits that keep a hostile file from asking for unbounded work.
constexpr int kMaxImageSide = 16384;
constexpr int kMaxSegments = 4096;

// The value of a key that names one of `choices` (the fallback when the key is
// absent), or the error that lists them: must be "a", "b" or "c".
template <class E>
E choice(JsonObject& o, const std::string& key, E fallback,
         std::initializer_list<std::pair<std::string_view, E>> choices) {
  std::optional<std::string> name = o.optional_string(key);
  if (!name) return fallback;
  std::string list;
  std::size_t i = 0;
  for (const auto& [text, value] : choices) {
    if (*name == text) return value;
    if (i > 0) list += i + 1 == choices.size() ? " or " : ", ";
    list += '"';
    list += text;
    list += '"';
    ++i;
  }
  o.fail(key, "must be " + list);
}

void parse_image(JsonObject o, ImageSettings& image) {
  image.width = o.integer("width", image.width, 1, kMaxImageSide);
  image.height = o.integer("height", image.height, 1, kMaxImageSide);
  image.background = o.color("background", image.background);
  image.encoding = choice(o, "encoding", Encoding::srgb,
                          {{"srgb", Encoding::srgb}, {"linear", Encoding::linear}});
  image.samples = o.integer("samples", 1, 1, 16);
  if (image.samples != 1 && image.samples != 4 && image.samples != 16)
    o.fail("samples", "must be 1, 4 or 16");
  o.finish();
}

Camera parse_camera(JsonObject o) {
  Camera c;
  c.position = o.vec3("position", c.position);
  c.target = o.vec3("target", c.target);
  c.up = o.vec3("up", c.up);
  c.fov_y = o.number("fov_y", c.fov_y, 0, 180);
  if (c.fov_y <= 0 || c.fov_y >= 180) o.fail("fov_y", "must be in (0, 180)");
  c.near = o.number("near", c.near, 0);
  if (c.near <= 0) o.fail("near", "must be > 0");
  c.far = o.number("far", c.far, 0);
  if (c.far <= c.near) o.fail("far", "must be greater than near");
  Vec3 forward = c.target - c.position;
  if (dot(forward, forward) == 0) o.fail("target", "must differ from position");
  if (dot(cross(forward, c.up), cross(forward, c.up)) == 0)
    o.fail("up", "must not be parallel to the viewing direction");
  o.finish();
  return c;
}

Fog parse_fog(JsonObject o) {
  Fog fog;
  fog.mode = choice(o, "mode", FogMode::linear,
                    {{"linear", FogMode::linear}, {"exp", FogMode::exp}, {"exp2", FogMode::exp2}});
  fog.color = o.color("color", fog.color);
  fog.start = o.number("start", fog.start);
  fog.end = o.number("end", fog.end);
  // f = (end - z) / (end - start): equal ends divide by zero, and reversed
  // ones would fog the near and clear the far (docs/spec-notes.md).
  if (fog.mode == FogMode::linear && !(fog.end > fog.start)) {
    char buf[128];
    std::snprintf(buf, sizeof buf, "must be greater than start (%g), got %g", double(fog.start),
                  double(fog.end));
    o.fail("end", buf);
  }
  fog.density = o.number("density", fog.density, 0);
  o.finish();
  return fog;
}

ShadowSettings parse_shadow(JsonObject& o, bool& enabled) {
  ShadowSettings s;
  enabled = o.boolean("enabled", true);
  s.resolution = o.integer("resolution", s.resolution, 16, kMaxImageSide);
  s.bias = o.number("bias", s.bias, 0);
  s.slope_bias = o.number("slope_bias", s.slope_bias, 0);
  s.filter = choice(o, "filter", ShadowSettings::Filter::pcf,
                    {{"none", ShadowSettings::Filter::none}, {"pcf", ShadowSettings::Filter::pcf}});
  s.kernel = o.integer("kernel", s.kernel, 1, 15);
  if (s.kernel % 2 == 0) o.fail("kernel", "must be odd, so that the kernel centres on the texel");
  s.normal_offset = o.number("normal_offset", s.normal_offset, 0, 16);
  o.finish();
  return s;
}

// Returns false for an ambient light, whose colour goes into I_a instead.
bool parse_light(JsonObject o, Light& light, Rgb& ambient) {
  std::optional<std::string> type = o.optional_string("type");
  if (!type) o.fail_here("a light needs a type (ambient, " + light_type_names() + ")");
  Rgb radiance = o.color("color", {1, 1, 1}) * o.number("intensity", 1, 0);
  if (*type == "ambient") {
    ambient += radiance;
    o.finish();
    return false;
  }
  if (!parse_light_kind(*type, o, radiance, light.kind))
    o.fail("type", "unknown light type \"" + *type + "\" (ambient, " + light_type_names() + ")");
  if (std::optional<JsonObject> shadow = o.optional_object("shadow")) {
    bool enabled = true;
    ShadowSettings s = parse_shadow(*shadow, enabled);
    if (enabled) light.shadow = s;
  }
  o.finish();
  return true;
}

// A key's value that names a file: an empty name would name the folder
// (and was once skipped as if absent), and the system reads a name only up
// to a NUL byte, which JSON's \u0000 can put anywhere.
const std::string& file_path_value(JsonObject& o, const std::string& key,
                                   const std::string& value) {
  if (value.empty()) o.fail(key, "must name a file, not be empty");
  if (value.find('\0') != std::string::npos) o.fail(key, "holds a NUL byte (\\u0000)");
  return value;
}

// The spec's "Additions: transparency, emission" keys. alpha_cutoff is
// bounded below only, as glTF's alphaCutoff (2.0, 3.9.5): above 1 it
// discards every sample.
void parse_emission_and_alpha(JsonObject& o, Material& m, TextureMap emission_map) {
  m.emission = o.color("emission", m.emission);
  m.emission_map = std::move(emission_map);
  m.opacity = o.number("opacity", m.opacity, 0, 1);
  m.alpha_mode = choice(
      o, "alpha_mode", m.alpha_mode,
      {{"opaque", AlphaMode::opaque}, {"mask", AlphaMode::mask}, {"blend", AlphaMode::blend}});
  m.alpha_cutoff = o.number("alpha_cutoff", m.alpha_cutoff, 0);
}

Material parse_material(JsonObject o, const std::string& name, const fs::path& base_dir) {
  MaterialCoefficients c;
  std::string model = o.string("model", "blinn-phong");
  std::optional<std::string> preset = o.optional_string("preset");
  std::optional<Rgb> preset_color;
  if (preset) {
    // Lecture: "Simple metal: k_a and k_d share material color, k_s is white.
    // Simple plastic: k_s also includes material color."
    Rgb color = o.color("color", c.kd);
    if (*preset == "metal") {
      c.ka = c.kd = color;
      c.ks = {1, 1, 1};
    } else if (*preset == "plastic") {
      c.ka = c.kd = c.ks = color;
    } else {
      o.fail("preset", "must be \"metal\" or \"plastic\"");
    }
    preset_color = color;
  } else if (o.has("color")) {
    o.fail("color", "only meaningful with a preset");
  }
  c.kd = o.color("kd", c.kd);
  c.ks = o.color("ks", c.ks);
  c.shininess = o.number("shininess", c.shininess, 0, 1000);
  c.roughness = o.number("roughness", c.roughness, 0, 1);
  c.metallic = o.number("metallic", c.metallic, 0, 1);
  c.base_color = o.color("base_color", c.base_color);
  c.distribution = choice(o, "distribution", Microfacet::ggx,
                          {{"ggx", Microfacet::ggx}, {"beckmann", Microfacet::beckmann}});
  // ka defaults to kd (to base_color for Cook-Torrance), unless a preset set it.
  Rgb ka_default = preset_color ? c.ka : (model == CookTorrance::kModel ? c.base_color : c.kd);
  c.ka = o.color("ka", ka_default);

  std::optional<Brdf> brdf = make_brdf(model, c);
  if (!brdf) o.fail("model", "unknown model \"" + model + "\" (" + brdf_model_names() + ")");

  Material m;
  m.name = name;
  m.ka = c.ka;
  m.brdf = *brdf;
  m.double_sided = o.boolean("double_sided", false);
  auto path_key = [&](const char* key) {
    std::optional<std::string> p = o.optional_string(key);
    return p ? (base_dir / file_path_value(o, key, *p)).string() : std::string();
  };
  // Extensions: the maps' sampler. Defaults as glTF's "auto" sampler.
  Sampler sampler;
  sampler.filter = choice(o, "texture_filter", TextureFilter::trilinear,
                          {{"nearest", TextureFilter::nearest},
                           {"bilinear", TextureFilter::bilinear},
                           {"trilinear", TextureFilter::trilinear}});
  sampler.wrap_u = sampler.wrap_v = choice(
      o, "texture_wrap", WrapMode::repeat,
      {{"repeat", WrapMode::repeat}, {"clamp", WrapMode::clamp}, {"mirror", WrapMode::mirror}});
  auto map_key = [&](const char* key) { return TextureMap{path_key(key), nullptr, sampler, {}}; };
  m.texture = map_key("texture");
  m.bump = map_key("bump");
  m.bump_scale = o.number("bump_scale", 1);
  m.normal_map = map_key("normal_map");
  m.specular_map = map_key("specular_map");
  parse_emission_and_alpha(o, m, map_key("emission_map"));
  m.occlusion_map = map_key("occlusion_map");
  m.occlusion_strength = o.number("occlusion_strength", m.occlusion_strength, 0, 1);
  o.finish();
  return m;
}

// Its parts too, for the animation's tracks to replace.
Transform parse_transform(JsonObject o, AnimatedObject& parts) {
  Vec3 t = o.vec3("translate", {});
  Vec3 r = o.vec3("rotate", {});
  Vec3 s{1, 1, 1};
  if (const json* v = o.find("scale")) {
    if (v->is_number()) {
      float k = finite_number(*v, o.path_of("scale"), o.file());
      s = {k, k, k};
    } else {
      s = vec3_value(*v, o.path_of("scale"), o.file());
    }
    if (s.x == 0 || s.y == 0 || s.z == 0) o.fail("scale", "must not be zero");
  }
  o.finish();
  parts.translate = t;
  parts.rotate = r;
  parts.scale = s;
  return trs_transform(t, r, s);
}

float positive(JsonObject& o, const char* key, float fallback) {
  float v = o.number(key, fallback, 0);
  if (v <= 0) o.fail(key, "must be > 0");
  return v;
}

// `reserve` is told the primitive's triangle count (an upper bound) before
// any memory is allocated for it; the primitive is made only if it returns
// true.
template <class Reserve>
std::optional<Mesh> parse_primitive(JsonObject& o, const std::string& kind, Reserve&& reserve) {
  auto count = [](int a, int b) { return std::size_t(a) * std::size_t(b); };
  if (kind == "sphere") {
    float radius = positive(o, "radius", 1);
    int segments = o.integer("segments", 32, 3, kMaxSegments);
    int rings = o.integer("rings", 16, 2, kMaxSegments);
    if (!reserve(2 * count(segments, rings))) return std::nullopt;
    return make_sphere(radius, segments, rings);
  }
  if (kind == "cube") {
    if (!reserve(12)) return std::nullopt;
    return make_cube(positive(o, "size", 1));
  }
  if (kind == "plane") {
    float size = positive(o, "size", 1);
    int subdivisions = o.integer("subdivisions", 1, 1, kMaxSegments);
    if (!reserve(2 * count(subdivisions, subdivisions))) return std::nullopt;
    return make_plane(size, subdivisions);
  }
  if (kind == "torus") {
    float radius = positive(o, "radius", 1);
    float tube = positive(o, "tube", 0.4f);
    int segments = o.integer("segments", 48, 3, kMaxSegments);
    int rings = o.integer("rings", 12, 3, kMaxSegments);
    if (!reserve(2 * count(segments, rings))) return std::nullopt;
    return make_torus(radius, tube, segments, rings);
  }
  if (kind == "cylinder") {
    float radius = positive(o, "radius", 1);
    float height = positive(o, "height", 1);
    int segments = o.integer("segments", 32, 3, kMaxSegments);
    if (!reserve(4 * std::size_t(segments))) return std::nullopt;
    return make_cylinder(radius, height, segments);
  }
  o.fail("primitive", "unknown primitive \"" + kind + "\" (sphere, cube, plane, torus, cylinder)");
}

// Reverses every triangle: a mirroring transform (negative determinant) turns
// counter-clockwise faces clockwise, and glTF 2.0 (section 3.7.4) flips them back.
std::shared_ptr<const Mesh> with_winding_for(std::shared_ptr<const Mesh> mesh, const Transform& t) {
  if (!t.mirrors()) return mesh;
  auto flipped = std::make_shared<Mesh>(*mesh);
  for (std::size_t i = 0; i + 2 < flipped->indices.size(); i += 3)
    std::swap(flipped->indices[i + 1], flipped->indices[i + 2]);
  return flipped;
}

class SceneParser {
 public:
  SceneParser(const std::string& file, const fs::path& base_dir, const LoadLimits& limits)
      : file_(file),
        base_dir_(base_dir),
        limits_(limits),
        files_(limits.confine_to),
        memory_(limits.max_memory) {}

  Scene parse(const json& doc) {
    JsonObject top(doc, "", file_);
    scene_.source = file_;
    if (std::optional<std::string> format = top.optional_string("format"))
      if (*format != "illum/1") top.fail("format", "must be \"illum/1\"");
    if (auto image = top.optional_object("image")) parse_image(*image, scene_.image);
    if (auto camera = top.optional_object("camera")) scene_.camera = parse_camera(*camera);
    scene_.shading = choice(top, "shading", scene_.shading,
                            {{"flat", ShadingModel::flat},
                             {"gouraud", ShadingModel::gouraud},
                             {"phong", ShadingModel::phong}});
    scene_.ambient = top.color("ambient", scene_.ambient);
    animated_.ambient = scene_.ambient;
    if (auto fog = top.optional_object("fog")) scene_.fog = parse_fog(*fog);
    if (auto environment = top.optional_object("environment"))
      scene_.environment = parse_environment(*environment);
    if (const json* lights = top.find("lights")) parse_lights(*lights);
    scene_.materials.push_back(Material{});
    scene_.materials[0].name = "(default)";
    if (const json* materials = top.find("materials")) parse_materials(*materials);
    const json* objects = top.find("objects");
    if (!objects) top.fail_here("a scene needs \"objects\"");
    if (!objects->is_array()) top.fail("objects", "expected an array");
    count_primitives(*objects);
    for (std::size_t i = 0; i < objects->size(); ++i)
      parse_object(JsonObject((*objects)[i], "objects[" + std::to_string(i) + "]", file_));
    const json* animation = top.find("animation");
    bool gltf_moves = std::any_of(animated_.gltf.begin(), animated_.gltf.end(),
                                  [](const AnimatedGltf& g) { return g.clip >= 0; });
    if (animation || gltf_moves) {
      animated_.camera = doc.contains("camera") ? &doc.at("camera") : nullptr;
      animated_.lights = doc.contains("lights") ? &doc.at("lights") : nullptr;
      animated_.materials = doc.contains("materials") ? &doc.at("materials") : nullptr;
      animated_.material_index = material_index_;
      scene_.animation = parse_animation(animation, std::move(animated_), file_, base_dir_);
    }
    top.finish();
    return std::move(scene_);
  }

 private:
  void parse_lights(const json& lights) {
    if (!lights.is_array()) throw InputError(file_, "lights", "expected an array");
    scene_.lights.emplace();
    for (std::size_t i = 0; i < lights.size(); ++i) {
      Light light;
      if (parse_light(JsonObject(lights[i], "lights[" + std::to_string(i) + "]", file_), light,
                      scene_.ambient))
        scene_.lights->push_back(light);
    }
  }

  // Spec, "Additions: environment light": a map or a colour, its intensity,
  // rotation and visibility.
  Environment parse_environment(JsonObject o) {
    Environment e;
    std::optional<std::string> map = o.optional_string("map");
    if (map && o.has("color")) o.fail("color", "give \"map\" or \"color\", not both");
    if (map) {
      e.path = (base_dir_ / file_path_value(o, "map", *map)).string();
      const TextureReservation charge = [&](int w, int h, std::uint64_t n) {
        memory_.charge(n, "a " + std::to_string(w) + " x " + std::to_string(h) + " environment map",
                       e.path);
      };
      try {
        e.map =
            decode_environment_map(e.path, files_.read(e.path, e.path, kMaxImageFileBytes), charge);
      } catch (const InputError& error) {
        throw InputError(file_, "environment.map", error.what());
      }
    } else if (o.has("color")) {
      e.color = o.color("color", e.color);
    } else {
      o.fail_here("an environment needs \"map\" or \"color\"");
    }
    e.intensity = o.number("intensity", e.intensity, 0);
    e.rotation = o.number("rotation", e.rotation);
    e.visible = o.boolean("visible", e.visible);
    o.finish();
    return e;
  }

  void parse_materials(const json& value) {
    if (!value.is_object()) throw InputError(file_, "materials", "expected an object");
    for (auto it = value.begin(); it != value.end(); ++it) {
      const std::string& name = it.key();
      material_index_[name] = uint32_t(scene_.materials.size());
      scene_.materials.push_back(
          parse_material(JsonObject(it.value(), "materials." + name, file_), name, base_dir_));
      load_maps(scene_.materials.back(), file_, "materials." + name + ".");
    }
  }

  // How a map's image is decoded: sRGB colour, linear data, an MTL map_d's
  // opacity (its alpha channel, or its grey value), or a colour map's alpha
  // channel (none where it has no alpha).
  enum class MapKind { colour, data, opacity, alpha };

  // Loads the material's maps, each file once per kind for the whole scene.
  // Errors name `where` (a JSON path prefix, or the MTL material) and the image.
  void load_maps(Material& m, const std::string& file, const std::string& where) {
    // Maps the file named by path; a glTF loader's maps (no path) are kept.
    auto load_map = [&](TextureMap& map, MapKind kind, const char* key) {
      if (map.path.empty()) return;
      auto cached = textures_.find({map.path, kind});
      if (cached == textures_.end()) {
        try {
          cached =
              textures_.emplace(std::make_pair(map.path, kind), read_image(map.path, kind)).first;
        } catch (const InputError& e) {
          throw InputError(file, where + key, e.what());
        }
      }
      map.image = cached->second;
    };
    load_map(m.texture, MapKind::colour, "texture");
    load_map(m.bump, MapKind::data, "bump");
    load_map(m.normal_map, MapKind::data, "normal_map");
    load_map(m.specular_map, MapKind::colour, "specular_map");
    load_map(m.emission_map, MapKind::colour, "emission_map");
    load_map(m.occlusion_map, MapKind::data, "occlusion_map");
    load_map(m.opacity_map, MapKind::opacity, "opacity_map");
    // Spec: "opacity ... times the texture's alpha where the texture has
    // one", read only where alpha is used, through the colour map's uv.
    if (m.alpha_mode != AlphaMode::opaque && !m.opacity_map && m.opacity_map.path.empty() &&
        !m.texture.path.empty()) {
      TextureMap alpha = m.texture;
      load_map(alpha, MapKind::alpha, "texture");
      if (alpha) m.opacity_map = alpha;
    }
  }

  // An image file through the load's FileAccess, charged to the memory
  // budget from its header before it is decoded.
  std::shared_ptr<const Texture> read_image(const std::string& path, MapKind kind) {
    std::string bytes = files_.read(path, path, kMaxImageFileBytes);
    const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    const TextureReservation charge = [&](int w, int h, std::uint64_t n) {
      memory_.charge(n, "a " + std::to_string(w) + " x " + std::to_string(h) + " texture", path);
    };
    if (kind == MapKind::opacity) return load_opacity_from_memory(data, bytes.size(), path, charge);
    if (kind == MapKind::alpha) return load_alpha_from_memory(data, bytes.size(), path, charge);
    return load_texture_from_memory(data, bytes.size(), path, kind == MapKind::colour, charge);
  }

  void parse_object(JsonObject o) {
    std::optional<uint32_t> material;
    if (std::optional<std::string> name = o.optional_string("material")) {
      auto it = material_index_.find(*name);
      if (it == material_index_.end()) o.fail("material", "no material named \"" + *name + "\"");
      material = it->second;
    }
    Transform transform;
    AnimatedObject placed;
    placed.first_instance = scene_.instances.size();
    if (auto t = o.optional_object("transform")) transform = parse_transform(*t, placed);
    std::optional<std::string> mesh = o.optional_string("mesh");
    std::optional<std::string> primitive = o.optional_string("primitive");
    if (mesh) file_path_value(o, "mesh", *mesh);
    if (mesh && primitive) o.fail_here("an object has either \"mesh\" or \"primitive\", not both");
    if (!mesh && !primitive) o.fail_here("an object needs \"mesh\" or \"primitive\"");
    const json* clip = o.find("gltf_animation");
    if (clip && primitive) o.fail("gltf_animation", "only a glTF mesh has animations");
    if (primitive) {
      // Counted by count_primitives.
      auto shape = std::make_shared<const Mesh>(
          *parse_primitive(o, *primitive, [](std::size_t) { return true; }));
      add(shape, material.value_or(0), transform);
    } else {
      add_model(o, *mesh, material, transform, clip);
    }
    placed.instance_count = scene_.instances.size() - placed.first_instance;
    animated_.objects.push_back(placed);
    o.finish();
  }

  void add_model(JsonObject& o, const std::string& mesh_path, std::optional<uint32_t> material,
                 const Transform& transform, const json* clip) {
    fs::path path = base_dir_ / mesh_path;
    const bool has_extension = !lower_case_extension(path).empty();
    if (has_extension && !has_model_extension(path))
      o.fail("mesh", "unsupported format " + lower_case_extension(path) + "; illum reads " +
                         model_extension_list());
    try {
      path = files_.check(path, path.string());
    } catch (const InputError& e) {
      o.fail("mesh", e.what());
    }
    // Without an extension, the file's first bytes tell, once it may be read.
    const ModelFormat* format = find_model_format(path);
    if (!format && !has_extension)
      o.fail("mesh", "\"" + path.string() +
                         "\" has no extension and does not begin as a model does; illum reads " +
                         model_extension_list());
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) o.fail("mesh", "cannot open \"" + path.string() + "\"");
    if (fs::file_size(path, ec) > kMaxModelFileBytes)
      o.fail("mesh", "\"" + path.string() + "\" is larger than 2 GiB");
    std::string key = fs::weakly_canonical(path).string();
    auto cached = models_.find(key);
    if (cached == models_.end()) {
      LoadedModel model =
          format->load(path, path.string(),
                       {limits_.max_triangles - triangles_, files_, &memory_, limits_.threads});
      if (models_.empty()) {
        first_model_cameras_ = model.cameras;
        first_model_lights_ = model.lights;
      }
      scene_.warnings.insert(scene_.warnings.end(), model.warnings.begin(), model.warnings.end());
      Cached entry;
      uint32_t first_material = uint32_t(scene_.materials.size());
      for (Material& m : model.materials) {
        load_maps(m, path.string(), "material '" + m.name + "': ");
        scene_.materials.push_back(std::move(m));
      }
      for (LoadedModel::Part& part : model.parts)
        entry.parts.push_back({std::make_shared<const Mesh>(std::move(part.mesh)),
                               part.material < 0 ? 0u : first_material + uint32_t(part.material)});
      entry.rig = model.rig;
      cached = models_.emplace(key, std::move(entry)).first;
    }
    AnimatedGltf animated{scene_.instances.size(), cached->second.parts.size(), cached->second.rig,
                          pick_clip(o, clip, cached->second.rig.get())};
    for (const auto& part : cached->second.parts) {
      reserve(o, part.mesh->triangle_count());
      add(part.mesh, material.value_or(part.material), transform);
    }
    if (animated.rig) animated_.gltf.push_back(animated);
  }

  // `gltf_animation`: an index or a name, null for the rest pose; absent,
  // the first animation (spec, "Additions: animation").
  static int pick_clip(JsonObject& o, const json* key, const GltfRig* rig) {
    const std::size_t clips = rig ? rig->clips.size() : 0;
    if (!key) return clips > 0 ? 0 : -1;
    if (key->is_null()) return -1;
    std::string list;
    for (std::size_t i = 0; i < clips; ++i)
      list += (i ? ", " : "") + std::to_string(i) +
              (rig->clips[i].name.empty() ? "" : " \"" + rig->clips[i].name + "\"");
    std::string has = clips ? "; its animations are " + list : "; the model has no animations";
    if (key->is_number_integer()) {
      long long index = key->get<long long>();
      if (index < 0 || std::size_t(index) >= clips)
        o.fail("gltf_animation", "no animation " + std::to_string(index) + has);
      return int(index);
    }
    if (!key->is_string())
      o.fail("gltf_animation", "must be an animation's index or name, or null");
    for (std::size_t i = 0; i < clips; ++i)
      if (rig->clips[i].name == key->get<std::string>()) return int(i);
    o.fail("gltf_animation", "no animation named \"" + key->get<std::string>() + "\"" + has);
  }

  // Every primitive's triangles against the limit before any is made: each
  // may be under it and their sum far over. A malformed object is skipped
  // here, for parse_object to report.
  void count_primitives(const json& objects) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (!objects[i].is_object()) continue;
      JsonObject o(objects[i], "objects[" + std::to_string(i) + "]", file_);
      std::size_t triangles = 0;
      // A primitive's own error is raised here, before any is generated:
      // else the objects before it would be made first, however large.
      std::optional<std::string> primitive = o.optional_string("primitive");
      if (!primitive) continue;
      parse_primitive(o, *primitive, [&](std::size_t n) {
        triangles = n;
        return false;
      });
      reserve(o, triangles);
      // A grid of t triangles has about t/2 vertices, a cube 2t: t + 24 holds.
      std::uint64_t bytes = mesh_bytes_estimate(triangles + 24, triangles);
      memory_.charge(bytes, "the " + *primitive + "'s mesh", file_, o.path());
    }
  }

  // Counts an instance's triangles against the limit before they cost
  // memory: each instance is processed on its own when rendered.
  void reserve(JsonObject& o, std::size_t triangles) {
    triangles_ += triangles;
    if (triangles_ > limits_.max_triangles)
      o.fail_here("the scene has more than " + std::to_string(limits_.max_triangles) +
                  " triangles (the limit; see --max-triangles)");
  }

  void add(std::shared_ptr<const Mesh> mesh, uint32_t material, const Transform& transform) {
    const TextureMap& normal_map = scene_.materials[material].normal_map;
    if (normal_map && mesh->tangents.empty() && !mesh->uv_set(normal_map.uv_set).empty())
      mesh = with_tangents(mesh, normal_map.uv_set);
    scene_.instances.push_back({with_winding_for(std::move(mesh), transform), material, transform});
  }

  // The mesh with MikkTSpace tangents for normal maps, made once per mesh
  // (in object space, before a mirroring transform reverses its winding).
  // The entry keeps its source mesh alive: a freed source's address could
  // be given to the next primitive and find this entry.
  std::shared_ptr<const Mesh> with_tangents(const std::shared_ptr<const Mesh>& mesh, int uv_set) {
    TangentMesh& cached = tangent_meshes_[{mesh.get(), uv_set}];
    if (!cached.result) {
      cached.source = mesh;
      cached.result = std::make_shared<const Mesh>(with_generated_tangents(*mesh, uv_set));
    }
    return cached.result;
  }
  struct TangentMesh {
    std::shared_ptr<const Mesh> source, result;
  };

  struct Cached {
    struct Part {
      std::shared_ptr<const Mesh> mesh;
      uint32_t material;
    };
    std::vector<Part> parts;
    std::shared_ptr<const GltfRig> rig;
  };

  std::string file_;
  fs::path base_dir_;
  LoadLimits limits_;
  FileAccess files_;
  MemoryLedger memory_;
  std::size_t triangles_ = 0;
  Scene scene_;
  std::map<std::string, uint32_t> material_index_;
  std::map<std::string, Cached> models_;
  std::map<std::pair<std::string, MapKind>, std::shared_ptr<const Texture>> textures_;
  std::map<std::pair<const Mesh*, int>, TangentMesh> tangent_meshes_;
  AnimatedSceneParts animated_;  // what the `animation` block's tracks move

 public:
  // The first model file's own camera and lights (glTF), for a model
  // rendered on its own.
  std::vector<ModelCamera> first_model_cameras_;
  std::vector<Light> first_model_lights_;
};

}  // namespace

namespace {

// `--camera INDEX|NAME`: the file's camera of that index, else the first
// whose own name, then whose node's name, is NAME (three.js names a glTF
// camera after its node; docs/spec-notes.md, "Framing a model").
Camera pick_camera(const std::vector<ModelCamera>& cameras, const std::string& wanted,
                   const fs::path& model) {
  const ModelCamera* found = nullptr;
  bool is_index =
      !wanted.empty() && wanted.size() < 10 &&
      std::all_of(wanted.begin(), wanted.end(), [](char c) { return c >= '0' && c <= '9'; });
  for (const ModelCamera& c : cameras)
    if (is_index ? c.index == std::stoi(wanted) : c.name == wanted) found = found ? found : &c;
  for (const ModelCamera& c : cameras)
    if (!found && !is_index && c.node_name == wanted) found = &c;
  if (!found) {
    std::string list;
    for (const ModelCamera& c : cameras)
      list += (list.empty() ? "" : ", ") + std::to_string(c.index) +
              (c.name.empty() ? "" : " \"" + c.name + "\"") + " (" + c.type + ")";
    throw InputError(
        model.string(), "",
        "no camera " + (is_index ? wanted : "named \"" + wanted + "\"") +
            (cameras.empty() ? "; the model has no cameras" : "; its cameras are " + list));
  }
  if (!found->camera) throw InputError(model.string(), found->where, found->problem);
  return *found->camera;
}

// `--up z`: the world from a Z-up model's frame, (x, y, z) -> (x, z, -y), a
// quarter turn about +x with exact zeros and ones; meshes, lights and a
// picked camera turn together, so the framing sees the model upright.
void turn_z_up(Scene& scene) {
  Mat4 r;
  r(0, 0) = 1, r(1, 2) = 1, r(2, 1) = -1, r(3, 3) = 1;
  Transform turn(r);
  for (Instance& inst : scene.instances)
    inst.world_from_object = Transform(r * inst.world_from_object.matrix());
  auto point = [&](Vec3 p) { return turn.point(p); };
  auto direction = [&](Vec3 d) { return turn.vector(d); };
  if (scene.lights)
    for (Light& light : *scene.lights) light.move(point, direction);
  if (scene.camera) {
    scene.camera->position = turn.point(scene.camera->position);
    scene.camera->target = turn.point(scene.camera->target);
    scene.camera->up = turn.vector(scene.camera->up);
  }
}

}  // namespace

Camera parse_camera_block(const json& camera, const std::string& path, const std::string& file) {
  return parse_camera(JsonObject(camera, path, file));
}

bool parse_light_block(const json& light, const std::string& path, const std::string& file,
                       Light& out, Rgb& ambient) {
  return parse_light(JsonObject(light, path, file), out, ambient);
}

Material parse_material_block(const json& material, const std::string& path,
                              const std::string& file, const std::string& name,
                              const fs::path& base_dir) {
  return parse_material(JsonObject(material, path, file), name, base_dir);
}

Transform trs_transform(Vec3 translate, Vec3 rotate_degrees, Vec3 scale) {
  // Spec: T * Rz * Ry * Rx * S.
  return Transform(translation(translate) * rotation_z(rotate_degrees.z) *
                   rotation_y(rotate_degrees.y) * rotation_x(rotate_degrees.x) * scaling(scale));
}

Scene parse_scene(std::string_view json_text, const std::string& file, const fs::path& base_dir,
                  const LoadLimits& limits) {
  if (json_text.size() > kMaxSceneFileBytes)
    throw InputError(file, "", "scene file larger than 64 MiB");
  check_json_nesting(json_text, file);
  json doc;
  try {
    doc = parse_without_duplicate_keys(json_text, file);
  } catch (const json::parse_error& e) {
    std::string what = e.what();
    // nlohmann's text reads "[json.exception.parse_error.101] parse error at line 1, column 2:
    // syntax error while parsing value - invalid literal; last read: 'x'"; keep what follows the
    // location.
    std::size_t detail = what.find(": ");
    std::string reason = detail == std::string::npos ? what : what.substr(detail + 2);
    throw InputError(file, json_line_and_column(json_text, e.byte == 0 ? 0 : e.byte - 1),
                     "invalid JSON: " + reason);
  } catch (const json::out_of_range& e) {
    // A number too large for a double ("number overflow parsing '1e999'"):
    // nlohmann gives no position, so find the literal it quotes.
    std::string what = e.what();
    std::size_t open = what.find('\''), close = what.rfind('\'');
    std::string where;
    if (open != std::string::npos && close > open) {
      std::size_t at = json_text.find(what.substr(open + 1, close - open - 1));
      if (at != std::string_view::npos) where = json_line_and_column(json_text, at);
    }
    throw InputError(file, where, "invalid JSON: number out of range");
  }
  SceneParser parser(file, base_dir, limits);
  return parser.parse(doc);
}

bool is_model_file(const fs::path& path) {
  return lower_case_extension(path).empty() ? find_model_format(path) != nullptr
                                            : has_model_extension(path);
}

Scene model_scene(const fs::path& model, const LoadLimits& limits, const ModelView& view) {
  json doc = {{"format", "illum/1"}, {"objects", {{{"mesh", model.filename().string()}}}}};
  SceneParser parser(model.string(), model.parent_path(), limits);
  Scene scene = parser.parse(doc);
  scene.framing = view.framing;
  // Spec, "Additions: framing a model": the file's camera only when asked for.
  if (view.camera) scene.camera = pick_camera(parser.first_model_cameras_, *view.camera, model);
  if (!parser.first_model_lights_.empty()) scene.lights = parser.first_model_lights_;
  if (view.z_up) turn_z_up(scene);
  return scene;
}

Scene load_scene_or_model(const fs::path& path, const LoadLimits& limits, const ModelView& view) {
  if (is_model_file(path)) return model_scene(path, limits, view);
  std::string ext = lower_case_extension(path);
  if (ext.empty() || ext == ".json") return load_scene_file(path, limits);
  // Files that a scene or a model uses, given in its place by mistake.
  static const std::map<std::string, std::string> kNotAScene = {
      {".mtl", "an OBJ material library, not a scene; give the .obj that uses it"},
      {".bin", "a glTF buffer, not a scene; give the .gltf that uses it"},
      {".png", "an image, not a scene"},
      {".jpg", "an image, not a scene"},
      {".jpeg", "an image, not a scene"},
      {".hdr", "an image, not a scene"},
  };
  auto known = kNotAScene.find(ext);
  throw InputError(
      path.string(), "",
      known != kNotAScene.end()
          ? known->second
          : "unsupported format " + ext + "; illum reads .json, " + model_extension_list());
}

Scene load_scene_file(const fs::path& path, const LoadLimits& limits) {
  std::string name = path.string();
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw InputError(name, "", "is a folder, not a scene file");
  // Pipes are scenes too: `illum render /dev/stdin`, `<(...)` (but not
  // under --confine: they resolve to no folder).
  std::string text =
      FileAccess(limits.confine_to).read(path, name, kMaxSceneFileBytes, Pipes::allow);
  return parse_scene(text, name, path.parent_path(), limits);
}

}  // namespace illum
