// One scene rendered by illum and by Mesa's llvmpipe (through OSMesa) in the
// same process, on the same cores, with the same thread count: issue 7's
// side-by-side measure. Each renderer draws a warm-up frame and then N timed
// frames, one frame of each in turn (illum: every pass of Renderer::render;
// llvmpipe: the shadow pass, the main pass and glFinish, with the geometry
// in buffer objects uploaded once). The two final images are compared away from silhouettes, where
// a pixel's colour depends on which of two surfaces a rasterizer picks.
//
// llvmpipe gets the fastest of several programs for each scene, all timed
// in the same run, frames alternating: the reference's GLSL
// (tests/gl_reference.cpp, written from the spec) with its uniforms baked
// in as constants; GLSL with every light written out and every constant
// baked (bench/unrolled_glsl.h); and OpenGL 1.x fixed-function lighting
// where the scene allows it. Each must agree with illum's image; the
// fastest that agrees is the yardstick (issue 17). Gouraud lighting is in
// the vertex shader; colour and texture targets are 8-bit sRGB where
// illum's output is sRGB.
#define GL_GLEXT_PROTOTYPES
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "../tests/gl_reference.h"
#include "illum/error.h"
#include "illum/render.h"
#include "illum/scene_loader.h"
#include "minimal_gouraud.h"
#include "render/frame.h"
#include "shadow/shadow_map.h"
#include "unrolled_glsl.h"

namespace illum {
namespace {

using Clock = std::chrono::steady_clock;

double milliseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
}

// Replaces the one declaration `from` in `source` by `to`: the uniforms that
// select code paths become constants.
void bake(std::string& source, const std::string& from, const std::string& to) {
  std::size_t at = source.find(from);
  if (at == std::string::npos) throw std::runtime_error("GLSL has no '" + from + "'");
  source.replace(at, from.size(), to);
}

std::string int_array(const std::vector<int>& values) {
  std::string s = "int[8](";
  for (int i = 0; i < 8; ++i)
    s += (i ? "," : "") + std::to_string(i < int(values.size()) ? values[std::size_t(i)] : -1);
  return s + ")";
}

GLuint link(const std::string& vertex, const std::string& fragment) {
  GLuint p = glCreateProgram();
  glAttachShader(p, test::compile_shader(GL_VERTEX_SHADER, vertex));
  glAttachShader(p, test::compile_shader(GL_FRAGMENT_SHADER, fragment));
  glBindAttribLocation(p, 0, "position");
  glBindAttribLocation(p, 1, "normal");
  glBindAttribLocation(p, 2, "uv");
  glBindAttribLocation(p, 3, "tangent");
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("GLSL program does not link");
  return p;
}

const char* kVertex = R"glsl(
uniform mat4 model, clip_from_world;
uniform mat3 normal_matrix;  // transpose(inverse(mat3(model))), once per draw
in vec3 position, normal;
in vec2 uv;
in vec4 tangent;
out vec3 p, n, lit;
out vec2 t;
out vec4 tan4;
void main() {
  p = (model * vec4(position, 1.0)).xyz;
  n = normalize(normal_matrix * normal);
  t = uv;
  tan4 = vec4(mat3(model) * tangent.xyz, tangent.w);
  if (shading == 1) lit = clamp(illuminate(p, n, normalize(eye - p)), 0.0, 1.0);
  gl_Position = clip_from_world * vec4(p, 1.0);
}
)glsl";

const char* kFragment = R"glsl(
uniform sampler2D color_map, normal_map;  // rows uploaded top first: t = 1 - v
in vec3 p, n, lit;
in vec2 t;
in vec4 tan4;
out vec4 color;
void main() {
  vec3 c = lit;
  if (shading == 2) {
    vec3 nn = normalize(n);
    if (!gl_FrontFacing) nn = -nn;
    vec2 st = vec2(t.x, 1.0 - t.y);
    if (HAS_COLOR_MAP) texel = texture(color_map, st).rgb;
    if (HAS_NORMAL_MAP) {
      // glTF 2.0 3.9.3, the tangent made orthogonal to the normal.
      vec3 ta = normalize(tan4.xyz - nn * dot(nn, tan4.xyz));
      vec3 ba = cross(nn, ta) * tan4.w;
      vec3 m = texture(normal_map, st).rgb * 2.0 - 1.0;
      nn = normalize(ta * m.x + ba * m.y + nn * m.z);
    }
    c = illuminate(p, nn, normalize(eye - p));
  }
  color = vec4(c, 1.0);
}
)glsl";

