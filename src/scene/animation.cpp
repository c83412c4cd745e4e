// The `animation` block (spec, "Additions: animation"): parsing its tracks
// against the scene, and evaluating them into the scene of one frame.
#include "scene/animation.h"

#include <algorithm>
#include <cmath>

#include "illum/animation.h"
#include "illum/error.h"
#include "scene/json_object.h"
#include "scene/scene_parts.h"

namespace illum {

namespace {

using nlohmann::json;

constexpr int kMaxFrames = 10'000'000;

const char* const kTargetList =
    "camera.position, camera.target, camera.up, camera.fov_y, lights[i].position, "
    "lights[i].direction, lights[i].intensity, lights[i].color, "
    "objects[i].transform.translate, .rotate, .scale, materials.NAME.KEY";

// A material's keys that a track may move: its colours and its numbers.
const char* const kMaterialColourKeys[] = {"ka", "kd", "ks", "base_color", "emission", "color"};
const char* const kMaterialNumberKeys[] = {"shininess",         "roughness", "metallic",
                                           "bump_scale",        "opacity",   "alpha_cutoff",
                                           "occlusion_strength"};

// An InputError's text without its "file: " prefix, to be said again at
// another place of the same file.
std::string without_file(const InputError& e, const std::string& file) {
  std::string what = e.what();
  if (what.rfind(file + ": ", 0) == 0) what.erase(0, file.size() + 2);
  return what;
}

// "lights[3]" -> 3 read after `prefix`, with `rest` what follows "]";
// false when the text is not so.
bool indexed(const std::string& target, const std::string& prefix, int& index, std::string& rest) {
  if (target.rfind(prefix + "[", 0) != 0) return false;
  std::size_t open = prefix.size() + 1, close = target.find(']', open);
  if (close == std::string::npos || close == open || close - open > 9) return false;
  index = 0;
  for (std::size_t i = open; i < close; ++i) {
    if (target[i] < '0' || target[i] > '9') return false;
    index = index * 10 + (target[i] - '0');
  }
  rest = target.substr(close + 1);
  return true;
}

bool one_of(const std::string& key, std::initializer_list<const char*> keys) {
  return std::any_of(keys.begin(), keys.end(), [&](const char* k) { return key == k; });
}

json value_json(const AnimationTrack& track, const std::array<float, 3>& v) {
  if (track.components == 1) return v[0];
  return json::array({v[0], v[1], v[2]});
}

class TrackParser {
 public:
  TrackParser(const AnimatedSceneParts& parts, const Animation& animation)
      : parts_(parts), animation_(animation) {}

  AnimationTrack parse(JsonObject o) {
    AnimationTrack track;
    track.where = o.path();
    std::optional<std::string> target = o.optional_string("target");
    if (!target) o.fail_here("a track needs a \"target\"");
    resolve(o, *target, track);
    std::string interpolation = o.string("interpolation", "linear");
    if (interpolation == "linear") {
      track.interpolation = Interpolation::linear;
    } else if (interpolation == "step") {
      track.interpolation = Interpolation::step;
    } else if (interpolation == "smooth") {
      track.interpolation = Interpolation::smooth;
    } else {
      o.fail("interpolation", "must be \"linear\", \"step\" or \"smooth\"");
    }
    const json* keys = o.find("keys");
    if (!keys || !keys->is_array() || keys->empty())
      o.fail(keys ? "keys" : "target", "a track needs \"keys\", a non-empty array");
    for (std::size_t k = 0; k < keys->size(); ++k)
      track.keys.push_back(
          parse_key((*keys)[k], track, o.path_of("keys") + "[" + std::to_string(k) + "]"));
    o.finish();
    return track;
  }

 private:
  [[noreturn]] void fail_target(const JsonObject& o, const std::string& message) const {
    o.fail("target", message);
  }

