// The environment's part of the illumination equation (spec, "Additions:
// environment light"), for a batch of surface points: each model's
// response to light from every direction, read from the prefiltered map.
#pragma once

#include "environment/environment_lighting.h"
#include "illum/brdf.h"
#include "shade/illumination.h"

namespace illum {

// Adds the environment's diffuse term to diffuse[i] (a colour texel
// multiplies it, as k_d's) and its specular term to specular[i], each
// times occlusion[i] where given. With `texels`, a TexturedModel responds
// with each point's texels.
void add_environment(const EnvironmentLight& environment, const Brdf& brdf,
                     const SurfaceBatch& surface, const SurfaceTexels* texels,
                     const float* occlusion, Rgb* diffuse, Rgb* specular);

}  // namespace illum
