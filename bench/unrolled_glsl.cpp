#include "unrolled_glsl.h"

#include <cstdio>
#include <stdexcept>

#include "../tests/gl_reference.h"
#include "core/overloaded.h"

namespace illum::bench {

std::string glsl_float(float value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", double(value));
  std::string s = text;
  if (s.find_first_of(".en") == std::string::npos) s += ".0";
  return s;
}

std::string glsl_vec3(Vec3 v) {
  return "vec3(" + glsl_float(v.x) + ", " + glsl_float(v.y) + ", " + glsl_float(v.z) + ")";
}

namespace {

struct Reflectance {
  Rgb kd{}, ks{};
  float shininess = 0;
  int model = 0;  // tests/gl_reference.h's model_kind
};

Reflectance reflectance(const Material& m) {
  Reflectance r;
  r.model = test::model_kind(m.brdf);
  auto specular = [&](Rgb kd, Rgb ks, float shininess) {
    r.kd = kd;
    r.ks = ks;
    r.shininess = shininess;
  };
  std::visit(Overloaded{[&](const Lambert& b) { specular(b.kd, {}, 0); },
                        [&](const Phong& b) { specular(b.kd, b.ks, b.shininess); },
                        [&](const BlinnPhong& b) { specular(b.kd, b.ks, b.shininess); },
                        [&](const CookTorrance&) {
                          throw std::runtime_error("no written-out Cook-Torrance");
                        }},
             m.brdf);
  return r;
}

// The bracket of the equation, k_d texel (n.s) + k_s S, for n.s > 0.
std::string bracket_glsl(const Reflectance& r) {
  const std::string diffuse = glsl_vec3(r.kd) + " * texel * ns";
  const bool specular = r.model != 0 && (r.ks.x != 0 || r.ks.y != 0 || r.ks.z != 0);
  std::string body;
  if (!specular) {
    body = "  return " + diffuse + ";\n";
  } else {
    const std::string power =
        r.shininess == 0 ? "1.0" : "pow(max(x, 0.0), " + glsl_float(r.shininess) + ")";
    body = "  float x = " +
           std::string(r.model == 1 ? "dot(2.0 * ns * n - s, v)" : "dot(n, normalize(s + v))") +
           ";\n  float S = " + power + ";\n";
    // The reference's guard against normalizing s + v = 0.
    if (r.model == 2) body += "  if (dot(s + v, s + v) == 0.0) S = 0.0;\n";
    body += "  return " + diffuse + " + " + glsl_vec3(r.ks) + " * S;\n";
  }
  return "vec3 bracket(vec3 n, vec3 s, vec3 v, float ns) {\n" + body + "}\n";
}

// The factor f_att of a positioned light, 1 / (k_c + k_l d + k_q d^2),
// without the terms that are 0.
std::string attenuation_glsl(const Attenuation& a) {
  if (a.constant == 1 && a.linear == 0 && a.quadratic == 0) return "1.0";
  std::string sum = glsl_float(a.constant);
  if (a.linear != 0) sum += " + " + glsl_float(a.linear) + " * dist";
  if (a.quadratic != 0) sum += " + " + glsl_float(a.quadratic) + " * dist * dist";
  return "1.0 / (" + sum + ")";
}

std::string light_glsl(const Light& light, int shadow) {
  const std::optional<OpenGlLight> terms = light.opengl();
  if (!terms) throw std::runtime_error("no OpenGL terms for a " + std::string(light.type()));
  const OpenGlLight& gl = *terms;
  std::string s;
  if (gl.is_directional()) {
    s = "    vec3 s = " + glsl_vec3(gl.position.xyz()) + ";\n    float k = 1.0;\n";
  } else {
    s = "    vec3 d = " + glsl_vec3(gl.position.xyz()) +
        " - p;\n    float dist = length(d);\n    vec3 s = d / dist;\n    float k = " +
        attenuation_glsl(gl.attenuation) + ";\n";
    if (gl.is_spot()) {
      const std::string cone =
          gl.spot_exponent == 0 ? "1.0" : "pow(max(c, 0.0), " + glsl_float(gl.spot_exponent) + ")";
      s += "    float c = dot(-s, " + glsl_vec3(gl.spot_direction) + ");\n    k *= c < " +
           glsl_float(gl.spot_cos_cutoff) + " ? 0.0 : " + cone + ";\n";
    }
  }
  s += "    float ns = dot(n, s);\n    if (ns > 0.0) {\n";
  if (shadow >= 0) s += "      k *= lit_fraction" + std::to_string(shadow) + "(p);\n";
  s += "      sum += k * " + glsl_vec3(light.radiance()) + " * bracket(n, s, v, ns);\n    }\n";
  return "  {\n" + s + "  }\n";
}

// Percentage-closer filtering as the reference's lit_fraction, with the
// map's size and kernel baked in ($K the map, $R the radius, $N the size).
const char* kLitFraction = R"glsl(
float lit_fraction$K(vec3 p) {
  vec4 c = shadow_matrix[$K] * vec4(p, 1.0);
  if (c.w <= 0.0) return 1.0;
  vec3 ndc = c.xyz / c.w;
  float z = ndc.z * 0.5 + 0.5;
  if (z > 1.0) return 1.0;
  const ivec2 size = ivec2($N);
  vec2 tc = (ndc.xy * 0.5 + 0.5) * vec2(size);
  if (any(lessThan(tc, vec2(0.0))) || any(greaterThanEqual(tc, vec2(size)))) return 1.0;
  ivec2 centre = ivec2(floor(tc));
  float own = texelFetch(shadow_slope[$K], centre, 0).r;
  float lit = 0.0;
  for (int dy = -$R; dy <= $R; ++dy)
    for (int dx = -$R; dx <= $R; ++dx) {
      ivec2 t = clamp(centre + ivec2(dx, dy), ivec2(0), size - 1);
      float reach = float(abs(dx) + abs(dy)) * max(own, texelFetch(shadow_slope[$K], t, 0).r);
      lit += z <= texelFetch(shadow_map[$K], t, 0).r + reach ? 1.0 : 0.0;
    }
  return lit / float((2 * $R + 1) * (2 * $R + 1));
}
)glsl";

std::string lit_fraction_glsl(std::size_t k, int radius, int resolution) {
  std::string s = kLitFraction;
  const std::pair<const char*, std::string> values[] = {{"$K", std::to_string(k)},
                                                        {"$R", std::to_string(radius)},
                                                        {"$N", std::to_string(resolution)}};
  for (const auto& [key, value] : values)
    for (std::size_t at = s.find(key); at != std::string::npos; at = s.find(key, at))
      s.replace(at, 2, value);
  return s;
}

}  // namespace

std::string unrolled_lighting_glsl(const Material& material, const std::vector<Light>& lights,
                                   Rgb ambient, const std::vector<ShadowLookup>& shadows) {
  std::string out = "vec3 texel = vec3(1.0);\n" + bracket_glsl(reflectance(material));
  if (!shadows.empty()) {
    std::string n = std::to_string(shadows.size());
    n.insert(0, 1, '[').push_back(']');
    out += "uniform sampler2D shadow_map" + n + ", shadow_slope" + n +
           ";\nuniform mat4 shadow_matrix" + n + ";\n";
  }
  std::vector<int> shadow_of(lights.size(), -1);
  for (std::size_t k = 0; k < shadows.size(); ++k) {
    out += lit_fraction_glsl(k, shadows[k].radius, shadows[k].resolution);
    shadow_of[shadows[k].light] = int(k);
  }
  out += "vec3 illuminate(vec3 p, vec3 n, vec3 v) {\n  vec3 sum = " +
         glsl_vec3(ambient * material.ka) + " * texel;\n";
  for (std::size_t i = 0; i < lights.size(); ++i) out += light_glsl(lights[i], shadow_of[i]);
  return out + "  return sum;\n}\n";
}

}  // namespace illum::bench