  void resolve(const JsonObject& o, const std::string& target, AnimationTrack& track) const {
    int index = 0;
    std::string rest;
    if (target.rfind("camera.", 0) == 0) {
      track.target = AnimationTrack::Target::camera;
      track.key = target.substr(7);
      if (!one_of(track.key, {"position", "target", "up", "fov_y"}))
        fail_target(o, "the camera has no animated key \"" + track.key +
                           "\" (position, target, up, fov_y)");
      track.components = track.key == "fov_y" ? 1 : 3;
    } else if (indexed(target, "lights", index, rest)) {
      std::size_t count = parts_.lights && parts_.lights->is_array() ? parts_.lights->size() : 0;
      if (std::size_t(index) >= count) fail_target(o, "no light " + std::to_string(index));
      if (rest.empty() || rest[0] != '.' ||
          !one_of(rest.substr(1), {"position", "direction", "intensity", "color"}))
        fail_target(o, "a light's animated keys are position, direction, intensity and color");
      track.target = AnimationTrack::Target::light;
      track.key = rest.substr(1);
      track.components = track.key == "intensity" ? 1 : 3;
    } else if (indexed(target, "objects", index, rest)) {
      if (std::size_t(index) >= parts_.objects.size())
        fail_target(o, "no object " + std::to_string(index));
      if (!one_of(rest, {".transform.translate", ".transform.rotate", ".transform.scale"}))
        fail_target(o, "an object's animated keys are transform.translate, .rotate and .scale");
      track.target = AnimationTrack::Target::object;
      track.key = rest.substr(11);
    } else if (target.rfind("materials.", 0) == 0 && target.rfind('.') > 10) {
      std::size_t dot = target.rfind('.');
      std::string name = target.substr(10, dot - 10);
      track.key = target.substr(dot + 1);
      auto material = parts_.material_index.find(name);
      if (material == parts_.material_index.end())
        fail_target(o, "no material named \"" + name + "\"");
      bool colour = std::any_of(std::begin(kMaterialColourKeys), std::end(kMaterialColourKeys),
                                [&](const char* k) { return track.key == k; });
      bool number = std::any_of(std::begin(kMaterialNumberKeys), std::end(kMaterialNumberKeys),
                                [&](const char* k) { return track.key == k; });
      if (!colour && !number)
        fail_target(o, "\"" + track.key + "\" is not a numeric or colour key of a material");
      track.target = AnimationTrack::Target::material;
      track.index = int(material->second);
      track.components = colour ? 3 : 1;
      return;
    } else {
      fail_target(o, "unknown target \"" + target + "\" (" + kTargetList + ")");
    }
    track.index = index;
  }

  AnimationKey parse_key(const json& key, const AnimationTrack& track,
                         const std::string& path) const {
    const std::string& file = animation_.file;
    if (!key.is_array() || key.size() != 2)
      throw InputError(file, path, "a key is [time in seconds, value]");
    AnimationKey k;
    k.time = finite_number(key[0], path + "[0]", file);
    if (!track.keys.empty() && !(k.time > track.keys.back().time))
      throw InputError(file, path + "[0]", "key times must increase");
    const json& v = key[1];
    std::string value_path = path + "[1]";
    bool scale = track.target == AnimationTrack::Target::object && track.key == "scale";
    if (track.components == 1 || (scale && v.is_number())) {
      if (!v.is_number())
        throw InputError(file, value_path, track.key + " takes a number, not " + v.dump());
      float x = finite_number(v, value_path, file);
      k.value = {x, x, x};
    } else {
      if (!v.is_array() || v.size() != 3)
        throw InputError(file, value_path, track.key + " takes 3 numbers, not " + v.dump());
      Vec3 x = vec3_value(v, value_path, file);
      k.value = {x.x, x.y, x.z};
    }
    check_value(track, k.value, value_path);
    return k;
  }

