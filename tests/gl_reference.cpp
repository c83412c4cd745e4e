#define GL_GLEXT_PROTOTYPES
#include "gl_reference.h"

#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "core/overloaded.h"

namespace illum::test {

namespace {

// The spec's illumination equation and fog, written in GLSL from the spec
// text (shared/spec/scene-format.md), not translated from illum's C++.
const char* kLighting = R"glsl(
uniform int model_kind;  // 0 lambert, 1 phong, 2 blinn-phong, 3 cook-torrance
uniform vec3 ka, kd, ks, base_color;
uniform float shininess, alpha, metallic;
uniform vec3 ambient, eye;
uniform int light_count;
uniform int light_type[8];          // 0 directional, 1 point, 2 spot
uniform vec3 light_position[8];
uniform vec3 light_vector[8];       // directional: s; spot: the cone's axis
uniform vec3 light_radiance[8];
uniform vec3 light_attenuation[8];
uniform float light_cos_cutoff[8];
uniform float light_exponent[8];
uniform int shading;                // 0 flat, 1 gouraud, 2 phong
uniform int light_shadow[8];        // index into the shadow maps, or -1
uniform sampler2D shadow_map[2];    // window depths, rendered by OpenGL
uniform sampler2D shadow_slope[2];  // the depth slope per texel of what was drawn there
uniform mat4 shadow_matrix[2];      // clip from world of each map
uniform int shadow_radius[2];       // PCF kernel half-width in texels (0: one compare)

// Percentage-closer filtering (Reeves et al. 1987) over (2r+1)^2 texels.
float lit_fraction(int k, vec3 p) {
  vec4 c = shadow_matrix[k] * vec4(p, 1.0);
  if (c.w <= 0.0) return 1.0;
  vec3 ndc = c.xyz / c.w;
  float z = ndc.z * 0.5 + 0.5;
  if (z > 1.0) return 1.0;
  ivec2 size = textureSize(shadow_map[k], 0);
  vec2 texel = (ndc.xy * 0.5 + 0.5) * vec2(size);
  if (any(lessThan(texel, vec2(0.0))) || any(greaterThanEqual(texel, vec2(size)))) return 1.0;
  ivec2 centre = ivec2(floor(texel));
  float own_slope = texelFetch(shadow_slope[k], centre, 0).r;
  int r = shadow_radius[k];
  float lit = 0.0;
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      ivec2 t = clamp(centre + ivec2(dx, dy), ivec2(0), size - 1);
      // A tap farther out may see the caster's plane deeper by slope * distance.
      float reach = float(abs(dx) + abs(dy)) * max(own_slope, texelFetch(shadow_slope[k], t, 0).r);
      lit += z <= texelFetch(shadow_map[k], t, 0).r + reach ? 1.0 : 0.0;
    }
  return lit / float((2 * r + 1) * (2 * r + 1));
}

const float PI = 3.14159265358979;
// The colour map's texel at the point being lit (1 without a map): the spec's
// texture multiplies k_d and k_a (base_color for Cook-Torrance).
vec3 texel = vec3(1.0);

float power(float x, float p) { return p == 0.0 ? 1.0 : pow(max(x, 0.0), p); }

float smith_lambda(float cos_t, float a) {
  float c2 = max(cos_t * cos_t, 1e-8);
  return (-1.0 + sqrt(1.0 + a * a * (1.0 - c2) / c2)) / 2.0;
}

vec3 bracket(vec3 n, vec3 s, vec3 v, float ns) {
  if (model_kind == 3) {
    vec3 h = normalize(s + v);
    float nv = max(dot(n, v), 1e-4), nh = max(dot(n, h), 0.0);
    float a2 = alpha * alpha;
    float dd = nh * nh * (a2 - 1.0) + 1.0;
    float D = a2 / (PI * dd * dd);
    float G = 1.0 / (1.0 + smith_lambda(nv, alpha) + smith_lambda(ns, alpha));
    vec3 f0 = mix(vec3(0.04), base_color, metallic);
    vec3 F = f0 + (1.0 - f0) * pow(1.0 - clamp(dot(v, h), 0.0, 1.0), 5.0);
    vec3 fr = (1.0 - F) * (1.0 - metallic) * base_color * texel / PI + D * G * F / (4.0 * ns * nv);
    return PI * fr * ns;
  }
  float S = 0.0;
  if (model_kind == 1) {
    vec3 r = 2.0 * ns * n - s;
    S = power(dot(r, v), shininess);
  } else if (model_kind == 2) {
    vec3 sv = s + v;
    S = dot(sv, sv) == 0.0 ? 0.0 : power(dot(n, normalize(sv)), shininess);
  }
  return kd * texel * ns + ks * S;
}

vec3 illuminate(vec3 p, vec3 n, vec3 v) {
  vec3 sum = ambient * ka * texel;
  for (int i = 0; i < light_count; ++i) {
    vec3 s = light_vector[i];
    float k = 1.0;
    if (light_type[i] != 0) {
      vec3 d = light_position[i] - p;
      float dist = length(d);
      s = d / dist;
      vec3 a = light_attenuation[i];
      k = 1.0 / (a.x + a.y * dist + a.z * dist * dist);
      if (light_type[i] == 2) {
        float c = dot(-s, light_vector[i]);
        k *= c < light_cos_cutoff[i] ? 0.0 : power(c, light_exponent[i]);
      }
    }
    float ns = dot(n, s);
    if (ns <= 0.0) continue;
    if (light_shadow[i] >= 0) k *= lit_fraction(light_shadow[i], p);
    sum += k * light_radiance[i] * bracket(n, s, v, ns);
  }
  return sum;
}
)glsl";