// The programs llvmpipe is given.
enum class Choice { baked_reference, unrolled, fixed_function };

const char* choice_name(Choice c) {
  return c == Choice::baked_reference ? "baked-reference"
         : c == Choice::unrolled      ? "unrolled-glsl"
                                      : "fixed-function";
}

// llvmpipe's side: a context, the scene's meshes in buffer objects, the
// shadow map and colour targets, and the programs, all made once.
class LlvmpipeScene {
 public:
  LlvmpipeScene(const Scene& scene, int width, int height) : scene_(scene) {
    context_ = test::create_gl45_context(0);
    window_.resize(4);
    if (!OSMesaMakeCurrent(context_, window_.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("OSMesaMakeCurrent failed");
    width_ = width;
    height_ = height;
    frame_ = make_frame(scene, width, height, 1, scene.shading);
    if (scene.image.samples > 1)
      throw std::runtime_error("the comparison takes 1 sample per pixel");
    if (scene.fog.mode != FogMode::none) throw std::runtime_error("the comparison draws no fog");
    make_targets();
    make_shadow_maps();
    upload_meshes();
    make_choices();
  }
  ~LlvmpipeScene() { OSMesaDestroyContext(context_); }

  const std::vector<Choice>& choices() const { return choices_; }
  const Frame& frame() const { return frame_; }

  // One frame of choice k: the shadow maps, the main pass, glFinish.
  void draw(std::size_t k) {
    for (std::size_t s = 0; s < shadows_.size(); ++s) draw_shadow_map(s);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glViewport(0, 0, width_, height_);
    if (scene_.image.encoding == Encoding::srgb) glEnable(GL_FRAMEBUFFER_SRGB);
    test::begin_colour_pass(scene_.image.background);
    if (choices_[k] == Choice::fixed_function)
      draw_fixed_function();
    else
      draw_glsl(programs_[k]);
    glFinish();
  }

  // The image of the last frame drawn into `framebuffer` (0: the scene's own).
  LinearImage read_back(unsigned framebuffer = 0) const {
    std::vector<unsigned char> rgba(std::size_t(width_) * std::size_t(height_) * 4);
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer ? framebuffer : framebuffer_);
    glReadPixels(0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    LinearImage image;
    image.width = width_;
    image.height = height_;
    image.pixels.resize(std::size_t(width_) * std::size_t(height_));
    const bool srgb = scene_.image.encoding == Encoding::srgb;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const unsigned char* px =
            &rgba[(std::size_t(height_ - 1 - y) * std::size_t(width_) + std::size_t(x)) * 4];
        auto decode = [&](unsigned char c) {
          float v = float(c) / 255;
          return srgb ? linear_from_srgb(v) : v;
        };
        image.pixels[std::size_t(y) * std::size_t(width_) + std::size_t(x)] = {
            decode(px[0]), decode(px[1]), decode(px[2])};
      }
    return image;
  }

  // Per pixel, whether it lies within a pixel of a depth discontinuity or of
  // the background (a silhouette), from the main pass's depth buffer.
  std::vector<bool> silhouettes() const {
    std::vector<float> depth(std::size_t(width_) * std::size_t(height_));
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
    glReadPixels(0, 0, width_, height_, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
    // Window depth back to eye distance (glFrustum's depth mapping).
    const double n = frame_.camera.near, f = frame_.camera.far;
    auto eye_depth = [&](int x, int y) {
      double z = depth[std::size_t(height_ - 1 - y) * std::size_t(width_) + std::size_t(x)];
      return z >= 1 ? 1e30 : 2 * n * f / (f + n - (2 * z - 1) * (f - n));
    };
    std::vector<bool> out(depth.size(), false);
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        double lo = 1e31, hi = 0;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            int u = std::clamp(x + dx, 0, width_ - 1), v = std::clamp(y + dy, 0, height_ - 1);
            double d = eye_depth(u, v);
            lo = std::min(lo, d);
            hi = std::max(hi, d);
          }
        out[std::size_t(y) * std::size_t(width_) + std::size_t(x)] = hi > lo * 1.02;
      }
    return out;
  }

