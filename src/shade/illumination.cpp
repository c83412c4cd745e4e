#include "shade/illumination.h"

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/assert.h"
#include "core/simd_clones.h"
#include "light/incident_lanes.h"
#include "shade/environment_shading.h"

namespace illum {

namespace {

// The sums over the lights in lanes: diffuse (r, g, b) and specular (r, g, b).
struct SumLanes {
  float d[3][kBatchSize], s[3][kBatchSize];
};

// std::visit through direct calls (a chain of index compares) rather than a
// table of function pointers, so that every alternative can be inlined into
// each clone of sum_lights below.
template <class Variant, class F, std::size_t... I>
ILLUM_INLINE inline void visit_directly(const Variant& v, F&& f, std::index_sequence<I...>) {
  (void)((v.index() == I ? (f(*std::get_if<I>(&v)), true) : false) || ...);
}
template <class Variant, class F>
ILLUM_INLINE inline void visit_directly(const Variant& v, F&& f) {
  visit_directly(v, f, std::make_index_sequence<std::variant_size_v<Variant>>());
}

// One light's Incident at every point of the batch, dimmed by its lit
// fraction where shadows give one.
ILLUM_INLINE inline void light_up(const Light& light, std::span<const float* const> visibility,
                                  std::size_t l, const VectorLanes& position, int n,
                                  IncidentBatch& incident) {
  visit_directly(light.kind, [&](const auto& kind)
                                 ILLUM_INLINE { incident_lanes(kind, position, n, incident); });
  if (l < visibility.size() && visibility[l])
    for (int i = 0; i < n; ++i) incident.falloff[i] *= visibility[l][i];
}

// The Phong family (FactoredModel): the bracket as k_d and k_s times two
// factors, every loop in lanes.
// `factors_at(n, s, v)` is the model's factors.
template <FactoredModel Model, class Factors>
ILLUM_INLINE inline void sum_factored(const Model& model, Factors&& factors_at,
                                      std::span<const Light> lights, const SurfaceBatch& surface,
                                      LightSums& out, std::span<const float* const> visibility) {
  const int n = surface.count;
  const VectorLanes &normal = surface.normal, &to_viewer = surface.to_viewer;
  SumLanes sum;
  for (int i = 0; i < n; ++i)
    sum.d[0][i] = sum.d[1][i] = sum.d[2][i] = sum.s[0][i] = sum.s[1][i] = sum.s[2][i] = 0;
  const Reflectance tint = model.tints();
  IncidentBatch incident;
  for (std::size_t l = 0; l < lights.size(); ++l) {
    light_up(lights[l], visibility, l, surface.position, n, incident);
    const VectorLanes& s = incident.to_light;
    const Rgb d = incident.radiance * tint.diffuse, sp = incident.radiance * tint.specular;
    for (int i = 0; i < n; ++i) {
      const ReflectanceFactors f = factors_at(normal[i], s[i], to_viewer[i]);
      const float wd = incident.falloff[i] * f.diffuse;
      const float ws = incident.falloff[i] * f.specular;
      sum.d[0][i] += d.x * wd;
      sum.d[1][i] += d.y * wd;
      sum.d[2][i] += d.z * wd;
      sum.s[0][i] += sp.x * ws;
      sum.s[1][i] += sp.y * ws;
      sum.s[2][i] += sp.z * ws;
    }
  }
  for (int i = 0; i < n; ++i) {
    out.diffuse[i] = {sum.d[0][i], sum.d[1][i], sum.d[2][i]};
    out.specular[i] = {sum.s[0][i], sum.s[1][i], sum.s[2][i]};
  }
}

// A model with a specular exponent has its power chosen once for the
// batch: repeated squaring where the exponent is whole (fast::with_power).
template <FactoredModel Model>
ILLUM_INLINE inline void sum_factored(const Model& model, std::span<const Light> lights,
                                      const SurfaceBatch& surface, LightSums& out,
                                      std::span<const float* const> visibility) {
  if constexpr (requires { model.shininess; }) {
    fast::with_power(model.shininess, [&](auto power) ILLUM_INLINE {
      const auto factors_at = [&](Vec3 n, Vec3 s, Vec3 v)
                                  ILLUM_INLINE { return model.factors(n, s, v, power); };
      sum_factored(model, factors_at, lights, surface, out, visibility);
    });
  } else {
    const auto factors_at = [&](Vec3 n, Vec3 s, Vec3 v)
                                ILLUM_INLINE { return model.factors(n, s, v); };
    sum_factored(model, factors_at, lights, surface, out, visibility);
  }
}

// Any other model: reflect() point by point, with each point's texels
// where the model takes them.
template <class Model>
ILLUM_INLINE inline void sum_per_point(const Model& model, std::span<const Light> lights,
                                       const SurfaceBatch& surface, LightSums& out,
                                       std::span<const float* const> visibility,
                                       const SurfaceTexels* texels) {
  const int n = surface.count;
  for (int i = 0; i < n; ++i) out.diffuse[i] = out.specular[i] = {};
  IncidentBatch incident;
  for (std::size_t l = 0; l < lights.size(); ++l) {
    light_up(lights[l], visibility, l, surface.position, n, incident);
    auto add = [&](const auto& at_point, int i) {
      Reflectance r =
          at_point.reflect(surface.normal[i], incident.to_light[i], surface.to_viewer[i]);
      const Rgb arriving = incident.arriving(i);
      out.diffuse[i] += arriving * r.diffuse;
      out.specular[i] += arriving * r.specular;
    };
    if constexpr (TexturedModel<Model>) {
      if (texels) {
        for (int i = 0; i < n; ++i)
          add(model.textured(texels->base_color[i], texels->roughness[i], texels->metallic[i]), i);
        continue;
      }
    }
    for (int i = 0; i < n; ++i) add(model, i);
  }
}

}  // namespace

// The lighting loops vectorize. With GCC on x86-64 the whole of sum_lights,
// every model and light inlined into it, is built three times, for the
// baseline's SSE2, for AVX2 and for AVX-512, and the processor's is chosen
// when the program starts (function multi-versioning, src/core/simd_clones.h).
// None fuses a multiply-add (-ffp-contract=off): each lane computes the same
// operations either way, so images do not depend on the processor.
ILLUM_LANES void sum_lights(std::span<const Light> lights, const Brdf& brdf,
                            const SurfaceBatch& surface, LightSums& out,
                            std::span<const float* const> visibility, const SurfaceTexels* texels) {
  ILLUM_ASSERT(visibility.empty() || visibility.size() == lights.size(),
               "lit fractions, when given, are given per light");
  ILLUM_ASSERT(surface.count >= 0 && surface.count <= kBatchSize, "a batch fits its lanes");
  visit_directly(brdf, [&](const auto& model) ILLUM_INLINE {
    if constexpr (FactoredModel<std::decay_t<decltype(model)>>)
      sum_factored(model, lights, surface, out, visibility);
    else
      sum_per_point(model, lights, surface, out, visibility, texels);
  });
}

void illuminate_split(std::span<const Light> lights, const IndirectLight& indirect,
                      const Material& material, const SurfaceBatch& surface, Rgb* diffuse,
                      Rgb* specular, std::span<const float* const> visibility,
                      const SurfaceTexels* texels) {
  LightSums sums;
  sum_lights(lights, material.brdf, surface, sums, visibility, texels);
  const Rgb ambient_term = indirect.ambient * material.ka;
  for (int i = 0; i < surface.count; ++i) {
    Rgb ambient = texels ? ambient_term * texels->base_color[i] : ambient_term;
    if (indirect.occlusion) ambient = ambient * indirect.occlusion[i];
    diffuse[i] = ambient + sums.diffuse[i];
    specular[i] = sums.specular[i];
  }
  if (indirect.environment)
    add_environment(*indirect.environment, material.brdf, surface, texels, indirect.occlusion,
                    diffuse, specular);
}

void illuminate_terms(std::span<const Light> lights, const IndirectLight& indirect,
                      const Material& material, const SurfaceBatch& surface, EquationTerms* out,
                      std::span<const float* const> visibility, const SurfaceTexels* texels) {
  LightSums sums;
  sum_lights(lights, material.brdf, surface, sums, visibility, texels);
  const Rgb ambient_term = indirect.ambient * material.ka;
  BatchArray<Rgb> environment_diffuse, environment_specular;
  for (int i = 0; i < surface.count; ++i) {
    Rgb ambient = texels ? ambient_term * texels->base_color[i] : ambient_term;
    if (indirect.occlusion) ambient = ambient * indirect.occlusion[i];
    out[i][kAmbientPart] = ambient;
    out[i][kDiffusePart] = sums.diffuse[i];
    out[i][kSpecularPart] = sums.specular[i];
    environment_diffuse[i] = environment_specular[i] = {};
  }
  if (indirect.environment)
    add_environment(*indirect.environment, material.brdf, surface, texels, indirect.occlusion,
                    environment_diffuse, environment_specular);
  for (int i = 0; i < surface.count; ++i) {
    out[i][kEnvironmentDiffusePart] = environment_diffuse[i];
    out[i][kEnvironmentSpecularPart] = environment_specular[i];
  }
}

void illuminate(std::span<const Light> lights, const IndirectLight& indirect,
                const Material& material, const SurfaceBatch& surface, Rgb* out,
                std::span<const float* const> visibility) {
  BatchArray<Rgb> diffuse, specular;
  illuminate_split(lights, indirect, material, surface, diffuse, specular, visibility);
  for (int i = 0; i < surface.count; ++i) out[i] = diffuse[i] + specular[i];
}

float fog_factor(const Fog& fog, float z) {
  switch (fog.mode) {
    case FogMode::linear:
      return std::clamp((fog.end - z) / (fog.end - fog.start), 0.0f, 1.0f);
    case FogMode::exp:
      return std::exp(-fog.density * z);
    case FogMode::exp2: {
      float dz = fog.density * z;
      return std::exp(-dz * dz);
    }
    case FogMode::none:
      break;
  }
  return 1;
}

}  // namespace illum