  // The key's value read where the track puts it, as the file would be.
  void check_value(const AnimationTrack& track, const std::array<float, 3>& v,
                   const std::string& path) const {
    const std::string& file = animation_.file;
    if (track.target == AnimationTrack::Target::camera && track.key == "fov_y" &&
        !(v[0] > 0 && v[0] < 180))
      throw InputError(file, path, "fov_y must be in (0, 180)");
    if (track.target == AnimationTrack::Target::object && track.key == "scale")
      check_scale(track, v, path);
    try {
      if (track.target == AnimationTrack::Target::light) {
        json light = (*parts_.lights)[std::size_t(track.index)];
        light[track.key] = value_json(track, v);
        Light out;
        Rgb ambient;
        parse_light_block(light, "lights[" + std::to_string(track.index) + "]", file, out, ambient);
      }
      if (track.target == AnimationTrack::Target::material) check_material(track, v);
    } catch (const InputError& e) {
      throw InputError(file, path, without_file(e, file));
    }
  }

  void check_scale(const AnimationTrack& track, const std::array<float, 3>& v,
                   const std::string& path) const {
    const AnimatedObject& object = parts_.objects[std::size_t(track.index)];
    if (v[0] == 0 || v[1] == 0 || v[2] == 0)
      throw InputError(animation_.file, path, "scale must not be zero");
    // A mirroring scale reverses the mesh's winding, which is made once.
    bool mirrors = v[0] * v[1] * v[2] < 0;
    bool base_mirrors = object.scale.x * object.scale.y * object.scale.z < 0;
    if (mirrors != base_mirrors)
      throw InputError(animation_.file, path,
                       "scale must mirror as the object's own transform does, or not");
  }

  void check_material(const AnimationTrack& track, const std::array<float, 3>& v) const {
    std::string name;
    for (const auto& [n, i] : parts_.material_index)
      if (int(i) == track.index) name = n;
    json material = parts_.materials->at(name);
    material[track.key] = value_json(track, v);
    parse_material_block(material, "materials." + name, animation_.file, name, animation_.base_dir);
  }