 private:
  struct Program {
    GLuint id = 0;
    GLuint color_map = 0, normal_map = 0;
  };
  struct MeshBuffers {
    GLuint array = 0;
    GLuint fixed_array = 0;  // the same buffers as glVertexPointer and glNormalPointer
    GLuint buffers[5] = {};
  };
  struct Shadow {
    std::size_t light;
    Mat4 clip_from_world;
    ShadowSettings settings;
    test::ShadowTarget target;
  };

  void make_targets() {
    const bool srgb = scene_.image.encoding == Encoding::srgb;
    framebuffer_ =
        test::make_colour_target(srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, width_, height_).framebuffer;
    glDisable(GL_DITHER);
  }

  // The light projections illum fits (the conformance test's approach): the
  // maps themselves are drawn by OpenGL every frame.
  void make_shadow_maps() {
    for (std::size_t l = 0; l < frame_.lights.size(); ++l) {
      if (!frame_.lights[l].shadow) continue;
      std::vector<Mat4> views =
          shadow_projections(frame_.lights[l], scene_, scene_.world_bounds(), frame_, nullptr);
      if (views.size() != 1 || shadows_.size() == 2)
        throw std::runtime_error("the comparison draws at most two one-view shadow maps");
      shadows_.push_back({l, views[0], *frame_.lights[l].shadow,
                          test::make_shadow_target(frame_.lights[l].shadow->resolution)});
    }
    if (!shadows_.empty()) depth_program_ = test::link_depth_program();
  }

