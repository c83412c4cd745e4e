// The illumination of one material under a scene's lights as GLSL with
// every light written out and every constant baked in: the program a user
// would write for llvmpipe by hand, so that LLVM sees straight-line code
// with no uniform arrays, loops or branches on the model or light type.
#pragma once

#include <string>
#include <vector>

#include "illum/light.h"
#include "illum/scene.h"

namespace illum::bench {

// A shadow map the GLSL reads for light `light` (an index into the lights):
// the samplers and matrix are the uniforms shadow_map[k], shadow_slope[k]
// and shadow_matrix[k], k the position in the list.
struct ShadowLookup {
  std::size_t light;
  int radius;  // PCF half-width in texels, 0 for one compare
  int resolution;
};

// Defines `vec3 texel` (the colour map's texel, 1 until set) and
// `vec3 illuminate(vec3 p, vec3 n, vec3 v)`, the spec's equation as
// tests/gl_reference.cpp's lighting_glsl() computes it. Throws for a model
// it does not write out (Cook-Torrance) or a light without OpenGL terms.
std::string unrolled_lighting_glsl(const Material& material, const std::vector<Light>& lights,
                                   Rgb ambient, const std::vector<ShadowLookup>& shadows = {});

// A float as a GLSL literal that reads back to the same float.
std::string glsl_float(float value);
std::string glsl_vec3(Vec3 value);

}  // namespace illum::bench
