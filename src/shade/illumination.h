// The illumination equation of the spec (and the lecture's "putting it all
// together"), evaluated for a batch of surface points:
//   I = I_a k_a + sum over lights of f_att spot I_light (k_d max(n.s,0) + k_s S).
// Flat, Gouraud and Phong shading differ only in where they call it: once per
// triangle, once per vertex, once per pixel (style note 3).
#pragma once

#include <span>

#include "core/batch.h"
#include "illum/light.h"
#include "illum/scene.h"
#include "render/frame.h"
#include "shade/equation_terms.h"

namespace illum {

// Structure of arrays, the lighting loops' layout: surface.normal[i] reads
// point i's normal, surface.normal.set(i, n) writes it.
struct SurfaceBatch {
  int count = 0;
  VectorLanes position;
  VectorLanes normal;     // unit, facing the side being lit
  VectorLanes to_viewer;  // v, unit
};

// The sums over the lights, kept apart for OpenGL's separate specular colour.
struct LightSums {
  BatchArray<Rgb> diffuse;
  BatchArray<Rgb> specular;
};

// The texels a textured material reads at each point, for the models that
// vary per pixel with them (TexturedModel, illum/brdf.h): base colour, and
// the metallic-roughness map's roughness (green) and metallic (blue).
struct SurfaceTexels {
  BatchArray<Rgb> base_color;
  BatchArray<float> roughness;
  BatchArray<float> metallic;
};

// Dispatches once per light and once on the material's model for the whole
// batch: no per-pixel switch on types. visibility[i], when given and not
// null, scales light i's light at each point: its lit fraction (shadows).
// With `texels`, a TexturedModel is evaluated with each point's texels.
void sum_lights(std::span<const Light> lights, const Brdf& brdf, const SurfaceBatch& surface,
                LightSums& out, std::span<const float* const> visibility = {},
                const SurfaceTexels* texels = nullptr);

// The light that arrives from all around rather than from a light source:
// I_a, and the environment where the scene has one (spec, "Additions:
// environment light"). `occlusion`, where given, scales both at each point
// of the batch (the occlusion map's red channel).
struct IndirectLight {
  Rgb ambient;
  const EnvironmentLight* environment = nullptr;
  const float* occlusion = nullptr;
  IndirectLight(Rgb ambient_light, const EnvironmentLight* environment_light = nullptr,
                const float* occlusion_at = nullptr)
      : ambient(ambient_light), environment(environment_light), occlusion(occlusion_at) {}
};

// A frame's indirect light, without occlusion.
inline IndirectLight indirect_light(const Frame& frame) {
  return {frame.ambient, frame.environment ? &*frame.environment : nullptr};
}

// The equation split as texturing needs it (spec, "Gouraud with a texture"):
// diffuse = I_a k_a + the lights' diffuse terms, which a texel multiplies, and
// specular = the lights' specular terms, added after; the environment's
// terms go to each part alike. Unclamped. With `texels` (a TexturedModel),
// they are already in both parts: the base-colour texel multiplies k_a and
// the model.
void illuminate_split(std::span<const Light> lights, const IndirectLight& indirect,
                      const Material& material, const SurfaceBatch& surface, Rgb* diffuse,
                      Rgb* specular, std::span<const float* const> visibility = {},
                      const SurfaceTexels* texels = nullptr);

// The equation by light group (LightGroups, spec "Gouraud with shadows"):
// store(0, diffuse, specular) receives illuminate_split's parts for I_a k_a
// (and the environment, which casts no shadow) and the unshadowed lights,
// store(1 + j, diffuse, specular) the sums of shadowed light j alone, to
// be scaled later by its lit fraction.
template <class Store>
void illuminate_groups(const LightGroups& groups, const IndirectLight& indirect,
                       const Material& material, const SurfaceBatch& surface, Store&& store) {
  BatchArray<Rgb> diffuse, specular;
  illuminate_split(groups.unshadowed, indirect, material, surface, diffuse, specular);
  store(0, diffuse, specular);
  for (std::size_t j = 0; j < groups.shadowed.size(); ++j) {
    LightSums sums;
    sum_lights(std::span(&groups.shadowed[j], 1), material.brdf, surface, sums);
    store(1 + int(j), sums.diffuse, sums.specular);
  }
}

// illuminate_split, its terms apart: out[i] for each point of the batch.
void illuminate_terms(std::span<const Light> lights, const IndirectLight& indirect,
                      const Material& material, const SurfaceBatch& surface, EquationTerms* out,
                      std::span<const float* const> visibility = {},
                      const SurfaceTexels* texels = nullptr);

// illuminate_groups, its terms apart: store(k, terms) for each group k as
// illuminate_groups has them (the shadowed groups' ambient and environment
// parts are zero).
template <class Store>
void illuminate_group_terms(const LightGroups& groups, const IndirectLight& indirect,
                            const Material& material, const SurfaceBatch& surface, Store&& store) {
  EquationTerms terms[kBatchSize];
  illuminate_terms(groups.unshadowed, indirect, material, surface, terms);
  store(0, terms);
  const IndirectLight none{{}};
  for (std::size_t j = 0; j < groups.shadowed.size(); ++j) {
    illuminate_terms(std::span(&groups.shadowed[j], 1), none, material, surface, terms);
    store(1 + int(j), terms);
  }
}

// I for each point of the batch, unclamped.
void illuminate(std::span<const Light> lights, const IndirectLight& indirect,
                const Material& material, const SurfaceBatch& surface, Rgb* out,
                std::span<const float* const> visibility = {});

// Atmospheric attenuation (lecture; spec "Then fog"): the fraction f of the
// surface colour that survives the eye-to-surface distance.
float fog_factor(const Fog& fog, float eye_distance);
inline Rgb apply_fog(const Fog& fog, Rgb color, float eye_distance) {
  if (fog.mode == FogMode::none) return color;
  float f = fog_factor(fog, eye_distance);
  return color * f + fog.color * (1 - f);
}

}  // namespace illum