  void draw_shadow_map(std::size_t k) {
    const Shadow& s = shadows_[k];
    test::begin_shadow_pass(s.target, s.settings, depth_program_);
    for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
      const Instance& inst = scene_.instances[i];
      test::cull_faces_as(scene_.materials[inst.material]);
      Mat4 m = s.clip_from_world * inst.world_from_object.matrix();
      glUniformMatrix4fv(glGetUniformLocation(depth_program_, "light_from_object"), 1, GL_FALSE,
                         &m.m[0][0]);
      glBindVertexArray(meshes_[i].array);
      glDrawElements(GL_TRIANGLES, GLsizei(inst.mesh->indices.size()), GL_UNSIGNED_INT, nullptr);
    }
  }

  GLuint upload_texture(const TextureMap& map, bool colour) {
    if (!map) return 0;
    const Texture::Level& level = map.image->levels()[0];
    const std::size_t count = std::size_t(level.width) * std::size_t(level.height);
    std::vector<unsigned char> bytes(count * 4);
    for (std::size_t i = 0; i < count; ++i) {
      const Rgb c = map.image->texel(level.first + i);
      const float v[3] = {c.x, c.y, c.z};
      for (int k = 0; k < 3; ++k)
        bytes[4 * i + std::size_t(k)] = quantize(colour ? srgb_from_linear(v[k]) : v[k]);
      bytes[4 * i + 3] = 255;
    }
    GLuint id;
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexImage2D(GL_TEXTURE_2D, 0, colour ? GL_SRGB8_ALPHA8 : GL_RGBA8, level.width, level.height,
                 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    const Sampler& s = map.sampler;
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                    s.filter == TextureFilter::trilinear  ? GL_LINEAR_MIPMAP_LINEAR
                    : s.filter == TextureFilter::bilinear ? GL_LINEAR
                                                          : GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER,
                    s.filter == TextureFilter::nearest ? GL_NEAREST : GL_LINEAR);
    auto wrap = [](WrapMode w) {
      return w == WrapMode::repeat  ? GL_REPEAT
             : w == WrapMode::clamp ? GL_CLAMP_TO_EDGE
                                    : GL_MIRRORED_REPEAT;
    };
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap(s.wrap_u));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap(s.wrap_v));
    if (s.filter == TextureFilter::trilinear) glGenerateMipmap(GL_TEXTURE_2D);
    return id;
  }

  void bind_texture(GLuint program, const char* name, int unit, GLuint texture) {
    if (!texture) return;
    glActiveTexture(GL_TEXTURE0 + GLenum(unit));
    glBindTexture(GL_TEXTURE_2D, texture);
    glUniform1i(glGetUniformLocation(program, name), unit);
  }

  int shading() const {
    if (frame_.shading == ShadingModel::flat)
      throw std::runtime_error("the comparison draws Gouraud or Phong shading");
    if (frame_.lights.size() > 8) throw std::runtime_error("the comparison takes at most 8 lights");
    if (frame_.shading == ShadingModel::gouraud && !shadows_.empty())
      throw std::runtime_error("the comparison draws shadows with Phong shading only");
    return frame_.shading == ShadingModel::gouraud ? 1 : 2;
  }

  // The reference's GLSL with its code-selecting uniforms made constants.
  std::string baked_reference(const Material& m) const {
    std::string lighting = test::lighting_glsl();
    std::vector<int> types, shadow_index(frame_.lights.size(), -1);
    for (const Light& l : frame_.lights) types.push_back(test::light_type(l));
    for (std::size_t k = 0; k < shadows_.size(); ++k) shadow_index[shadows_[k].light] = int(k);
    bake(lighting, "uniform int model_kind;",
         "const int model_kind = " + std::to_string(test::model_kind(m.brdf)) + ";");
    bake(lighting, "uniform int light_count;",
         "const int light_count = " + std::to_string(frame_.lights.size()) + ";");
    bake(lighting, "uniform int light_type[8];",
         "const int light_type[8] = " + int_array(types) + ";");
    bake(lighting, "uniform int shading;",
         "const int shading = " + std::to_string(shading()) + ";");
    bake(lighting, "uniform int light_shadow[8];",
         "const int light_shadow[8] = " + int_array(shadow_index) + ";");
    return lighting;
  }

  // Every light written out, every constant baked (bench/unrolled_glsl.h).
  std::string unrolled(const Material& m) const {
    std::vector<bench::ShadowLookup> lookups;
    for (const Shadow& s : shadows_)
      lookups.push_back(
          {s.light, s.settings.filter == ShadowSettings::Filter::none ? 0 : s.settings.kernel / 2,
           s.settings.resolution});
    return "const int shading = " + std::to_string(shading()) + ";\nuniform vec3 eye;\n" +
           bench::unrolled_lighting_glsl(m, frame_.lights, scene_.ambient, lookups);
  }

  static void check_maps(const Material& m) {
    for (const TextureMap* map : {&m.texture, &m.normal_map})
      if (*map && (map->uv_set != 0 || map->transform.b.x != 0 || map->transform.b.y != 0 ||
                   map->transform.a[0][0] != 1 || map->transform.a[1][1] != 1))
        throw std::runtime_error("the comparison reads maps on uv set 0 without a transform");
    if (m.bump || m.specular_map || m.metallic_roughness)
      throw std::runtime_error("the comparison takes colour and normal maps only");
  }

  Program make_program(const Material& m, Choice choice) {
    check_maps(m);
    const std::string lighting = choice == Choice::unrolled ? unrolled(m) : baked_reference(m);
    Program p;
    if (shading() == 2) {
      p.color_map = upload_texture(m.texture, true);
      p.normal_map = upload_texture(m.normal_map, false);
    }
    std::string header = "#version 450 compatibility\n#define HAS_COLOR_MAP " +
                         std::string(p.color_map ? "true" : "false") + "\n#define HAS_NORMAL_MAP " +
                         std::string(p.normal_map ? "true" : "false") + "\n" + lighting;
    p.id = link(header + kVertex, header + kFragment);
    set_uniforms(p.id, m);
    return p;
  }

  // The uniforms of either GLSL program (those a program lacks are ignored).
  void set_uniforms(GLuint id, const Material& m) {
    glUseProgram(id);
    test::set_material_uniforms(id, m);
    test::set_light_uniforms(id, frame_.lights);
    auto uniform3 = [&](const char* name, Vec3 v) {
      glUniform3f(glGetUniformLocation(id, name), v.x, v.y, v.z);
    };
    uniform3("ambient", scene_.ambient);
    uniform3("eye", frame_.camera.position);
    glUniformMatrix4fv(glGetUniformLocation(id, "clip_from_world"), 1, GL_FALSE,
                       &frame_.raster.clip_from_world.m[0][0]);
    for (std::size_t k = 0; k < shadows_.size(); ++k) {
      const std::string i = "[" + std::to_string(k) + "]";
      glUniform1i(glGetUniformLocation(id, ("shadow_map" + i).c_str()), int(2 * k));
      glUniform1i(glGetUniformLocation(id, ("shadow_slope" + i).c_str()), int(2 * k + 1));
      glUniformMatrix4fv(glGetUniformLocation(id, ("shadow_matrix" + i).c_str()), 1, GL_FALSE,
                         &shadows_[k].clip_from_world.m[0][0]);
      const ShadowSettings& s = shadows_[k].settings;
      glUniform1i(glGetUniformLocation(id, ("shadow_radius" + i).c_str()),
                  s.filter == ShadowSettings::Filter::none ? 0 : s.kernel / 2);
      glActiveTexture(GL_TEXTURE0 + GLenum(2 * k));
      glBindTexture(GL_TEXTURE_2D, shadows_[k].target.depth);
      glActiveTexture(GL_TEXTURE0 + GLenum(2 * k + 1));
      glBindTexture(GL_TEXTURE_2D, shadows_[k].target.slope);
    }
  }

  // Fixed-function OpenGL draws Gouraud Blinn-Phong or Lambert without maps
  // or shadows; it takes every light type that has glLight terms.
  void check_fixed_function() const {
    if (frame_.shading != ShadingModel::gouraud || !shadows_.empty())
      throw std::runtime_error("not Gouraud shading without shadows");
    for (const Instance& inst : scene_.instances) {
      const Material& m = scene_.materials[inst.material];
      if (m.texture || m.normal_map || m.bump || m.specular_map || m.metallic_roughness)
        throw std::runtime_error("a material has maps");
      const int model = test::model_kind(m.brdf);
      if (model != 0 && model != 2) throw std::runtime_error("not Blinn-Phong or Lambert");
    }
    for (const Light& l : frame_.lights) test::light_type(l);
  }

  void make_choices() {
    for (Choice c : {Choice::baked_reference, Choice::unrolled, Choice::fixed_function}) {
      try {
        std::vector<Program> programs;
        if (c == Choice::fixed_function) check_fixed_function();
        for (const Instance& inst : scene_.instances)
          if (c != Choice::fixed_function)
            programs.push_back(make_program(scene_.materials[inst.material], c));
        choices_.push_back(c);
        programs_.push_back(std::move(programs));
      } catch (const std::exception& e) {
        if (c == Choice::baked_reference) throw;  // the scene is beyond the comparison
        std::fprintf(stderr, "versus_llvmpipe: no %s program: %s\n", choice_name(c), e.what());
      }
    }
  }

  void draw_glsl(const std::vector<Program>& programs) {
    for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
      const Instance& inst = scene_.instances[i];
      test::cull_faces_as(scene_.materials[inst.material]);
      const Program& program = programs[i];
      glUseProgram(program.id);
      glUniformMatrix4fv(glGetUniformLocation(program.id, "model"), 1, GL_FALSE,
                         &inst.world_from_object.matrix().m[0][0]);
      const Mat4 normals = inst.world_from_object.normal_matrix();
      float normal_matrix[9];
      for (int c = 0; c < 3; ++c)
        for (int r = 0; r < 3; ++r) normal_matrix[3 * c + r] = normals.m[c][r];
      glUniformMatrix3fv(glGetUniformLocation(program.id, "normal_matrix"), 1, GL_FALSE,
                         normal_matrix);
      bind_texture(program.id, "color_map", 6, program.color_map);
      bind_texture(program.id, "normal_map", 7, program.normal_map);
      glBindVertexArray(meshes_[i].array);
      glDrawElements(GL_TRIANGLES, GLsizei(inst.mesh->indices.size()), GL_UNSIGNED_INT, nullptr);
    }
  }

  // OpenGL 1.x lighting happens in eye space: the view and the projection
  // go to their own matrices, the lights under the view.
  void draw_fixed_function() {
    const Camera& c = frame_.camera;
    const Mat4 projection = perspective(c.fov_y, float(width_) / float(height_), c.near, c.far);
    const Mat4 view = look_at(c.position, c.target, c.up);
    glUseProgram(0);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixf(&projection.m[0][0]);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(&view.m[0][0]);
    test::set_fixed_function_lights(scene_, frame_.lights);
    for (std::size_t i = 0; i < scene_.instances.size(); ++i) {
      const Instance& inst = scene_.instances[i];
      const Material& m = scene_.materials[inst.material];
      test::cull_faces_as(m);
      test::set_fixed_function_material(m);
      const Mat4 model_view = view * inst.world_from_object.matrix();
      glLoadMatrixf(&model_view.m[0][0]);
      glBindVertexArray(meshes_[i].fixed_array);
      glDrawElements(GL_TRIANGLES, GLsizei(inst.mesh->indices.size()), GL_UNSIGNED_INT, nullptr);
    }
    glDisable(GL_LIGHTING);
  }

  void upload_meshes() {
    for (const Instance& inst : scene_.instances) {
      const Mesh& mesh = *inst.mesh;
      MeshBuffers b;
      glGenVertexArrays(1, &b.array);
      glBindVertexArray(b.array);
      glGenBuffers(5, b.buffers);
      auto attribute = [&](int slot, const void* data, std::size_t bytes, int components) {
        glBindBuffer(GL_ARRAY_BUFFER, b.buffers[slot]);
        glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(bytes), data, GL_STATIC_DRAW);
        glVertexAttribPointer(GLuint(slot), components, GL_FLOAT, GL_FALSE, 0, nullptr);
        glEnableVertexAttribArray(GLuint(slot));
      };
      attribute(0, mesh.positions.data(), mesh.positions.size() * sizeof(Vec3), 3);
      attribute(1, mesh.normals.data(), mesh.normals.size() * sizeof(Vec3), 3);
      if (!mesh.uvs.empty()) attribute(2, mesh.uvs.data(), mesh.uvs.size() * sizeof(Vec2), 2);
      if (!mesh.tangents.empty())
        attribute(3, mesh.tangents.data(), mesh.tangents.size() * sizeof(Vec4), 4);
      glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.buffers[4]);
      glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
                   mesh.indices.data(), GL_STATIC_DRAW);
      make_fixed_array(b);
      meshes_.push_back(b);
    }
  }

  static void make_fixed_array(MeshBuffers& b) {
    glGenVertexArrays(1, &b.fixed_array);
    glBindVertexArray(b.fixed_array);
    glBindBuffer(GL_ARRAY_BUFFER, b.buffers[0]);
    glVertexPointer(3, GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_VERTEX_ARRAY);
    glBindBuffer(GL_ARRAY_BUFFER, b.buffers[1]);
    glNormalPointer(GL_FLOAT, 0, nullptr);
    glEnableClientState(GL_NORMAL_ARRAY);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, b.buffers[4]);
  }

  const Scene& scene_;
  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> window_;
  int width_ = 0, height_ = 0;
  Frame frame_;
  GLuint framebuffer_ = 0, depth_program_ = 0;
  std::vector<Shadow> shadows_;
  std::vector<MeshBuffers> meshes_;
  std::vector<Choice> choices_;
  std::vector<std::vector<Program>> programs_;  // per choice, per instance
};

