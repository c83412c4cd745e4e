#include "shade/environment_shading.h"

#include <algorithm>
#include <variant>

namespace illum {

namespace {

// The mirror direction of v about n: the axis of the Phong lobe and of the
// split sum's GGX lobe.
Vec3 reflected(Vec3 n, Vec3 v) {
  return n * (2 * dot(n, v)) - v;
}

struct EnvironmentTerms {
  Rgb diffuse, specular;
};

// Spec: "cook-torrance adds the GGX lobe's reflection of the environment
// about n and v (the split-sum approximation)", here Karis 2013's, with
// Fdez-Aguera 2019's multiple scattering ("A Multiple-Scattering Microfacet
// Model for Real-Time Image-based Lighting", eq. 16-18), which three.js and
// Filament add to image-based light: what a single bounce loses,
// E_ms = 1 - E_ss, returns as irradiance tinted by F_ms. A white metal in a
// white furnace then reflects all of it at every roughness. The diffuse
// lobe takes what the specular lobe leaves (Fdez-Aguera eq. 19).
EnvironmentTerms respond(const EnvironmentLight& env, const CookTorrance& model, Vec3 n, Vec3 v) {
  const float n_dot_v = std::max(dot(n, v), 1e-4f);
  const float roughness = std::sqrt(model.alpha);
  const Vec2 ab = env.split_sum(n_dot_v, roughness);
  const Rgb f0 = model.f0();
  const Rgb single = f0 * ab.x + Rgb{1, 1, 1} * ab.y;
  const float e_ms = 1 - (ab.x + ab.y);
  const Rgb f_avg = f0 + (Rgb{1, 1, 1} - f0) * (1.0f / 21);
  const Rgb f_ms = {single.x * f_avg.x / (1 - f_avg.x * e_ms),
                    single.y * f_avg.y / (1 - f_avg.y * e_ms),
                    single.z * f_avg.z / (1 - f_avg.z * e_ms)};
  const Rgb multiple = f_ms * e_ms;
  const Rgb irradiance = env.irradiance(n);
  const Rgb diffuse_colour = model.base_color * (1 - model.metallic);
  // The lobe's dominant direction leans from r toward n as it widens
  // (Lagarde and de Rousiers 2014, "Moving Frostbite to PBR", listing 21,
  // whose lean 1 - s (sqrt(s) + alpha), s = 1 - alpha, is a fit), here
  // scaled by 2 sqrt(1 - n.v): the off-specular shift is small facing the
  // viewer and large at grazing views. Fitted on one map at roughness 0.5
  // and checked on another at 0.3 and 0.75 against Monte Carlo references
  // (docs/architecture.md, "Environment light"): better than Frostbite's
  // in every case measured, 11/255 -> 3/255 at a rough silhouette.
  const float smooth = 1 - model.alpha;
  const float lean = (1 - smooth * (std::sqrt(smooth) + model.alpha)) * 2 * std::sqrt(1 - n_dot_v);
  const Vec3 dominant = normalize(lerp(reflected(n, v), n, std::min(lean, 1.0f)));
  return {diffuse_colour * (Rgb{1, 1, 1} - single - multiple) * irradiance,
          single * env.ggx(dominant, roughness) + multiple * irradiance};
}

// Spec: "phong and blinn-phong add k_s times the environment prefiltered
// with their cosine-power lobe around r". Blinn-Phong's lobe about h of
// exponent p is close to Phong's about r of exponent p / 4 (Fisher and Woo
// 1994, "R.E versus N.H specular highlights").
EnvironmentTerms respond(const EnvironmentLight& env, const Phong& model, Vec3 n, Vec3 v) {
  return {model.kd * env.irradiance(n),
          model.ks * env.cosine_power(reflected(n, v), model.shininess)};
}
EnvironmentTerms respond(const EnvironmentLight& env, const BlinnPhong& model, Vec3 n, Vec3 v) {
  return {model.kd * env.irradiance(n),
          model.ks * env.cosine_power(reflected(n, v), model.shininess / 4)};
}
// Spec: "Lambert adds only the diffuse term", k_d E(n) / pi.
EnvironmentTerms respond(const EnvironmentLight& env, const Lambert& model, Vec3 n, Vec3) {
  return {model.kd * env.irradiance(n), {}};
}

}  // namespace

void add_environment(const EnvironmentLight& environment, const Brdf& brdf,
                     const SurfaceBatch& surface, const SurfaceTexels* texels,
                     const float* occlusion, Rgb* diffuse, Rgb* specular) {
  std::visit(
      [&](const auto& model) {
        for (int i = 0; i < surface.count; ++i) {
          EnvironmentTerms t;
          if constexpr (TexturedModel<std::decay_t<decltype(model)>>) {
            t = texels ? respond(environment,
                                 model.textured(texels->base_color[i], texels->roughness[i],
                                                texels->metallic[i]),
                                 surface.normal[i], surface.to_viewer[i])
                       : respond(environment, model, surface.normal[i], surface.to_viewer[i]);
          } else {
            t = respond(environment, model, surface.normal[i], surface.to_viewer[i]);
          }
          const float o = occlusion ? occlusion[i] : 1.0f;
          diffuse[i] += t.diffuse * o;
          specular[i] += t.specular * o;
        }
      },
      brdf);
}

}  // namespace illum
