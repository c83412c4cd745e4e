// What a light type is asked by the renderer, in the terms every type
// answers in. A light type (illum/light/<type>.h, registered in
// illum/light_types.h) is a struct with
//   kType                the scene file's `type`,
//   radiance             I_light, the light's colour times its intensity,
//   at(p)                the Incident light at world point p,
//   shadow_coverage()    what its shadow map must cover,
//   opengl()             its OpenGL 1.x glLight parameters, if it has them,
//   move(point, dir)     itself carried along by a motion of the world;
// the LightType concept of illum/light.h checks each one, so a type that
// misses one fails to compile.
// A type may also offer simple() and at<true>(p): where simple() holds for
// its parameters, at<true>() gives at()'s floats with less arithmetic, and
// the lighting loops use it for the whole batch (PointLight, SpotLight).
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>
#include <variant>

#include "illum/math.h"

namespace illum {

// The light arriving at a surface point from one light: the factors in front
// of the bracket of the illumination equation (spec, scene-format.md),
//   I = I_a k_a + sum over lights of f_att spot I_light (k_d max(n.s, 0) + k_s S).
struct Incident {
  Vec3 to_light;  // s, unit (0 at a positioned light's own position)
  float falloff;  // f_att * spot; the light arriving is falloff * radiance
};

// Shared keys of the positioned lights. attenuation = [k_c, k_l, k_q]; the
// extension `range` (glTF's KHR_lights_punctual) fades the light to 0 there.
struct Attenuation {
  float constant = 1, linear = 0, quadratic = 0;
  float range = 0;  // 0: unbounded

  // Lecture: f_att ~ 1/d; spec: f_att = 1 / (k_c + k_l d + k_q d^2); with a
  // range, times KHR_lights_punctual's window clamp(1 - (d / range)^4, 0, 1).
  // Branch-free, so that the lights' loops vectorize.
  //
  // With kConstant, where is_constant() holds (the default, no attenuation),
  // the same float without the divisions: the denominator k_c + 0 d + 0 d d
  // is k_c where d is finite and NaN where it is not, as 1/k_c + 0 d is.
  template <bool kConstant = false>
  [[gnu::always_inline]] float factor(float d) const {
    if constexpr (kConstant) return 1.0f / constant + 0.0f * d;
    const float f = 1.0f / (constant + linear * d + quadratic * d * d);
    const float r = d / (range > 0 ? range : 1.0f), r2 = r * r;
    const float window = std::clamp(1 - r2 * r2, 0.0f, 1.0f);
    return range > 0 ? f * window : f;
  }
  // Whether factor<true>() is factor(): k_l = k_q = 0, no range, and k_c > 0
  // (so that k_c + 0 is k_c whatever the zeros' signs).
  bool is_constant() const { return constant > 0 && linear == 0 && quadratic == 0 && !(range > 0); }
};

// The unit direction from p toward `position` and the distance: s and d of
// the positioned lights (s = 0 at the light itself).
struct Toward {
  Vec3 direction;
  float distance;
};
[[gnu::always_inline]] inline Toward toward(Vec3 position, Vec3 p) {
  const float dx = position.x - p.x, dy = position.y - p.y, dz = position.z - p.z;
  const float d = std::sqrt(dx * dx + dy * dy + dz * dz);
  const float inv = d > 0 ? 1.0f / d : 0.0f;
  return {{dx * inv, dy * inv, dz * inv}, d};
}

// What a light's shadow map must cover (lecture, "Shadow buffering": the
// scene as seen from the light source). The shadow pass fits a projection
// of each kind to the scene.
struct ParallelRays {  // one orthographic view along the rays
  Vec3 direction;      // unit, the way the light travels
};
struct ConeOfRays {  // one perspective view, or a cube when the cone is too wide
  Vec3 apex;
  Vec3 axis;  // unit, where the cone points
  float cos_half_angle;
};
struct RaysFromPoint {  // a cube map of six views around the point
  Vec3 position;
};
using ShadowCoverage = std::variant<ParallelRays, ConeOfRays, RaysFromPoint>;

// A light as OpenGL 1.x's glLight parameters (GL 2.1 spec, section 2.14.1
// and table 6.11; GLSL 1.20's gl_LightSourceParameters): what the tests'
// OpenGL reference and the llvmpipe benchmark give Mesa. A point light is
// a spot light of cutoff 180; a directional light has position.w = 0.
struct OpenGlLight {
  Vec4 position;                  // w = 0: the direction toward the light
  Vec3 spot_direction{0, 0, -1};  // unit
  float spot_exponent = 0;
  float spot_cutoff = 180;  // degrees; 180: no cone
  float spot_cos_cutoff = -1;
  Attenuation attenuation;  // the range is illum's: OpenGL has none
  bool is_directional() const { return position.w == 0; }
  bool is_spot() const { return spot_cutoff != 180; }
};

// The two maps a light's move() takes: where a point of the world goes, and
// where a direction turns.
using PointMap = std::function<Vec3(Vec3)>;
using DirectionMap = std::function<Vec3(Vec3)>;

}  // namespace illum