struct Agreement {
  double psnr = 0;
  std::size_t compared = 0;
  int worst = 0;              // the largest channel difference, of 255
  std::size_t differing = 0;  // compared pixels that differ at all
};

// PSNR of the 8-bit encoded images over the pixels off silhouettes.
Agreement compare(const LinearImage& ours, const LinearImage& theirs,
                  const std::vector<bool>& silhouette, Encoding encoding) {
  Image8 a = encode(ours, encoding), b = encode(theirs, encoding);
  double sum = 0;
  Agreement out;
  for (std::size_t i = 0; i < silhouette.size(); ++i) {
    if (silhouette[i]) continue;
    int pixel_worst = 0;
    for (int k = 0; k < 3; ++k) {
      int d = int(a.rgb[3 * i + std::size_t(k)]) - int(b.rgb[3 * i + std::size_t(k)]);
      sum += double(d * d);
      pixel_worst = std::max(pixel_worst, std::abs(d));
    }
    out.worst = std::max(out.worst, pixel_worst);
    out.differing += pixel_worst > 0;
    ++out.compared;
  }
  double mse = sum / double(3 * std::max<std::size_t>(out.compared, 1));
  out.psnr = mse == 0 ? 99.0 : 10 * std::log10(255.0 * 255.0 / mse);
  return out;
}