  const AnimatedSceneParts& parts_;
  const Animation& animation_;
};

// Catmull-Rom's tangent at key i over non-uniform times: the finite
// difference of its neighbours, one-sided at the ends (spec; the
// finite-difference form of Catmull and Rom 1974, as in e.g. Wikipedia's
// "Cubic Hermite spline", "Catmull-Rom spline").
double tangent(const std::vector<AnimationKey>& keys, std::size_t i, int c) {
  std::size_t lo = i == 0 ? 0 : i - 1, hi = std::min(i + 1, keys.size() - 1);
  return (double(keys[hi].value[std::size_t(c)]) - double(keys[lo].value[std::size_t(c)])) /
         (double(keys[hi].time) - double(keys[lo].time));
}

void apply_camera(const Scene& scene, const Animation& a, float t, Scene& out) {
  json camera = a.camera;
  if (camera.is_null()) {
    Camera c = resolve_camera(scene, scene.image.width, scene.image.height);
    camera = {{"position", {c.position.x, c.position.y, c.position.z}},
              {"target", {c.target.x, c.target.y, c.target.z}},
              {"up", {c.up.x, c.up.y, c.up.z}},
              {"fov_y", c.fov_y},
              {"near", c.near},
              {"far", c.far}};
  }
  for (const AnimationTrack& track : a.tracks)
    if (track.target == AnimationTrack::Target::camera)
      camera[track.key] = value_json(track, interpolate(track.keys, track.interpolation, t));
  out.camera = parse_camera_block(camera, "camera", a.file);
}

void apply_lights(const Animation& a, float t, Scene& out) {
  json lights = a.lights;
  for (const AnimationTrack& track : a.tracks)
    if (track.target == AnimationTrack::Target::light)
      lights[std::size_t(track.index)][track.key] =
          value_json(track, interpolate(track.keys, track.interpolation, t));
  out.ambient = a.ambient;
  out.lights.emplace();
  for (std::size_t i = 0; i < lights.size(); ++i) {
    Light light;
    if (parse_light_block(lights[i], "lights[" + std::to_string(i) + "]", a.file, light,
                          out.ambient))
      out.lights->push_back(light);
  }
}

void apply_objects(const Animation& a, float t, Scene& out) {
  std::vector<AnimatedObject> objects = a.objects;
  std::vector<bool> moved(objects.size(), false);
  for (const AnimationTrack& track : a.tracks) {
    if (track.target != AnimationTrack::Target::object) continue;
    std::array<float, 3> v = interpolate(track.keys, track.interpolation, t);
    AnimatedObject& o = objects[std::size_t(track.index)];
    Vec3& part = track.key == "translate" ? o.translate
                 : track.key == "rotate"  ? o.rotate
                                          : o.scale;
    part = {v[0], v[1], v[2]};
    moved[std::size_t(track.index)] = true;
  }
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (!moved[i]) continue;
    const AnimatedObject& o = objects[i];
    Transform transform = trs_transform(o.translate, o.rotate, o.scale);
    for (std::size_t k = 0; k < o.instance_count; ++k)
      out.instances[o.first_instance + k].world_from_object = transform;
  }
}

void apply_materials(const Animation& a, float t, Scene& out) {
  for (const auto& [name, block] : a.materials) {
    uint32_t index = a.material_index.at(name);
    json patched = block;
    bool moved = false;
    for (const AnimationTrack& track : a.tracks)
      if (track.target == AnimationTrack::Target::material && track.index == int(index)) {
        patched[track.key] = value_json(track, interpolate(track.keys, track.interpolation, t));
        moved = true;
      }
    if (!moved) continue;
    Material m = parse_material_block(patched, "materials." + name, a.file, name, a.base_dir);
    // The maps were loaded with the scene: the frame shares them.
    const Material& loaded = out.materials[index];
    for (auto map : {&Material::texture, &Material::bump, &Material::normal_map,
                     &Material::specular_map, &Material::metallic_roughness,
                     &Material::emission_map, &Material::occlusion_map, &Material::opacity_map})
      m.*map = loaded.*map;
    out.materials[index] = std::move(m);
  }
}

// Each glTF model posed at t: a rigid part moved with its node, a skinned
// or morphed one given its deformed mesh.
void apply_gltf(const Animation& a, float t, Scene& out) {
  for (const AnimatedGltf& g : a.gltf) {
    if (g.clip < 0) continue;
    GltfPose pose_at_t = pose(*g.rig, &g.rig->clips[std::size_t(g.clip)], t);
    for (std::size_t k = 0; k < g.instance_count && k < g.rig->parts.size(); ++k) {
      Instance& instance = out.instances[g.first_instance + k];
      PosedPart posed = pose_part(*g.rig, k, pose_at_t, instance.mesh);
      if (posed.mesh)
        instance.mesh = std::move(posed.mesh);
      else
        instance.world_from_object = Transform(instance.world_from_object.matrix() * posed.moved);
    }
  }
}

// Spec: as many frames as the longest glTF animation lasts, at least 1.
int gltf_frames(const Animation& a) {
  float longest = 0;
  for (const AnimatedGltf& g : a.gltf)
    if (g.clip >= 0) longest = std::max(longest, g.rig->clips[std::size_t(g.clip)].duration);
  return std::clamp(int(std::ceil(double(longest) * a.fps - 1e-6)), 1, kMaxFrames);
}

}  // namespace

std::array<float, 3> interpolate(const std::vector<AnimationKey>& keys, Interpolation interpolation,
                                 float t) {
  if (t <= keys.front().time) return keys.front().value;
  if (t >= keys.back().time) return keys.back().value;
  auto after = std::upper_bound(keys.begin(), keys.end(), t,
                                [](float time, const AnimationKey& k) { return time < k.time; });
  std::size_t i = std::size_t(after - keys.begin()) - 1;
  const AnimationKey &k0 = keys[i], &k1 = keys[i + 1];
  if (interpolation == Interpolation::step) return k0.value;
  double dt = double(k1.time) - double(k0.time);
  double s = (double(t) - double(k0.time)) / dt;
  std::array<float, 3> v{};
  for (int c = 0; c < 3; ++c) {
    double p0 = k0.value[std::size_t(c)], p1 = k1.value[std::size_t(c)];
    if (interpolation == Interpolation::linear) {
      v[std::size_t(c)] = float(p0 + (p1 - p0) * s);
      continue;
    }
    // The cubic Hermite basis (h00, h10, h01, h11) with the tangents
    // scaled to the segment's length.
    double s2 = s * s, s3 = s2 * s;
    double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
    v[std::size_t(c)] = float(h00 * p0 + h10 * dt * tangent(keys, i, c) + h01 * p1 +
                              h11 * dt * tangent(keys, i + 1, c));
  }
  return v;
}