const char* kVertex = R"glsl(
uniform mat4 model;
out Vertex { vec3 p; vec3 n; vec3 front; vec3 back; vec2 uv; } vertex;
void main() {
  vertex.p = (model * gl_Vertex).xyz;
  vertex.n = normalize(transpose(inverse(mat3(model))) * gl_Normal);
  vertex.uv = gl_MultiTexCoord0.xy;
  if (shading == 1) {
    vec3 v = normalize(eye - vertex.p);
    vertex.front = clamp(illuminate(vertex.p, vertex.n, v), 0.0, 1.0);
    vertex.back = clamp(illuminate(vertex.p, -vertex.n, v), 0.0, 1.0);
  }
  gl_Position = gl_ModelViewProjectionMatrix * gl_Vertex;
}
)glsl";

// Flat shading needs the whole triangle before clipping: its centroid and
// geometric normal. A geometry shader sees exactly that.
const char* kGeometry = R"glsl(
layout(triangles) in;
layout(triangle_strip, max_vertices = 3) out;
in Vertex { vec3 p; vec3 n; vec3 front; vec3 back; vec2 uv; } vertex[];
out Fragment { vec3 p; vec3 n; vec3 front; vec3 back; vec2 uv; flat vec3 flat_front; flat vec3 flat_back; } fragment;
void main() {
  vec3 ff = vec3(0.0), fb = vec3(0.0);
  if (shading == 0) {
    vec3 c = (vertex[0].p + vertex[1].p + vertex[2].p) / 3.0;
    vec3 n = normalize(cross(vertex[1].p - vertex[0].p, vertex[2].p - vertex[0].p));
    vec3 v = normalize(eye - c);
    ff = illuminate(c, n, v);
    fb = illuminate(c, -n, v);
  }
  for (int i = 0; i < 3; ++i) {
    fragment.p = vertex[i].p;
    fragment.n = vertex[i].n;
    fragment.front = vertex[i].front;
    fragment.back = vertex[i].back;
    fragment.uv = vertex[i].uv;
    fragment.flat_front = ff;
    fragment.flat_back = fb;
    gl_Position = gl_in[i].gl_Position;
    EmitVertex();
  }
  EndPrimitive();
}
)glsl";