// Frames of every renderer in turn (illum's, then each of llvmpipe's
// programs), after a warm-up frame of each (first-touch allocations, shader
// compilation), so that the machine's slow spells fall on all of them
// alike: these machines' speed changes by a third for seconds at a time.
std::vector<std::vector<double>> time_alternating(int frames,
                                                  const std::vector<std::function<void()>>& draws) {
  for (const auto& draw : draws) draw();
  std::vector<std::vector<double>> ms(draws.size());
  for (int i = 0; i < frames; ++i)
    for (std::size_t k = 0; k < draws.size(); ++k) {
      auto start = Clock::now();
      draws[k]();
      ms[k].push_back(milliseconds(start, Clock::now()));
    }
  return ms;
}

struct Options {
  std::string scene_path, image_dir;
  int threads = 2, frames = 10;
  std::optional<int> width, height;
  bool yardstick = false;
};

struct Outcome {
  std::size_t winner = 0;
  std::vector<double> winner_ms;
  std::vector<Agreement> agreement;  // per choice
  std::string programs;              // every choice's median, for the report line
};

// The fastest choice whose image agrees with illum's (the fastest of all
// when none does, so that the line says DISAGREE).
Outcome choose(LlvmpipeScene& gl, const std::vector<std::vector<double>>& ms,
               const LinearImage& ours, Encoding encoding, double required) {
  Outcome out;
  const std::vector<bool> silhouette = [&] {
    gl.draw(0);
    return gl.silhouettes();
  }();
  bool any_agrees = false;
  for (std::size_t k = 0; k < ms.size(); ++k) {
    gl.draw(k);
    out.agreement.push_back(compare(ours, gl.read_back(), silhouette, encoding));
    any_agrees |= out.agreement[k].psnr >= required;
  }
  char text[96];
  for (std::size_t k = 0; k < ms.size(); ++k) {
    const bool agrees = out.agreement[k].psnr >= required;
    if ((agrees || !any_agrees) &&
        (out.winner_ms.empty() || median(ms[k]) < median(out.winner_ms))) {
      out.winner = k;
      out.winner_ms = ms[k];
    }
    std::snprintf(text, sizeof text, "%s%s %.1f%s", k ? " / " : "", choice_name(gl.choices()[k]),
                  median(ms[k]), agrees ? "" : " (disagrees)");
    out.programs += text;
  }
  return out;
}

