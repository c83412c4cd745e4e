// The `animation` block (spec, "Additions: animation") as loaded: tracks
// resolved to what they move, and the file's blocks they patch, so that
// scene_at_frame (illum/animation.h) parses a camera, light or material
// again as the file would with the tracks' values at t, and rebuilds an
// object's transform from its translate, rotate and scale.
#pragma once

#include <array>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "illum/scene.h"
#include "scene/gltf_animation.h"

namespace illum {

enum class Interpolation { linear, step, smooth };

// One key: its time in seconds and a value of 1 or 3 numbers.
struct AnimationKey {
  float time = 0;
  std::array<float, 3> value{};
};

// Catmull-Rom, linear or step through `keys` (increasing times) at t, the
// first value before the first key and the last after the last.
std::array<float, 3> interpolate(const std::vector<AnimationKey>& keys, Interpolation interpolation,
                                 float t);

struct AnimationTrack {
  enum class Target { camera, light, object, material };
  std::string where;  // "animation.tracks[2]", for messages
  Target target = Target::camera;
  int index = 0;    // the light, object or material
  std::string key;  // "position", "intensity", "translate", "kd", ...
  int components = 3;
  Interpolation interpolation = Interpolation::linear;
  std::vector<AnimationKey> keys;
};

// A scene file's object: the instances it made (a model file makes one per
// part) and its transform's parts.
struct AnimatedObject {
  std::size_t first_instance = 0, instance_count = 0;
  Vec3 translate{0, 0, 0}, rotate{0, 0, 0}, scale{1, 1, 1};
};

// A scene file's object whose glTF model animates: its instances (one per
// part of the model, in order) and the animation it plays (-1: none, the
// rest pose).
struct AnimatedGltf {
  std::size_t first_instance = 0, instance_count = 0;
  std::shared_ptr<const GltfRig> rig;
  int clip = -1;
};

class Animation {
 public:
  int frames = 1;
  float fps = 30;
  bool frames_from_gltf = false;  // no `animation` block: as long as the glTF clips
  std::vector<AnimationTrack> tracks;
  std::string file;
  std::filesystem::path base_dir;
  // What the tracks patch: the file's blocks, as written.
  nlohmann::json camera;          // null: framed from the bounding box
  nlohmann::json lights;          // the `lights` array
  Rgb ambient{0.1f, 0.1f, 0.1f};  // the top-level `ambient`, before ambient lights
  std::vector<AnimatedObject> objects;
  std::map<std::string, nlohmann::json> materials;  // by name
  std::map<std::string, uint32_t> material_index;   // into Scene::materials
  std::vector<AnimatedGltf> gltf;

  bool moves(AnimationTrack::Target target) const {
    for (const AnimationTrack& t : tracks)
      if (t.target == target) return true;
    return false;
  }
};

// What parse_animation needs to know of the rest of the scene file.
struct AnimatedSceneParts {
  const nlohmann::json* camera = nullptr;
  const nlohmann::json* lights = nullptr;
  Rgb ambient;
  std::vector<AnimatedObject> objects;
  const nlohmann::json* materials = nullptr;
  std::map<std::string, uint32_t> material_index;
  std::vector<AnimatedGltf> gltf;
};

// The `animation` block at JSON path "animation": every track's target
// and every key's shape and value checked against the scene (an error
// names the track: "animation.tracks[2].target: no light 3"). Without a
// block (null), the glTF models' animations at 30 fps, as many frames as
// the longest lasts.
std::shared_ptr<const Animation> parse_animation(const nlohmann::json* block,
                                                 AnimatedSceneParts parts, const std::string& file,
                                                 const std::filesystem::path& base_dir);

}  // namespace illum