const char* kFragment = R"glsl(
uniform int fog_mode;  // 0 none, 1 linear, 2 exp, 3 exp2
uniform vec3 fog_color;
uniform float fog_start, fog_end, fog_density;
uniform float object_id;  // > 0: write the id instead of a colour
in Fragment { vec3 p; vec3 n; vec3 front; vec3 back; vec2 uv; flat vec3 flat_front; flat vec3 flat_back; } fragment;
uniform int has_color_map;
uniform sampler2D color_map;  // rows uploaded top first: t = 1 - v
out vec4 color;
void main() {
  vec3 c;
  if (shading == 2) {
    vec3 n = normalize(fragment.n);
    if (!gl_FrontFacing) n = -n;
    if (has_color_map != 0) texel = texture(color_map, vec2(fragment.uv.x, 1.0 - fragment.uv.y)).rgb;
    c = illuminate(fragment.p, n, normalize(eye - fragment.p));
  } else if (shading == 1) {
    c = gl_FrontFacing ? fragment.front : fragment.back;
  } else {
    c = gl_FrontFacing ? fragment.flat_front : fragment.flat_back;
  }
  float z = distance(fragment.p, eye);
  float f = 1.0;
  if (fog_mode == 1) f = clamp((fog_end - z) / (fog_end - fog_start), 0.0, 1.0);
  if (fog_mode == 2) f = exp(-fog_density * z);
  if (fog_mode == 3) f = exp(-(fog_density * z) * (fog_density * z));
  c = f * c + (1.0 - f) * fog_color;
  color = object_id > 0.0 ? vec4(object_id, 0.0, 0.0, 1.0) : vec4(c, 1.0);
}
)glsl";

// The shadow pass: depth only, offset like glPolygonOffset but with the
// spec's units: bias + slope_bias * the larger depth slope per texel.
const char* kDepthVertex = R"glsl(#version 450 compatibility
uniform mat4 light_from_object;
void main() { gl_Position = light_from_object * gl_Vertex; }
)glsl";
const char* kDepthFragment = R"glsl(#version 450 compatibility
uniform float bias, slope_bias;
out float slope_out;
void main() {
  float z = gl_FragCoord.z;
  float slope = max(abs(dFdx(z)), abs(dFdy(z)));
  gl_FragDepth = z + bias + slope_bias * slope;
  slope_out = slope;
}
)glsl";

class GlContext {
 public:
  static GlContext& get() {
    static GlContext context;
    return context;
  }

  void make_current(int width, int height) {
    buffer_.resize(std::size_t(width) * std::size_t(height) * 4);
    if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width, height))
      throw std::runtime_error("OSMesaMakeCurrent failed");
    if (!program_) build_program();
  }
  GLuint program() const { return program_; }
  GLuint depth_program() const { return depth_program_; }

 private:
  GlContext() : context_(create_gl45_context(24)) {}
  ~GlContext() { OSMesaDestroyContext(context_); }

  void build_program() {
    const std::string header = std::string("#version 450 compatibility\n") + kLighting;
    program_ = glCreateProgram();
    glAttachShader(program_, compile_shader(GL_VERTEX_SHADER, header + kVertex));
    glAttachShader(program_, compile_shader(GL_GEOMETRY_SHADER, header + kGeometry));
    glAttachShader(program_, compile_shader(GL_FRAGMENT_SHADER, header + kFragment));
    glLinkProgram(program_);
    GLint ok = 0;
    glGetProgramiv(program_, GL_LINK_STATUS, &ok);
    if (!ok) throw std::runtime_error("GLSL program does not link");
    depth_program_ = link_depth_program();
  }

  OSMesaContext context_ = nullptr;
  std::vector<unsigned char> buffer_;
  GLuint program_ = 0;
  GLuint depth_program_ = 0;
};