// Issue 17's check: the chosen program within 1.3x of the minimal one,
// frames alternating in this process. Returns whether it holds.
bool check_yardstick(LlvmpipeScene& gl, const Scene& scene, std::size_t winner, int frames,
                     const LinearImage& ours, int w, int h) {
  const Frame& f = gl.frame();
  bench::MinimalGouraud minimal(scene, f.lights, f.camera, f.raster.clip_from_world, w, h);
  std::vector<double> minimal_ms, chosen_ms;
  minimal.draw();
  gl.draw(winner);
  for (int i = 0; i < frames; ++i) {
    auto start = Clock::now();
    minimal.draw();
    minimal_ms.push_back(milliseconds(start, Clock::now()));
    start = Clock::now();
    gl.draw(winner);
    chosen_ms.push_back(milliseconds(start, Clock::now()));
  }
  const std::vector<bool> silhouette = gl.silhouettes();
  minimal.draw();
  const Agreement a =
      compare(ours, gl.read_back(minimal.framebuffer()), silhouette, scene.image.encoding);
  const double ratio = median(chosen_ms) / median(minimal_ms);
  const bool ok = ratio <= 1.3 && a.psnr >= 40;
  std::printf(
      "yardstick: minimal GLSL %.1f ms (PSNR %.1f dB), %s %.1f ms, ratio %.2f (limit 1.30): %s\n",
      median(minimal_ms), a.psnr, choice_name(gl.choices()[winner]), median(chosen_ms), ratio,
      ok ? "ok" : "SLOW");
  return ok;
}