std::shared_ptr<const Animation> parse_animation(const json* block, AnimatedSceneParts parts,
                                                 const std::string& file,
                                                 const std::filesystem::path& base_dir) {
  auto animation = std::make_shared<Animation>();
  Animation& a = *animation;
  a.file = file;
  a.base_dir = base_dir;
  a.gltf = parts.gltf;
  if (!block) {
    a.frames_from_gltf = true;
    a.frames = gltf_frames(a);
    a.objects = std::move(parts.objects);
    return animation;
  }
  JsonObject o(*block, "animation", file);
  a.frames = o.integer("frames", 1, 1, kMaxFrames);
  a.fps = o.number("fps", 30, 0, 1000);
  if (!(a.fps > 0)) o.fail("fps", "must be > 0");
  const json* tracks = o.find("tracks");
  if (tracks && !tracks->is_array()) o.fail("tracks", "expected an array");
  TrackParser parser(parts, a);
  for (std::size_t i = 0; tracks && i < tracks->size(); ++i)
    a.tracks.push_back(parser.parse(
        JsonObject((*tracks)[i], o.path_of("tracks") + "[" + std::to_string(i) + "]", file)));
  o.finish();
  if (parts.camera) a.camera = *parts.camera;
  if (parts.lights) a.lights = *parts.lights;
  a.ambient = parts.ambient;
  a.objects = std::move(parts.objects);
  for (const AnimationTrack& track : a.tracks) {
    if (track.target != AnimationTrack::Target::material) continue;
    for (const auto& [name, index] : parts.material_index)
      if (int(index) == track.index) {
        a.materials[name] = parts.materials->at(name);
        a.material_index[name] = index;
      }
  }
  return animation;
}

int frame_count(const Scene& scene) {
  return scene.animation ? scene.animation->frames : 1;
}

float frames_per_second(const Scene& scene) {
  return scene.animation ? scene.animation->fps : 30.0f;
}

Scene scene_at_frame(const Scene& scene, int frame) {
  if (!scene.animation) return scene;
  const Animation& a = *scene.animation;
  const float t = float(double(frame) / double(a.fps));
  Scene out = scene;
  try {
    if (a.moves(AnimationTrack::Target::camera)) apply_camera(scene, a, t, out);
    if (a.moves(AnimationTrack::Target::light)) apply_lights(a, t, out);
    if (a.moves(AnimationTrack::Target::object)) apply_objects(a, t, out);
    if (a.moves(AnimationTrack::Target::material)) apply_materials(a, t, out);
    apply_gltf(a, t, out);
  } catch (const InputError& e) {
    char at[64];
    std::snprintf(at, sizeof at, "at frame %d (t = %g s): ", frame, double(t));
    throw InputError(a.file, "animation", at + without_file(e, a.file));
  }
  return out;
}

Scene with_frame_rate(const Scene& scene, float fps) {
  if (!scene.animation) return scene;
  auto animation = std::make_shared<Animation>(*scene.animation);
  animation->fps = fps;
  if (animation->frames_from_gltf) animation->frames = gltf_frames(*animation);
  Scene out = scene;
  out.animation = std::move(animation);
  return out;
}

Scene turntable_frame(const Scene& scene, int frame, int frames) {
  Scene out = scene;
  out.framing.azimuth = scene.framing.azimuth + 360.0f * float(frame) / float(frames);
  return out;
}

}  // namespace illum