// Renders one shadow map with OpenGL: a depth texture and a slope texture.
std::pair<GLuint, GLuint> render_shadow_map(const Scene& scene, const Mat4& light_clip_from_world,
                                            const ShadowSettings& settings, GLuint program) {
  const ShadowTarget target = make_shadow_target(settings.resolution);
  begin_shadow_pass(target, settings, program);
  for (const Instance& inst : scene.instances) {
    cull_faces_as(scene.materials[inst.material]);
    Mat4 m = light_clip_from_world * inst.world_from_object.matrix();
    glUniformMatrix4fv(glGetUniformLocation(program, "light_from_object"), 1, GL_FALSE, &m.m[0][0]);
    const Mesh& mesh = *inst.mesh;
    glEnableClientState(GL_VERTEX_ARRAY);
    glVertexPointer(3, GL_FLOAT, sizeof(Vec3), mesh.positions.data());
    glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT,
                   mesh.indices.data());
  }
  glFinish();
  glDeleteFramebuffers(1, &target.framebuffer);
  return {target.depth, target.slope};
}

// gluLookAt, from its reference page, as a column-major matrix.
void look_at(const Camera& c, float out[16]) {
  Vec3 f = normalize(c.target - c.position);
  Vec3 s = normalize(cross(f, c.up));
  Vec3 u = cross(s, f);
  const float m[16] = {s.x,
                       u.x,
                       -f.x,
                       0,
                       s.y,
                       u.y,
                       -f.y,
                       0,
                       s.z,
                       u.z,
                       -f.z,
                       0,
                       -dot(s, c.position),
                       -dot(u, c.position),
                       dot(f, c.position),
                       1};
  std::copy(m, m + 16, out);
}

void uniform3(GLuint p, const char* name, Vec3 v) {
  glUniform3f(glGetUniformLocation(p, name), v.x, v.y, v.z);
}
void uniform1(GLuint p, const char* name, float v) {
  glUniform1f(glGetUniformLocation(p, name), v);
}
void uniformi(GLuint p, const char* name, int v) {
  glUniform1i(glGetUniformLocation(p, name), v);
}
std::string at(const char* name, std::size_t i) {
  return std::string(name) + "[" + std::to_string(i) + "]";
}

}  // namespace

// The lighting GLSL's model_kind: which reflection model, by the order of
// its branches.
int model_kind(const Brdf& brdf) {
  return std::visit(
      Overloaded{[](const Lambert&) { return 0; }, [](const Phong&) { return 1; },
                 [](const BlinnPhong&) { return 2; }, [](const CookTorrance&) { return 3; }},
      brdf);
}

void set_material_uniforms(GLuint p, const Material& m) {
  uniform3(p, "ka", m.ka);
  uniformi(p, "model_kind", model_kind(m.brdf));
  auto phong_type = [&](Rgb kd, Rgb ks, float shininess) {
    uniform3(p, "kd", kd);
    uniform3(p, "ks", ks);
    uniform1(p, "shininess", shininess);
  };
  std::visit(Overloaded{[&](const Lambert& b) { phong_type(b.kd, {}, 0); },
                        [&](const Phong& b) { phong_type(b.kd, b.ks, b.shininess); },
                        [&](const BlinnPhong& b) { phong_type(b.kd, b.ks, b.shininess); },
                        [&](const CookTorrance& b) {
                          uniform3(p, "base_color", b.base_color);
                          uniform1(p, "alpha", b.alpha);
                          uniform1(p, "metallic", b.metallic);
                        }},
             m.brdf);
}

OpenGlLight opengl_light(const Light& light) {
  std::optional<OpenGlLight> gl = light.opengl();
  if (!gl)
    throw std::runtime_error("OpenGL 1.x has no light like the " + std::string(light.type()));
  return *gl;
}

int light_type(const Light& light) {
  const OpenGlLight gl = opengl_light(light);
  return gl.is_directional() ? 0 : gl.is_spot() ? 2 : 1;
}

void set_light_uniforms(GLuint p, const std::vector<Light>& lights) {
  uniformi(p, "light_count", int(lights.size()));
  for (std::size_t i = 0; i < lights.size(); ++i) {
    const OpenGlLight gl = opengl_light(lights[i]);
    uniform3(p, at("light_radiance", i).c_str(), lights[i].radiance());
    uniformi(p, at("light_type", i).c_str(), light_type(lights[i]));
    if (gl.is_directional()) {
      uniform3(p, at("light_vector", i).c_str(), gl.position.xyz());
      continue;
    }
    uniform3(p, at("light_position", i).c_str(), gl.position.xyz());
    uniform3(p, at("light_attenuation", i).c_str(),
             {gl.attenuation.constant, gl.attenuation.linear, gl.attenuation.quadratic});
    if (gl.is_spot()) {
      uniform3(p, at("light_vector", i).c_str(), gl.spot_direction);
      uniform1(p, at("light_cos_cutoff", i).c_str(), gl.spot_cos_cutoff);
      uniform1(p, at("light_exponent", i).c_str(), gl.spot_exponent);
    }
  }
}