int run(const Options& o) {
  // llvmpipe reads it when its screen is made, with the first context.
  setenv("LP_NUM_THREADS", std::to_string(o.threads).c_str(), 1);

  Scene scene = load_scene_file(o.scene_path);
  RenderOptions options;
  options.reuse_unchanged = false;  // llvmpipe runs its vertex shader and shadow pass every frame
  options.width = o.width;
  options.height = o.height;
  const int w = o.width.value_or(scene.image.width), h = o.height.value_or(scene.image.height);

  Renderer renderer(o.threads);
  LinearImage ours;
  LlvmpipeScene gl(scene, w, h);
  std::vector<std::function<void()>> draws = {[&] { renderer.render(scene, options, ours); }};
  for (std::size_t k = 0; k < gl.choices().size(); ++k) draws.push_back([&gl, k] { gl.draw(k); });
  std::vector<std::vector<double>> ms = time_alternating(o.frames, draws);
  const std::vector<double> illum_ms = ms.front();
  ms.erase(ms.begin());

  // Issue 7: the images agree to 40 dB, 30 dB where shadow edges may fall
  // on other pixels.
  bool shadows = false;
  for (const Light& l : resolve_lights(scene, resolve_camera(scene, w, h)))
    shadows |= bool(l.shadow);
  const double required = shadows ? 30 : 40;

  const Outcome c = choose(gl, ms, ours, scene.image.encoding, required);
  const Agreement& a = c.agreement[c.winner];
  gl.draw(c.winner);
  const LinearImage theirs = gl.read_back();

  if (!o.image_dir.empty()) {
    std::string stem = o.image_dir + "/" + std::filesystem::path(o.scene_path).stem().string();
    write_png(stem + "_illum.png", encode(ours, scene.image.encoding));
    write_png(stem + "_llvmpipe.png", encode(theirs, scene.image.encoding));
  }
  const double ours_median = median(illum_ms), theirs_median = median(c.winner_ms);
  // One line, for bench/run.sh's table.
  std::printf(
      "%s %dx%d threads %d: illum %.1f ms (min %.1f), llvmpipe %.1f ms (min %.1f) by %s, "
      "ratio %.2f, programs %s ms, PSNR %.1f dB over %zu pixels (%zu differ, by at most %d): %s\n",
      std::filesystem::path(o.scene_path).stem().c_str(), w, h, o.threads, ours_median,
      *std::min_element(illum_ms.begin(), illum_ms.end()), theirs_median,
      *std::min_element(c.winner_ms.begin(), c.winner_ms.end()),
      choice_name(gl.choices()[c.winner]), theirs_median / ours_median, c.programs.c_str(), a.psnr,
      a.compared, a.differing, a.worst, a.psnr >= required ? "agree" : "DISAGREE");
  bool ok = a.psnr >= required;
  if (o.yardstick) ok &= check_yardstick(gl, scene, c.winner, o.frames, ours, w, h);
  return ok ? 0 : 1;
}

int parse_and_run(int argc, char** argv) {
  CLI::App app{"Renders a scene with illum and with Mesa's llvmpipe, side by side"};
  Options o;
  app.add_option("scene", o.scene_path, "scene file")->required();
  app.add_option("--threads", o.threads, "threads of each renderer (LP_NUM_THREADS)")
      ->check(CLI::Range(1, 64));
  app.add_option("--frames", o.frames, "timed frames of each")->check(CLI::Range(1, 1000));
  app.add_option("--width", o.width, "overrides image.width")->check(CLI::Range(1, 16384));
  app.add_option("--height", o.height, "overrides image.height")->check(CLI::Range(1, 16384));
  app.add_option("--images", o.image_dir, "writes <dir>/<name>_illum.png and _llvmpipe.png");
  app.add_flag("--yardstick", o.yardstick,
               "also times the minimal Gouraud program and fails when the chosen one is more "
               "than 1.3x slower");
  CLI11_PARSE(app, argc, argv);
  return run(o);
}

}  // namespace
}  // namespace illum

int main(int argc, char** argv) {
  try {
    return illum::parse_and_run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "versus_llvmpipe: %s\n", e.what());
    return 1;
  }
}
