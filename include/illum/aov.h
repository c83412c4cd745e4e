// Arbitrary output variables (spec, "Additions: outputs"): the illumination
// equation's terms one by one, and what the surface was where they were
// evaluated. Kept only when a render asks for them (RenderOptions::aovs).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "illum/image.h"

namespace illum {

enum class Aov {
  // The equation's terms, before fog and before the final clamp. For a
  // scene without fog, ambient + diffuse + specular + emission +
  // environment is the linear image at every pixel.
  ambient,      // I_a k_a (times its texel and the occlusion map)
  diffuse,      // the lights' k_d terms, times each light's lit fraction
  specular,     // the lights' k_s terms, times each light's lit fraction
  emission,     // the material's emission
  environment,  // the environment's light on surfaces, and the background
  // What the surface is, at each pixel:
  albedo,      // k_d with its texture and vertex colours
  normal,      // the shading normal, world space, facing the side lit
  depth,       // -z_eye: the distance along the camera's axis
  visibility,  // per light with a shadow map: its lit fraction
};

inline constexpr Aov kEveryAov[] = {Aov::ambient,  Aov::diffuse,     Aov::specular,
                                    Aov::emission, Aov::environment, Aov::albedo,
                                    Aov::normal,   Aov::depth,       Aov::visibility};

std::string_view aov_name(Aov aov);
std::optional<Aov> aov_from_name(std::string_view name);

// One image of an AOV; `light` is the scene's light index for visibility,
// -1 for the others.
struct AovImage {
  Aov aov = Aov::ambient;
  int light = -1;
  LinearImage image;
  // "ambient", ..., "visibility.0": the spec's OUT_STEM.NAME.EXT.
  std::string name() const;
};

// Every AOV of a frame, with what displaying them needs.
struct AovImages {
  std::vector<AovImage> images;
  // The fraction of each pixel's samples that a surface covers: the
  // background's share of a pixel is 1 - coverage.
  LinearImage coverage;
  float near = 0, far = 0;  // the camera's, for depth in an 8- or 16-bit file
};

// The spec's name of a shadow map AOV for Renderer::shadow_map_images()'
// name: "light1" -> "shadowmap.1", "light1_px" -> "shadowmap.1.+x".
std::string shadow_map_aov_name(std::string_view shadow_map_image_name);

// Whether an AOV is light (the equation's terms and the albedo: encoded as
// the image is in an integer file) or data (normal, depth, visibility:
// written as they are).
bool aov_is_light(Aov aov);

// An AOV as an integer image file shows it (spec): normal as (n + 1) / 2
// where a surface is (black where none is), depth as (z - near) / (far -
// near) (white where no surface is), the others as they are. EXR files
// take the AOV's own values.
LinearImage aov_for_display(const AovImage& aov, const AovImages& frame);

}  // namespace illum