// OpenGL 1.x lighting: glLight with the light's parameters, positions given
// under the view matrix so that OpenGL moves them to eye space itself.
void set_fixed_function_lights(const Scene& scene, const std::vector<Light>& lights) {
  glEnable(GL_LIGHTING);
  glEnable(GL_NORMALIZE);
  glShadeModel(GL_SMOOTH);
  glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);
  const float ambient[4] = {scene.ambient.x, scene.ambient.y, scene.ambient.z, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
  const float black[4] = {0, 0, 0, 1};
  for (std::size_t i = 0; i < lights.size() && i < 8; ++i) {
    GLenum id = GL_LIGHT0 + GLenum(i);
    glEnable(id);
    glLightfv(id, GL_AMBIENT, black);
    const OpenGlLight gl = opengl_light(lights[i]);
    const Rgb radiance = lights[i].radiance();
    const float color[4] = {radiance.x, radiance.y, radiance.z, 1};
    glLightfv(id, GL_DIFFUSE, color);
    glLightfv(id, GL_SPECULAR, color);
    const float position[4] = {gl.position.x, gl.position.y, gl.position.z, gl.position.w};
    glLightfv(id, GL_POSITION, position);
    if (gl.is_directional()) continue;
    glLightf(id, GL_CONSTANT_ATTENUATION, gl.attenuation.constant);
    glLightf(id, GL_LINEAR_ATTENUATION, gl.attenuation.linear);
    glLightf(id, GL_QUADRATIC_ATTENUATION, gl.attenuation.quadratic);
    if (gl.is_spot()) {
      const float axis[3] = {gl.spot_direction.x, gl.spot_direction.y, gl.spot_direction.z};
      glLightfv(id, GL_SPOT_DIRECTION, axis);
      glLightf(id, GL_SPOT_CUTOFF, gl.spot_cutoff);
      glLightf(id, GL_SPOT_EXPONENT, gl.spot_exponent);
    }
  }
}

void set_fixed_function_material(const Material& m) {
  Rgb kd{}, ks{};
  float shininess = 0;
  auto no_fixed_function = [](const auto&) {
    throw std::runtime_error("fixed-function OpenGL has only Blinn-Phong and Lambert");
  };
  std::visit(Overloaded{[&](const BlinnPhong& b) {
                          kd = b.kd;
                          ks = b.ks;
                          shininess = b.shininess;
                        },
                        [&](const Lambert& b) { kd = b.kd; },
                        [&](const Phong& b) { no_fixed_function(b); },
                        [&](const CookTorrance& b) { no_fixed_function(b); }},
             m.brdf);
  const float a[4] = {m.ka.x, m.ka.y, m.ka.z, 1}, d[4] = {kd.x, kd.y, kd.z, 1},
              s[4] = {ks.x, ks.y, ks.z, 1}, e[4] = {0, 0, 0, 1};
  glMaterialfv(GL_FRONT_AND_BACK, GL_AMBIENT, a);
  glMaterialfv(GL_FRONT_AND_BACK, GL_DIFFUSE, d);
  glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, s);
  glMaterialfv(GL_FRONT_AND_BACK, GL_EMISSION, e);
  glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, shininess);
  glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, m.double_sided ? GL_TRUE : GL_FALSE);
}

