// An independent renderer of illum scenes: Mesa's OpenGL 4.5 (compatibility
// profile, llvmpipe) through OSMesa. OpenGL does the transforms, clipping,
// rasterization, interpolation and depth test; the illumination is either
// OpenGL's own fixed-function lighting or GLSL written here from the spec's
// equation. It shares with illum only the parsed scene (meshes, materials,
// lights, the resolved camera).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "illum/image.h"
#include "illum/scene.h"

namespace illum::test {

enum class GlPath {
  fixed_function,  // glLight / glMaterial / GL_SMOOTH: Gouraud with Blinn-Phong only
  glsl,            // the spec's equation in shaders, any model and shading
};

struct GlFrame {
  LinearImage color;             // linear RGB, row 0 at the top
  std::vector<uint32_t> object;  // per pixel: 1 + index of the visible instance, 0 for none
};

// Renders `scene` at width x height, one sample per pixel. Each entry of
// `shadow_views` gives a light (an index into the resolved lights) a shadow
// map drawn by OpenGL with the given clip-from-world matrix (at most two; GLSL
// Phong shading only).
// The reference's GLSL, for other programs that draw illum scenes with Mesa
// (bench/versus_llvmpipe.cpp): the spec's illumination and PCF functions
// (`illuminate(p, n, v)`, `lit_fraction(k, p)`, a global `texel`), and the
// shadow pass's depth-with-slope shaders.
struct GlslSources {
  const char* lighting;
  const char* depth_vertex;
  const char* depth_fragment;
};
GlslSources glsl_sources();
// Compiles one shader stage; throws with GLSL's log when it does not compile.
unsigned compile_shader(unsigned kind, const std::string& source);
// Sets the uniforms `lighting` reads of a material and of the lights (at
// most 8), in the program in use.
void set_material_uniforms(unsigned program, const Material& material);
void set_light_uniforms(unsigned program, const std::vector<Light>& lights);

GlFrame render_gl(const Scene& scene, int width, int height, ShadingModel shading, GlPath path,
                  const std::vector<std::pair<std::size_t, Mat4>>& shadow_views = {});

}  // namespace illum::test
