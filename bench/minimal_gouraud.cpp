#define GL_GLEXT_PROTOTYPES
#include "minimal_gouraud.h"

#include <GL/gl.h>
#include <GL/glext.h>

#include <stdexcept>
#include <string>

#include "unrolled_glsl.h"

namespace illum::bench {

namespace {

const char* kVertexMain = R"glsl(
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 model, clip_from_world;
uniform mat3 normal_matrix;
out vec3 lit;
void main() {
  vec3 p = (model * vec4(position, 1.0)).xyz;
  vec3 n = normalize(normal_matrix * normal);
  lit = clamp(illuminate(p, n, normalize(eye - p)), 0.0, 1.0);
  gl_Position = clip_from_world * vec4(p, 1.0);
}
)glsl";

const char* kFragment = R"glsl(#version 450
in vec3 lit;
out vec4 color;
void main() { color = vec4(lit, 1.0); }
)glsl";

GLuint link_program(const std::string& vertex) {
  GLuint p = glCreateProgram();
  glAttachShader(p, test::compile_shader(GL_VERTEX_SHADER, vertex));
  glAttachShader(p, test::compile_shader(GL_FRAGMENT_SHADER, kFragment));
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("the minimal program does not link");
  return p;
}

void set_matrices(GLuint p, const Instance& inst, const Mat4& clip_from_world) {
  glUseProgram(p);
  glUniformMatrix4fv(glGetUniformLocation(p, "model"), 1, GL_FALSE,
                     &inst.world_from_object.matrix().m[0][0]);
  glUniformMatrix4fv(glGetUniformLocation(p, "clip_from_world"), 1, GL_FALSE,
                     &clip_from_world.m[0][0]);
  const Mat4& normals = inst.world_from_object.normal_matrix();
  float m3[9];
  for (int c = 0; c < 3; ++c)
    for (int r = 0; r < 3; ++r) m3[3 * c + r] = normals.m[c][r];
  glUniformMatrix3fv(glGetUniformLocation(p, "normal_matrix"), 1, GL_FALSE, m3);
}

}  // namespace

MinimalGouraud::MinimalGouraud(const Scene& scene, const std::vector<Light>& lights,
                               const Camera& camera, const Mat4& clip_from_world, int width,
                               int height)
    : scene_(scene), width_(width), height_(height) {
  if (scene.instances.size() != 1 || scene.shading != ShadingModel::gouraud)
    throw std::runtime_error("the minimal program draws one object with Gouraud shading");
  for (const Light& l : lights)
    if (l.shadow) throw std::runtime_error("the minimal program draws no shadows");
  const Instance& inst = scene.instances[0];
  const Mesh& mesh = *inst.mesh;
  std::vector<float> vertices;
  vertices.reserve(mesh.positions.size() * 6);
  for (std::size_t i = 0; i < mesh.positions.size(); ++i)
    for (Vec3 v : {mesh.positions[i], mesh.normals[i]})
      vertices.insert(vertices.end(), {v.x, v.y, v.z});
  glGenVertexArrays(1, &array_);
  glBindVertexArray(array_);
  glGenBuffers(2, buffers_);
  glBindBuffer(GL_ARRAY_BUFFER, buffers_[0]);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(vertices.size() * sizeof(float)), vertices.data(),
               GL_STATIC_DRAW);
  for (GLuint slot : {0u, 1u}) {
    glVertexAttribPointer(slot, 3, GL_FLOAT, GL_FALSE, 6 * sizeof(float),
                          reinterpret_cast<const void*>(std::size_t(slot) * 3 * sizeof(float)));
    glEnableVertexAttribArray(slot);
  }
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers_[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh.indices.size() * sizeof(uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  count_ = int(mesh.indices.size());
  const std::string vertex =
      "#version 450\nconst vec3 eye = " + glsl_vec3(camera.position) + ";\n" +
      unrolled_lighting_glsl(scene.materials[inst.material], lights, scene.ambient) + kVertexMain;
  program_ = link_program(vertex);
  set_matrices(program_, inst, clip_from_world);
  const bool srgb = scene.image.encoding == Encoding::srgb;
  target_ = test::make_colour_target(srgb ? GL_SRGB8_ALPHA8 : GL_RGBA8, width, height);
}

MinimalGouraud::~MinimalGouraud() {
  test::delete_colour_target(target_);
  glDeleteBuffers(2, buffers_);
  glDeleteVertexArrays(1, &array_);
  glDeleteProgram(program_);
}

void MinimalGouraud::draw() {
  glBindFramebuffer(GL_FRAMEBUFFER, target_.framebuffer);
  glViewport(0, 0, width_, height_);
  scene_.image.encoding == Encoding::srgb ? glEnable(GL_FRAMEBUFFER_SRGB)
                                          : glDisable(GL_FRAMEBUFFER_SRGB);
  test::begin_colour_pass(scene_.image.background);
  test::cull_faces_as(scene_.materials[scene_.instances[0].material]);
  glUseProgram(program_);
  glBindVertexArray(array_);
  glDrawElements(GL_TRIANGLES, count_, GL_UNSIGNED_INT, nullptr);
  glFinish();
}

}  // namespace illum::bench
