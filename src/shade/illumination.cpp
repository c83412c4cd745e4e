#include "shade/illumination.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

namespace illum {

namespace {

// A batch of vectors as three arrays of floats.
struct Lanes {
  float x[kBatchSize], y[kBatchSize], z[kBatchSize];
  void set(const Vec3* v, int count) {
    for (int i = 0; i < count; ++i) {
      x[i] = v[i].x;
      y[i] = v[i].y;
      z[i] = v[i].z;
    }
  }
};

}  // namespace

void sum_lights(std::span<const Light> lights, const Brdf& brdf, const SurfaceBatch& surface,
                LightSums& out, std::span<const float* const> visibility,
                const CookTorranceTexels* texels) {
  const int n = surface.count;
  for (int i = 0; i < n; ++i) out.diffuse[i] = out.specular[i] = {};
  std::visit(
      [&](const auto& model) {
        IncidentBatch incident;
        // The normals and view directions in lanes, for models with `factors`.
        constexpr bool lanes = requires(const LaneInputs& in, float* f) {
          model.factors(in, f, f);
        };
        Lanes normal, to_viewer, to_light;
        if constexpr (lanes) {
          normal.set(surface.normal, n);
          to_viewer.set(surface.to_viewer, n);
        }
        for (std::size_t l = 0; l < lights.size(); ++l) {
          std::visit([&](const auto& kind) { kind.incident(surface.position, n, incident); },
                     lights[l].kind);
          if (l < visibility.size() && visibility[l])
            for (int i = 0; i < n; ++i) incident.arriving[i] *= visibility[l][i];
          if constexpr (lanes) {
            to_light.set(incident.to_light, n);
            const LaneInputs in{n,          normal.x,   normal.y,    normal.z,    to_light.x,
                                to_light.y, to_light.z, to_viewer.x, to_viewer.y, to_viewer.z};
            float diffuse[kBatchSize], specular[kBatchSize];
            model.factors(in, diffuse, specular);
            const Reflectance tint = model.tints();
            for (int i = 0; i < n; ++i) {
              out.diffuse[i] += incident.arriving[i] * tint.diffuse * diffuse[i];
              out.specular[i] += incident.arriving[i] * tint.specular * specular[i];
            }
            continue;
          }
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
