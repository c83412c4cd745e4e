// Light from every direction (spec, "Additions: transparency, emission,
// environment light"): a latitude-longitude radiance map, or one colour,
// that lights every surface through its irradiance (the diffuse part) and
// its reflection prefiltered by each model's lobe (the specular part).
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "illum/math.h"

namespace illum {

// An equirectangular (latitude-longitude) image of linear radiance: row 0
// is straight up (+y), the last row straight down; the centre column looks
// down -z and u grows toward +x there, as a panorama seen from inside.
struct EnvironmentMap {
  int width = 0, height = 0;
  std::vector<Rgb> radiance;  // row after row from the top
  Rgb at(int x, int y) const {
    return radiance[std::size_t(y) * std::size_t(width) + std::size_t(x)];
  }
};

struct Environment {
  // The map, or none: a uniform environment of `color`.
  std::shared_ptr<const EnvironmentMap> map;
  std::string path;  // the map's file, for messages; "sky" for the built-in one
  Rgb color{1, 1, 1};
  float intensity = 1;  // scales the radiance
  float rotation = 0;   // degrees about +y (counter-clockwise seen from above)
  // The background of the image is the environment seen through the camera
  // instead of image.background.
  bool visible = true;
};

// Reads an equirectangular map: Radiance .hdr and OpenEXR .exr as linear
// radiance, PNG and JPEG sRGB-decoded. Throws InputError naming the file.
std::shared_ptr<const EnvironmentMap> load_environment_map(const std::filesystem::path& path);

// The built-in environment `--environment sky` gives: a sky gradient over a
// ground, with the radiances documented in docs/architecture.md.
std::shared_ptr<const EnvironmentMap> sky_environment_map();
Environment sky_environment();

}  // namespace illum
