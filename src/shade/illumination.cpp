#include "shade/illumination.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace illum {

void sum_lights(std::span<const Light> lights, const Brdf& brdf, const SurfaceBatch& surface,
                LightSums& out, std::span<const float* const> visibility,
                const CookTorranceTexels* texels) {
  const int n = surface.count;
  for (int i = 0; i < n; ++i) out.diffuse[i] = out.specular[i] = {};
  std::visit(
      [&](const auto& model) {
        IncidentBatch incident;
        for (std::size_t l = 0; l < lights.size(); ++l) {
          std::visit([&](const auto& kind) { kind.incident(surface.position, n, incident); },
                     lights[l].kind);
          if (l < visibility.size() && visibility[l])
            for (int i = 0; i < n; ++i) incident.arriving[i] *= visibility[l][i];
          auto add = [&](const auto& at_point, int i) {
            Reflectance r =
                at_point.reflect(surface.normal[i], incident.to_light[i], surface.to_viewer[i]);
            out.diffuse[i] += incident.arriving[i] * r.diffuse;
            out.specular[i] += incident.arriving[i] * r.specular;
          };
          if constexpr (std::is_same_v<std::decay_t<decltype(model)>, CookTorrance>) {
            if (texels) {
              for (int i = 0; i < n; ++i)
                add(model.textured(texels->base_color[i], texels->roughness[i],
                                   texels->metallic[i]),
                    i);
              continue;
            }
          }
          for (int i = 0; i < n; ++i) add(model, i);
        }
      },
      brdf);
}

void illuminate_split(std::span<const Light> lights, Rgb ambient, const Material& material,
                      const SurfaceBatch& surface, Rgb* diffuse, Rgb* specular,
                      std::span<const float* const> visibility, const CookTorranceTexels* texels) {
  LightSums sums;
  sum_lights(lights, material.brdf, surface, sums, visibility, texels);
  Rgb ambient_term = ambient * material.ka;
  for (int i = 0; i < surface.count; ++i) {
    diffuse[i] = (texels ? ambient_term * texels->base_color[i] : ambient_term) + sums.diffuse[i];
    specular[i] = sums.specular[i];
  }
}

void illuminate(std::span<const Light> lights, Rgb ambient, const Material& material,
                const SurfaceBatch& surface, Rgb* out, std::span<const float* const> visibility) {
  BatchArray<Rgb> diffuse, specular;
  illuminate_split(lights, ambient, material, surface, diffuse, specular, visibility);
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