namespace {

void draw_mesh(const Mesh& mesh) {
  glEnableClientState(GL_VERTEX_ARRAY);
  glEnableClientState(GL_NORMAL_ARRAY);
  glVertexPointer(3, GL_FLOAT, sizeof(Vec3), mesh.positions.data());
  glNormalPointer(GL_FLOAT, sizeof(Vec3), mesh.normals.data());
  if (!mesh.uvs.empty()) {
    glEnableClientState(GL_TEXTURE_COORD_ARRAY);
    glTexCoordPointer(2, GL_FLOAT, sizeof(Vec2), mesh.uvs.data());
  } else {
    glDisableClientState(GL_TEXTURE_COORD_ARRAY);
  }
  glDrawElements(GL_TRIANGLES, GLsizei(mesh.indices.size()), GL_UNSIGNED_INT, mesh.indices.data());
}

std::vector<float> read_back(int width, int height) {
  std::vector<float> rgba(std::size_t(width) * std::size_t(height) * 4);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_FLOAT, rgba.data());
  return rgba;
}

}  // namespace

const char* lighting_glsl() {
  return kLighting;
}

unsigned compile_shader(unsigned kind, const std::string& source) {
  GLuint s = glCreateShader(kind);
  const char* text = source.c_str();
  glShaderSource(s, 1, &text, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("GLSL: ") + log);
  }
  return s;
}

osmesa_context* create_gl45_context(int depth_bits) {
  const int attributes[] = {OSMESA_FORMAT,
                            OSMESA_RGBA,
                            OSMESA_DEPTH_BITS,
                            depth_bits,
                            OSMESA_PROFILE,
                            OSMESA_COMPAT_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION,
                            4,
                            OSMESA_CONTEXT_MINOR_VERSION,
                            5,
                            0};
  OSMesaContext context = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context) throw std::runtime_error("no OSMesa OpenGL 4.5 context");
  return context;
}

ShadowTarget make_shadow_target(int resolution) {
  ShadowTarget t;
  auto texture = [&](GLuint& id, GLint internal_format, GLenum format) {
    glGenTextures(1, &id);
    glBindTexture(GL_TEXTURE_2D, id);
    glTexImage2D(GL_TEXTURE_2D, 0, internal_format, resolution, resolution, 0, format, GL_FLOAT,
                 nullptr);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  };
  texture(t.depth, GL_DEPTH_COMPONENT32F, GL_DEPTH_COMPONENT);
  texture(t.slope, GL_R32F, GL_RED);
  glGenFramebuffers(1, &t.framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_TEXTURE_2D, t.depth, 0);
  glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, t.slope, 0);
  return t;
}

