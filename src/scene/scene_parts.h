// The scene file's blocks as scene_json.cpp parses them, for what parses
// them again with other values: the animation's tracks (scene/animation.h)
// patch a camera, a light or a material and read it as a scene file would.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "illum/scene.h"

namespace illum {

// `camera` at JSON path `path`, every key checked as in a scene file.
Camera parse_camera_block(const nlohmann::json& camera, const std::string& path,
                          const std::string& file);

// One entry of `lights`: false for an ambient light, whose colour is added
// to `ambient` instead of filling `light`.
bool parse_light_block(const nlohmann::json& light, const std::string& path,
                       const std::string& file, Light& out, Rgb& ambient);

// One entry of `materials`, its maps named but not loaded.
Material parse_material_block(const nlohmann::json& material, const std::string& path,
                              const std::string& file, const std::string& name,
                              const std::filesystem::path& base_dir);

// The spec's T * Rz * Ry * Rx * S, angles in degrees.
Transform trs_transform(Vec3 translate, Vec3 rotate_degrees, Vec3 scale);

}  // namespace illum
