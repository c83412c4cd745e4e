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

struct osmesa_context;  // OSMesaContext, from GL/osmesa.h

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
// The reference's GLSL of the spec's illumination and PCF functions
// (`illuminate(p, n, v)`, `lit_fraction(k, p)`, a global `texel`), for other
// programs that draw illum scenes with Mesa (bench/versus_llvmpipe.cpp).
const char* lighting_glsl();
// Compiles one shader stage; throws with GLSL's log when it does not compile.
unsigned compile_shader(unsigned kind, const std::string& source);

// An OSMesa context of OpenGL 4.5 (compatibility profile) with a default
// framebuffer of `depth_bits`; throws when there is none.
osmesa_context* create_gl45_context(int depth_bits);

// A framebuffer of a `colour_format` renderbuffer (GL_RGBA32F, GL_SRGB8_ALPHA8,
// ...) and a 32-bit float depth one, width x height, left bound.
struct ColourTarget {
  unsigned framebuffer = 0, colour = 0, depth = 0;
};
ColourTarget make_colour_target(unsigned colour_format, int width, int height);
void delete_colour_target(const ColourTarget& target);

// Back faces culled unless the material is double-sided, in the shadow pass
// as in the colour pass (illum's rule, docs/spec-notes.md).
void cull_faces_as(const Material& material);

// The shadow pass's pieces: a depth texture and a slope texture of
// resolution^2 in one framebuffer; the depth-with-slope program; and the
// pass's state (that framebuffer cleared, depth test on; culling is set per
// material by cull_faces_as), with the program in use and its biases set.
struct ShadowTarget {
  unsigned depth = 0, slope = 0, framebuffer = 0;
};
ShadowTarget make_shadow_target(int resolution);
// The main pass's state on the bound framebuffer: cleared to `background`
// and depth 1, depth test GL_LESS, counter-clockwise fronts, back faces
// culled when culling is on (per material).
void begin_colour_pass(Rgb background);
unsigned link_depth_program();
void begin_shadow_pass(const ShadowTarget& target, const ShadowSettings& settings,
                       unsigned program);
// The lighting GLSL's model_kind of a reflection model and light_type of a
// light (0 directional, 1 point, 2 spot, by its OpenGL parameters; a light
// that OpenGL 1.x cannot express throws).
int model_kind(const Brdf& brdf);
int light_type(const Light& light);
// Sets the uniforms `lighting` reads of a material and of the lights (at
// most 8), in the program in use.
void set_material_uniforms(unsigned program, const Material& material);
void set_light_uniforms(unsigned program, const std::vector<Light>& lights);

// OpenGL 1.x lighting of the lights (under the current modelview matrix,
// at most 8) and of a material (Blinn-Phong or Lambert; others throw), for
// the fixed-function path.
void set_fixed_function_lights(const Scene& scene, const std::vector<Light>& lights);
void set_fixed_function_material(const Material& material);

GlFrame render_gl(const Scene& scene, int width, int height, ShadingModel shading, GlPath path,
                  const std::vector<std::pair<std::size_t, Mat4>>& shadow_views = {});

}  // namespace illum::test