void begin_colour_pass(Rgb background) {
  glClearColor(background.x, background.y, background.z, 1);
  glClearDepth(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glFrontFace(GL_CCW);
  glCullFace(GL_BACK);
}

unsigned link_depth_program() {
  GLuint p = glCreateProgram();
  glAttachShader(p, compile_shader(GL_VERTEX_SHADER, kDepthVertex));
  glAttachShader(p, compile_shader(GL_FRAGMENT_SHADER, kDepthFragment));
  glLinkProgram(p);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw std::runtime_error("depth program does not link");
  return p;
}

ColourTarget make_colour_target(unsigned colour_format, int width, int height) {
  ColourTarget t;
  glGenFramebuffers(1, &t.framebuffer);
  glBindFramebuffer(GL_FRAMEBUFFER, t.framebuffer);
  glGenRenderbuffers(1, &t.colour);
  glBindRenderbuffer(GL_RENDERBUFFER, t.colour);
  glRenderbufferStorage(GL_RENDERBUFFER, colour_format, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, t.colour);
  glGenRenderbuffers(1, &t.depth);
  glBindRenderbuffer(GL_RENDERBUFFER, t.depth);
  glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, width, height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, t.depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("incomplete framebuffer");
  return t;
}

void delete_colour_target(const ColourTarget& t) {
  glDeleteRenderbuffers(1, &t.colour);
  glDeleteRenderbuffers(1, &t.depth);
  glDeleteFramebuffers(1, &t.framebuffer);
}

void cull_faces_as(const Material& material) {
  material.double_sided ? glDisable(GL_CULL_FACE) : glEnable(GL_CULL_FACE);
}

void begin_shadow_pass(const ShadowTarget& target, const ShadowSettings& settings,
                       unsigned program) {
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer);
  glViewport(0, 0, settings.resolution, settings.resolution);
  glClearColor(0, 0, 0, 0);
  glClearDepth(1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glUseProgram(program);
  glUniform1f(glGetUniformLocation(program, "bias"), settings.bias);
  glUniform1f(glGetUniformLocation(program, "slope_bias"), settings.slope_bias);
}

GlFrame render_gl(const Scene& scene, int width, int height, ShadingModel shading, GlPath path,
                  const std::vector<std::pair<std::size_t, Mat4>>& shadow_views) {
  GlContext& gl = GlContext::get();
  gl.make_current(width, height);
  if (!shadow_views.empty() && (path != GlPath::glsl || shading != ShadingModel::phong))
    throw std::runtime_error("the GL reference draws shadows with GLSL Phong shading only");
  if (shadow_views.size() > 2)
    throw std::runtime_error("the GL reference takes at most 2 shadow maps");
  std::vector<std::pair<GLuint, GLuint>> shadow_textures;
  {
    Camera cam = resolve_camera(scene, width, height);
    std::vector<Light> all = resolve_lights(scene, cam);
    for (const auto& [light, matrix] : shadow_views)
      shadow_textures.push_back(
          render_shadow_map(scene, matrix, *all[light].shadow, gl.depth_program()));
  }

  // A float colour target, so that GL's result is read before quantization.
  const ColourTarget target = make_colour_target(GL_RGBA32F, width, height);
  glViewport(0, 0, width, height);
  glDisable(GL_DITHER);
  glClampColor(GL_CLAMP_READ_COLOR, GL_FALSE);

  Camera camera = resolve_camera(scene, width, height);
  std::vector<Light> lights = resolve_lights(scene, camera);
  if (lights.size() > 8) throw std::runtime_error("the GL reference takes at most 8 lights");
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  double top = camera.near * std::tan(camera.fov_y * M_PI / 360), right = top * width / height;
  glFrustum(-right, right, -top, top, camera.near, camera.far);
  float view[16];
  look_at(camera, view);

  GlFrame frame;
  for (int pass = 0; pass < 2; ++pass) {  // 0: colour, 1: object ids
    const bool ids = pass == 1;
    begin_colour_pass(ids ? Rgb{} : scene.image.background);
    glMatrixMode(GL_MODELVIEW);
    glLoadMatrixf(view);
    const bool fixed = path == GlPath::fixed_function && !ids;
    GLuint p = gl.program();
    if (fixed) {
      glUseProgram(0);
      set_fixed_function_lights(scene, lights);
    } else {
      glDisable(GL_LIGHTING);
      glUseProgram(p);
      set_light_uniforms(p, lights);
      for (int i = 0; i < 8; ++i) uniformi(p, at("light_shadow", std::size_t(i)).c_str(), -1);
      for (std::size_t k = 0; k < shadow_views.size(); ++k) {
        const auto& [light, matrix] = shadow_views[k];
        glActiveTexture(GL_TEXTURE0 + GLenum(2 * k));
        glBindTexture(GL_TEXTURE_2D, shadow_textures[k].first);
        uniformi(p, at("shadow_map", k).c_str(), int(2 * k));
        glActiveTexture(GL_TEXTURE0 + GLenum(2 * k + 1));
        glBindTexture(GL_TEXTURE_2D, shadow_textures[k].second);
        uniformi(p, at("shadow_slope", k).c_str(), int(2 * k + 1));
        glUniformMatrix4fv(glGetUniformLocation(p, at("shadow_matrix", k).c_str()), 1, GL_FALSE,
                           &matrix.m[0][0]);
        const ShadowSettings& settings = *lights[light].shadow;
        uniformi(p, at("shadow_radius", k).c_str(),
                 settings.filter == ShadowSettings::Filter::none ? 0 : settings.kernel / 2);
        uniformi(p, at("light_shadow", light).c_str(), ids ? -1 : int(k));
      }
      uniform3(p, "ambient", scene.ambient);
      uniform3(p, "eye", camera.position);
      uniformi(p, "shading",
               shading == ShadingModel::flat ? 0 : (shading == ShadingModel::gouraud ? 1 : 2));
      const Fog& fog = scene.fog;
      uniformi(p, "fog_mode", ids ? 0 : int(fog.mode));
      uniform3(p, "fog_color", fog.color);
      uniform1(p, "fog_start", fog.start);
      uniform1(p, "fog_end", fog.end);
      uniform1(p, "fog_density", fog.density);
    }
    for (std::size_t i = 0; i < scene.instances.size(); ++i) {
      const Instance& inst = scene.instances[i];
      const Material& m = scene.materials[inst.material];
      cull_faces_as(m);
      glPushMatrix();
      glMultMatrixf(&inst.world_from_object.matrix().m[0][0]);
      if (fixed) {
        set_fixed_function_material(m);
      } else {
        set_material_uniforms(p, m);
        glUniformMatrix4fv(glGetUniformLocation(p, "model"), 1, GL_FALSE,
                           &inst.world_from_object.matrix().m[0][0]);
        uniform1(p, "object_id", ids ? float(i + 1) : 0.0f);
      }
      GLuint color_map = 0;
      if (!fixed && m.texture) {
        // The decoded level 0 in linear float, filtered by OpenGL: bilinear,
        // no mip-maps (the cross-check the issue asks for).
        if (m.texture.sampler.filter == TextureFilter::trilinear)
          throw std::runtime_error("the GL reference samples textures without mip-maps");
        const Texture::Level& level = m.texture.image->levels()[0];
        std::vector<Vec4> texels(std::size_t(level.width) * std::size_t(level.height));
        for (std::size_t t = 0; t < texels.size(); ++t) {
          const Rgb c = m.texture.image->texel(level.first + t);
          texels[t] = {c.x, c.y, c.z, 0};
        }
        glActiveTexture(GL_TEXTURE7);
        glGenTextures(1, &color_map);
        glBindTexture(GL_TEXTURE_2D, color_map);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB32F, level.width, level.height, 0, GL_RGBA, GL_FLOAT,
                     texels.data());
        GLint filter = m.texture.sampler.filter == TextureFilter::nearest ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter);
        auto gl_wrap = [](WrapMode w) {
          return w == WrapMode::repeat  ? GL_REPEAT
                 : w == WrapMode::clamp ? GL_CLAMP_TO_EDGE
                                        : GL_MIRRORED_REPEAT;
        };
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, gl_wrap(m.texture.sampler.wrap_u));
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, gl_wrap(m.texture.sampler.wrap_v));
        uniformi(p, "color_map", 7);
      }
      if (!fixed) uniformi(p, "has_color_map", color_map ? 1 : 0);
      draw_mesh(*inst.mesh);
      if (color_map) glDeleteTextures(1, &color_map);
      glPopMatrix();
    }
    glFinish();
    std::vector<float> rgba = read_back(width, height);
    // OpenGL's row 0 is the bottom one.
    if (!ids) {
      frame.color.width = width;
      frame.color.height = height;
      frame.color.pixels.resize(std::size_t(width) * std::size_t(height));
    } else {
      frame.object.resize(std::size_t(width) * std::size_t(height));
    }
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const float* px =
            &rgba[(std::size_t(height - 1 - y) * std::size_t(width) + std::size_t(x)) * 4];
        std::size_t i = std::size_t(y) * std::size_t(width) + std::size_t(x);
        if (ids)
          frame.object[i] = uint32_t(std::lround(px[0]));
        else
          frame.color.pixels[i] = {px[0], px[1], px[2]};
      }
    if (fixed)
      for (int l = 0; l < 8; ++l) glDisable(GL_LIGHT0 + GLenum(l));
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  for (auto [depth_texture, slope_texture] : shadow_textures) {
    glDeleteTextures(1, &depth_texture);
    glDeleteTextures(1, &slope_texture);
  }
  delete_colour_target(target);
  glUseProgram(0);
  return frame;
}

}  // namespace illum::test
