#include "shade/fragment_stage.h"

#include <algorithm>
#include <bit>
#include <optional>

#include "core/assert.h"
#include "scene/normals.h"
#include "shade/illumination.h"
#include "shade/normal_lanes.h"
#include "shade/weight_lanes.h"
#include "shadow/shadow_map.h"
#include "texture/texture_lanes.h"

namespace illum {

namespace {

// Spec, flat: "the equation evaluated once with the triangle's geometric
// normal, at the triangle's centroid" (of the whole triangle, before
// clipping). Fills scratch.flat_diffuse / flat_specular: [0] I_a k_a and the
// unshadowed lights, [1 + j] shadowed light j, for the per-pixel texel and
// shadow test to scale. Returns the (possibly flipped) geometric normal.
Vec3 light_flat_triangle(const Frame& frame, const Draw& draw, const SetupTriangle& t,
                         ShadingScratch& scratch) {
  const uint32_t* idx = draw.triangle(t.face());
  Vec3 p0 = draw.surface[idx[0]].world_position;
  Vec3 p1 = draw.surface[idx[1]].world_position;
  Vec3 p2 = draw.surface[idx[2]].world_position;
  SurfaceBatch surface;
  surface.count = 1;
  const Vec3 centroid = (p0 + p1 + p2) / 3.0f;
  surface.position.set(0, centroid);
  Vec3 n = face_normal(p0, p1, p2);
  surface.normal.set(0, t.back_facing() ? -n : n);
  surface.to_viewer.set(0, normalize(frame.eye - centroid));
  const std::size_t groups = 1 + frame.groups.shadowed.size();
  scratch.flat_diffuse.resize(groups);
  scratch.flat_specular.resize(groups);
  illuminate_groups(frame.groups, indirect_light(frame), *draw.material, surface,
                    [&](int k, const Rgb* diffuse, const Rgb* specular) {
                      scratch.flat_diffuse[std::size_t(k)] = diffuse[0];
                      scratch.flat_specular[std::size_t(k)] = specular[0];
                    });
  if (frame.keeps_aovs) {
    scratch.flat_terms.resize(groups);
    illuminate_group_terms(
        frame.groups, indirect_light(frame), *draw.material, surface,
        [&](int k, const EquationTerms* terms) { scratch.flat_terms[std::size_t(k)] = terms[0]; });
  }
  return surface.normal[0];
}

// Blinn 1978's height derivatives h_u, h_v (the bumped normal in
// src/shade/normal_lanes.cpp), by central differences of the height map a
// texel apart.
BumpSlopes bump_slopes(const TextureMap& map, float scale, Vec2 uv) {
  const Texture& heights = *map.image;
  const Sampler bilinear{map.sampler.wrap_u, map.sampler.wrap_v, TextureFilter::bilinear};
  float du = 1.0f / float(heights.width()), dv = 1.0f / float(heights.height());
  auto h = [&](float u, float v) { return heights.sample({u, v}, 0, bilinear).x * scale; };
  return {(h(uv.x + du, uv.y) - h(uv.x - du, uv.y)) / (2 * du),
          (h(uv.x, uv.y + dv) - h(uv.x, uv.y - dv)) / (2 * dv)};
}

// Each fragment of a batch on its triangle: the triangle's three vertices
// and the perspective-correct weights at the sample and, for texture
// derivatives, at its right and lower neighbours.
struct BatchCorners {
  const SurfaceVaryings* surface[3][kBatchSize];
  const ExtraVaryings* extra[3][kBatchSize];  // only where the batch reads them
  WeightLanes here;                           // the weights at each fragment's sample
  int32_t back_facing[kBatchSize];            // -1 on a back face, else 0
  WeightLanes right, down;                    // at its neighbours, only where maps are sampled

  template <class C>
  const C& vertex(int k, int i) const {
    if constexpr (std::is_same_v<C, SurfaceVaryings>)
      return *surface[k][i];
    else
      return *extra[k][i];
  }
  // A varying at fragment i, with weights w (by default the sample's own).
  template <class T, class C>
  T at(int i, T C::*member) const {
    return at(i, member, here[i]);
  }
  template <class T, class C>
  T at(int i, T C::*member, const Weights& w) const {
    return vertex<C>(0, i).*member * w.b[0] + vertex<C>(1, i).*member * w.b[1] +
           vertex<C>(2, i).*member * w.b[2];
  }
};

// A texture-coordinate set at every fragment, with its change toward the
// next sample right and down, evaluated on the triangle's plane: the level
// of detail's derivatives (GL 4.6, section 8.14.1). The corners gathered
// here, the sums in lanes (uv_derivative_lanes): per fragment they were 30
// scalar products and sums, a sixth of textured.json's shade_batch.
template <class C>
void uv_lanes(const BatchCorners& corners, int count, Vec2 C::*set, UvLanes& out) {
  CornerUvLanes c;
  for (int i = 0; i < count; ++i)
    for (int k = 0; k < 3; ++k) {
      const Vec2 uv = corners.vertex<C>(k, i).*set;
      c.uv[k][0][i] = uv.x;
      c.uv[k][1][i] = uv.y;
    }
  uv_derivative_lanes(c, corners.here, corners.right, corners.down, count, out);
}

// What shading a draw's batches involves, decided once per draw from the
// frame's shading model and the material.
struct BatchPlan {
  // Bump and normal maps change the normal where the equation is evaluated
  // per pixel: Phong shading (Gouraud and flat light vertices and faces).
  bool perturbs = false;
  bool vertex_colors = false;  // they scale the texel; under Gouraud, lit at the vertices
  // A textured material whose model takes texels (TexturedModel: Cook-Torrance's
  // base colour tints metals' F0 too) is evaluated per pixel with them;
  // elsewhere texels scale the equation's parts.
  bool per_pixel_brdf = false;
  // Emission (spec, "Additions: transparency, emission") is added at the
  // pixel in every shading model: it depends on neither normal nor light.
  bool emits = false;
  // The occlusion map darkens the ambient and environment terms where the
  // equation is evaluated per pixel (Phong shading), as bump maps act.
  bool occludes = false;
  bool samples_maps = false;
  bool second_set = false;  // a map reads the second uv set
  // The extra varyings exist for meshes with a second uv set, tangents or
  // colours; read for those that the batch uses.
  bool reads_extra = false;
  bool fogged = false;
  bool needs_position = false;  // for Phong's lighting, the shadow test and fog
  bool needs_normal = false;    // for Phong's lighting and the shadow test's offset
  // Gouraud shading with nothing per pixel but the interpolation: no maps,
  // shadows or fog (shade_plain_gouraud).
  bool plain_gouraud = false;
  // The frame keeps AOVs; under Gouraud, the albedo takes the vertex colours.
  bool keeps_aovs = false;
  bool albedo_colors = false;
};

BatchPlan plan_batches(const Frame& frame, const Draw& draw) {
  const Material& material = *draw.material;
  const Mesh& mesh = *draw.instance->mesh;
  const bool phong = frame.shading == ShadingModel::phong;
  const bool shadowed = !frame.groups.maps.empty();
  BatchPlan plan;
  plan.perturbs = phong && (material.bump || material.normal_map);
  plan.vertex_colors = frame.shading != ShadingModel::gouraud && !mesh.colors.empty();
  plan.per_pixel_brdf = phong && takes_texels(material.brdf) &&
                        (material.texture || material.metallic_roughness || plan.vertex_colors);
  plan.emits = material.emits();
  plan.occludes = phong && material.occlusion_map;
  plan.samples_maps = material.has_colour_maps() || plan.perturbs || plan.per_pixel_brdf ||
                      (plan.emits && material.emission_map) || plan.occludes;
  plan.second_set = material.reads_second_uv_set();
  plan.reads_extra =
      !draw.extra.empty() && (plan.vertex_colors || (plan.samples_maps && plan.second_set) ||
                              (plan.perturbs && material.normal_map && !mesh.tangents.empty()));
  plan.fogged = frame.fog.mode != FogMode::none;
  plan.keeps_aovs = frame.keeps_aovs;
  plan.albedo_colors =
      frame.keeps_aovs && frame.shading == ShadingModel::gouraud && !mesh.colors.empty();
  plan.reads_extra = plan.reads_extra || plan.albedo_colors;
  plan.needs_position = phong || shadowed || plan.fogged || plan.keeps_aovs;
  plan.needs_normal = phong || shadowed || plan.keeps_aovs;
  plan.plain_gouraud = frame.shading == ShadingModel::gouraud && !plan.samples_maps && !shadowed &&
                       !plan.fogged && !plan.emits && !plan.keeps_aovs;
  return plan;
}

// A batch's surface: the fragments on their triangles, the interpolated
// point and normal, and the texels that scale the equation's parts.
// The SurfaceBatch part (position, normal facing the side being lit, and,
// under Phong shading only, the unit vector toward the eye) is what the
// lighting reads, in its lanes.
struct BatchSurface : SurfaceBatch {
  BatchCorners corners;
  BatchArray<Rgb> texel;           // multiplies the diffuse part (k_d, k_a)
  BatchArray<Rgb> specular_texel;  // multiplies the specular part (k_s)
  BatchArray<Rgb> emission_texel;  // multiplies the emission, where it has a map
  BatchArray<float> occlusion;     // scales the ambient and environment terms, where mapped
  UvLanes uv_sets[2];
};

// Each fragment's triangle corners and perspective-correct weights, with
// those of its neighbours where maps are sampled (texture derivatives).
void find_corners(const BatchPlan& plan, const Draw& draw, const Fragment* fragments,
                  BatchSurface& b) {
  // With extra varyings a triangle's corners are six chained look-ups, and
  // neighbouring fragments mostly share a triangle: then they are looked up
  // once per run of fragments. (For three, the test costs what it saves
  // where triangles are a few pixels: bench/phong.json.)
  const SetupTriangle* previous = nullptr;
  for (int i = 0; i < b.count; ++i) {
    const SetupTriangle& t = *fragments[i].triangle;
    if (&t == previous) {  // only followed with extra varyings
      for (int k = 0; k < 3; ++k) b.corners.surface[k][i] = b.corners.surface[k][i - 1];
      b.corners.back_facing[i] = b.corners.back_facing[i - 1];
      for (int k = 0; k < 3; ++k) b.corners.extra[k][i] = b.corners.extra[k][i - 1];
      continue;
    }
    if (plan.reads_extra) previous = &t;
    const TriangleVertices vertices{draw, *fragments[i].chunk};
    for (int k = 0; k < 3; ++k) b.corners.surface[k][i] = &vertices.surface(t.vertex[k]);
    b.corners.back_facing[i] = -int32_t(t.back_facing());
    if (plan.reads_extra)
      for (int k = 0; k < 3; ++k) b.corners.extra[k][i] = &vertices.extra(t.vertex[k]);
  }
  WeightLanes& here = b.corners.here;
  if (plan.samples_maps) {
    neighbour_weight_lanes(fragments, b.count, here, b.corners.right, b.corners.down);
  } else {
    perspective_weight_lanes(fragments, b.count, here);
  }
}

// The normals of back faces turned to the side being lit, in lanes: the
// sign bit flipped where the face is a back face, as -n does.
void flip_back_faces(const BatchCorners& c, int count, VectorLanes& normal) {
  for (int i = 0; i < count; ++i) {
    const uint32_t sign = uint32_t(c.back_facing[i]) & 0x80000000u;
    normal.x[i] = std::bit_cast<float>(std::bit_cast<uint32_t>(normal.x[i]) ^ sign);
    normal.y[i] = std::bit_cast<float>(std::bit_cast<uint32_t>(normal.y[i]) ^ sign);
    normal.z[i] = std::bit_cast<float>(std::bit_cast<uint32_t>(normal.z[i]) ^ sign);
  }
}

// The point and normal where the equation is evaluated: the triangle's own
// normal under flat shading, else the interpolated one, renormalized per
// pixel (Phong shading); and the vertex colours.
void interpolate_surface(const BatchPlan& plan, const Frame& frame, const Fragment* fragments,
                         Vec3 flat_normal, BatchSurface& b) {
  const BatchCorners& c = b.corners;
  if (plan.needs_normal && frame.shading != ShadingModel::flat) {
    // In lanes, the same floats as the scalar loops below; with Phong's
    // direction to the viewer.
    const bool phong = frame.shading == ShadingModel::phong;
    interpolate_surface_lanes(c.surface, c.here, b.count, phong ? &frame.eye : nullptr, b.position,
                              b.normal, b.to_viewer);
    flip_back_faces(c, b.count, b.normal);
  } else {
    if (plan.needs_position)
      for (int i = 0; i < b.count; ++i)
        b.position.set(i, c.at(i, &SurfaceVaryings::world_position));
    if (frame.shading == ShadingModel::flat) {
      for (int i = 0; i < b.count; ++i) b.normal.set(i, flat_normal);
    } else if (plan.needs_normal) {
      for (int i = 0; i < b.count; ++i) {
        Vec3 n = normalize(c.at(i, &SurfaceVaryings::world_normal));
        b.normal.set(i, fragments[i].triangle->back_facing() ? -n : n);
      }
    }
  }
  for (int i = 0; i < b.count; ++i) {
    b.texel[i] = plan.vertex_colors ? c.at(i, &ExtraVaryings::color) : Rgb{1, 1, 1};
    b.specular_texel[i] = {1, 1, 1};
  }
}

// The material's maps at every fragment: the colour and specular maps into
// the texels, a textured model's texels into `brdf_texels`, the normal
// map's texels into `normal_texels`.
void sample_maps(const BatchPlan& plan, const Material& material, SurfaceTexels* brdf_texels,
                 BatchSurface& b, BatchArray<Rgb>& normal_texels) {
  const int count = b.count;
  uv_lanes(b.corners, count, &SurfaceVaryings::uv, b.uv_sets[0]);
  if (plan.second_set) {
    if (plan.reads_extra) {
      uv_lanes(b.corners, count, &ExtraVaryings::uv1, b.uv_sets[1]);
    } else {
      // A mesh without the set: (0, 0) everywhere, as its default.
      b.uv_sets[1] = {};
      b.uv_sets[1].count = count;
    }
  }
  // Maps of one size and sampler read the same texels: the footprints of
  // the last map looked up serve the next one that shares them.
  FootprintLanes footprints;
  const TextureMap* footprints_of = nullptr;
  auto sample = [&](const TextureMap& map, BatchArray<Rgb>& out) {
    if (!footprints_of || !map.shares_footprint_with(*footprints_of)) {
      illum::footprints(map, b.uv_sets[map.uv_set == 1 ? 1 : 0], footprints);
      footprints_of = &map;
    }
    gather(*map.image, footprints, count, &out[0]);
  };
  BatchArray<Rgb> sampled;
  if (material.texture) {
    sample(material.texture, sampled);
    for (int i = 0; i < count; ++i) b.texel[i] = b.texel[i] * sampled[i];
  }
  if (material.specular_map) sample(material.specular_map, b.specular_texel);
  if (brdf_texels) {
    if (material.metallic_roughness) sample(material.metallic_roughness, sampled);
    for (int i = 0; i < count; ++i) {
      brdf_texels->base_color[i] = b.texel[i];
      b.texel[i] = {1, 1, 1};
      const Rgb mr = material.metallic_roughness ? sampled[i] : Rgb{1, 1, 1};
      brdf_texels->roughness[i] = mr.y;
      brdf_texels->metallic[i] = mr.z;
    }
  }
  if (plan.perturbs && material.normal_map) sample(material.normal_map, normal_texels);
  if (plan.emits && material.emission_map) sample(material.emission_map, b.emission_texel);
  if (plan.occludes) {
    // glTF 2.0, 3.9.3: occluded = 1 + strength * (texel's red - 1).
    sample(material.occlusion_map, sampled);
    for (int i = 0; i < count; ++i)
      b.occlusion[i] = 1 + material.occlusion_strength * (sampled[i].x - 1);
  }
}

// Bump and normal maps turn the interpolated normal (Phong shading), in
// lanes (src/shade/normal_lanes.h). Out of line: inlined into shade_batch,
// it pushed interpolate_surface out, and textured.json took 20M
// instructions more (3 frames).
[[gnu::noinline]] void perturb_normals(const Draw& draw, const Fragment* fragments,
                                       const BatchArray<Rgb>& normal_texels, BatchSurface& b) {
  const Material& material = *draw.material;
  const NormalMapping mapping{bool(material.normal_map), !draw.instance->mesh->tangents.empty(),
                              bool(material.bump)};
  // Neighbouring fragments mostly share their triangle: its frame is made
  // once, from the whole triangle's corners (not the clipped one's).
  // Along vertex tangents, only whether the triangle's uv are degenerate.
  const bool derivatives = mapping.reads_derivatives();
  FaceLanes faces;
  int face[kBatchSize];
  const SetupTriangle* last = nullptr;
  const int count = b.count;
  int lane = -1;  // kept in a register, not in faces.count
  // draw.triangle()'s and draw.surface's arrays read once, not at every
  // triangle (the stores below might change them for the compiler).
  const uint32_t* const indices = draw.triangle(0);
  const SurfaceVaryings* const surface = draw.surface.data();
  for (int i = 0; i < count; ++i) {
    const SetupTriangle& t = *fragments[i].triangle;
    if (&t != last) {
      // The index buffer only for clipped triangles: read here it missed
      // the cache, half of this function's time in textured.json.
      const uint32_t* in_mesh = indices + 3 * std::size_t(t.face());
      uint32_t idx[3];
      if (!t.mesh_order(idx)) std::copy(in_mesh, in_mesh + 3, idx);
      ILLUM_ASSERT(std::equal(idx, idx + 3, in_mesh), "setup keeps a triangle's mesh vertices");
      ++lane;
      for (int k = 0; k < 3; ++k) {
        const SurfaceVaryings& v = surface[idx[k]];
        if (derivatives)
          for (int d = 0; d < 3; ++d) faces.p[k][d][lane] = v.world_position[d];
        faces.uv[k][0][lane] = v.uv.x;
        faces.uv[k][1][lane] = v.uv.y;
      }
      last = &t;
    }
    face[i] = lane;
  }
  faces.count = lane + 1;
  FrameLanes frames;
  tangent_frame_lanes(faces, derivatives, frames);
  BatchArray<BumpSlopes> slopes;
  if (mapping.bump) {
    const UvLanes& uv = b.uv_sets[material.bump.uv_set == 1 ? 1 : 0];
    for (int i = 0; i < count; ++i)
      slopes[i] = frames.valid[face[i]]
                      ? bump_slopes(material.bump, material.bump_scale, {uv.u[i], uv.v[i]})
                      : BumpSlopes{};
  }
  NormalInputs in;
  in.count = count;
  in.face = face;
  in.back_facing = b.corners.back_facing;  // find_corners' flags
  in.tangent_corners = &b.corners.extra;
  in.weights = &b.corners.here;
  in.texel = normal_texels;
  in.slopes = slopes;
  perturb_normal_lanes(mapping, frames, in, b.normal);
}

// The shadow test, per pixel in every shading model: each shadowed light's
// lit fraction at each fragment, into scratch.visibility's rows, the whole
// batch at once (its projections in lanes).
void test_shadows(const Frame& frame, const BatchSurface& b, ShadingScratch& scratch) {
  for (std::size_t j = 0; j < frame.groups.maps.size(); ++j)
    frame.groups.maps[j]->lit_fractions(b.position, b.normal, b.count,
                                        &scratch.visibility[j * kBatchSize]);
}

// The three evaluation points of the one equation (style note 3): each
// combine_* gives the unclamped colour before fog, and in a frame that
// keeps AOVs (`terms` not null) the same colour's terms apart.

// Terms with a fragment's texels applied as the colour has them: the colour
// texel multiplies the diffuse parts, the specular texel the specular ones.
EquationTerms textured_terms(const EquationTerms& t, Rgb texel, Rgb specular_texel) {
  EquationTerms out;
  for (TermPart p : {kAmbientPart, kDiffusePart, kEnvironmentDiffusePart}) out[p] = t[p] * texel;
  for (TermPart p : {kSpecularPart, kEnvironmentSpecularPart}) out[p] = t[p] * specular_texel;
  return out;
}

// `t` += `light`'s terms times its lit fraction.
void add_shadowed_terms(EquationTerms& t, const EquationTerms& light, float lit) {
  t[kDiffusePart] += light[kDiffusePart] * lit;
  t[kSpecularPart] += light[kSpecularPart] * lit;
}

// Phong shading: the equation at every pixel.
void combine_phong(const Frame& frame, const BatchPlan& plan, const Material& material,
                   const BatchSurface& b, const SurfaceTexels* brdf_texels,
                   const ShadingScratch& scratch, BatchArray<Rgb>& lit, EquationTerms* terms) {
  const SurfaceBatch& surface = b;
  BatchArray<Rgb> diffuse, specular;
  const bool shadowed = !frame.groups.maps.empty();
  IndirectLight indirect = indirect_light(frame);
  if (plan.occludes) indirect.occlusion = b.occlusion;
  const std::span<const float* const> visibility =
      shadowed ? std::span<const float* const>(scratch.light_visibility)
               : std::span<const float* const>();
  illuminate_split(frame.lights, indirect, material, surface, diffuse, specular, visibility,
                   brdf_texels);
  // Spec: the texel multiplies k_d and k_a.
  for (int i = 0; i < b.count; ++i)
    lit[i] = b.texel[i] * diffuse[i] + b.specular_texel[i] * specular[i];
  if (!terms) return;
  illuminate_terms(frame.lights, indirect, material, surface, terms, visibility, brdf_texels);
  for (int i = 0; i < b.count; ++i)
    terms[i] = textured_terms(terms[i], b.texel[i], b.specular_texel[i]);
}

// Gouraud shading: the equation at the vertices, its colours interpolated.
// A fragment's triangle corners' blocks of Gouraud colours (GouraudLayout),
// and the side of the triangle that is lit.
struct GouraudCorners {
  const Rgb* block[3];
  int side;
  // Colour k of the blocks, interpolated with the weights w.
  Rgb at(int k, const Weights& w) const {
    return block[0][k] * w.b[0] + block[1][k] * w.b[1] + block[2][k] * w.b[2];
  }
};

// Forced inline: called out of line it cost 10M instructions a frame of
// bench/gouraud.json (its result went through the stack).
[[gnu::always_inline]] inline GouraudCorners gouraud_corners(const Draw& draw, const Fragment& f) {
  const SetupTriangle& t = *f.triangle;
  const TriangleVertices vertices{draw, *f.chunk};
  return {
      {vertices.gouraud(t.vertex[0]), vertices.gouraud(t.vertex[1]), vertices.gouraud(t.vertex[2])},
      t.back_facing() ? 1 : 0};
}

// The terms that combine_gouraud's colour at fragment i adds up: the vertex
// terms interpolated, textured and shadowed as the colours are, then
// scaled as its clamp scales their sum.
EquationTerms gouraud_terms(const GouraudLayout& layout, const GouraudCorners& g, const Weights& w,
                            const BatchSurface& b, int i, const ShadingScratch& scratch,
                            std::size_t shadowed, bool clamps) {
  auto group = [&](int k) {
    EquationTerms t;
    const int first = layout.terms_at(g.side, k);
    for (int p = 0; p < kTermParts; ++p) t.part[p] = g.at(first + p, w);
    // An untextured material's colour is its diffuse part: the texel (1,
    // or the vertex colour's) multiplies the specular terms too.
    return textured_terms(t, b.texel[i], layout.parts == 2 ? b.specular_texel[i] : b.texel[i]);
  };
  EquationTerms t = group(0);
  for (std::size_t j = 0; j < shadowed; ++j)
    add_shadowed_terms(t, group(1 + int(j)), scratch.visibility[j * kBatchSize + std::size_t(i)]);
  if (clamps) {
    Rgb sum{};
    for (const Rgb& part : t.part) sum += part;
    const Rgb ratio = clamp_ratio(sum);
    for (Rgb& part : t.part) part = part * ratio;
  }
  return t;
}

// Spec: per pixel I = clamp(T * primary + secondary); each shadowed light's
// vertex terms interpolated on their own and scaled by the pixel's lit
// fraction.
void combine_gouraud(const Frame& frame, const Draw& draw, const Fragment* fragments,
                     const BatchSurface& b, const ShadingScratch& scratch, BatchArray<Rgb>& lit,
                     EquationTerms* terms) {
  const GouraudLayout& layout = draw.gouraud_layout;
  const std::size_t shadowed = frame.groups.maps.size();
  const bool clamps = shadowed > 0 || draw.material->has_colour_maps();
  for (int i = 0; i < b.count; ++i) {
    const GouraudCorners g = gouraud_corners(draw, fragments[i]);
    const Weights w = b.corners.here[i];
    auto term = [&](int k) {
      Rgb d = g.at(layout.at(g.side, k, 0), w);
      return layout.parts == 2
                 ? b.texel[i] * d + b.specular_texel[i] * g.at(layout.at(g.side, k, 1), w)
                 : b.texel[i] * d;
    };
    Rgb color = term(0);
    for (std::size_t j = 0; j < shadowed; ++j)
      color += term(1 + int(j)) * scratch.visibility[j * kBatchSize + std::size_t(i)];
    lit[i] = clamps ? clamp01(color) : color;
    if (terms) terms[i] = gouraud_terms(layout, g, w, b, i, scratch, shadowed, clamps);
  }
}

// combine_gouraud where the texels are 1, nothing is shadowed, clamped or
// fogged: the vertex colours interpolated, in one pass per fragment. The
// same arithmetic (1 * d is d), so the same image, without the batch's
// general steps: the most common case of the big meshes.
void shade_plain_gouraud(const Draw& draw, const Fragment* fragments, int count, Rgb* colors) {
  const GouraudLayout& layout = draw.gouraud_layout;
  WeightLanes weights;
  perspective_weight_lanes(fragments, count, weights);
  // TriangleVertices::gouraud with the draw's block and stride read once:
  // the stores to `colors` may alias them for the compiler, which reloaded
  // both for every corner (9 instructions of a sample's 74).
  const Rgb* const blocks = draw.gouraud.data();
  const std::size_t stride = std::size_t(layout.stride());
  const int first[2] = {layout.at(0, 0, 0), layout.at(1, 0, 0)};  // by side
  const bool specular = layout.parts == 2;
  for (int i = 0; i < count; ++i) {
    const Fragment& f = fragments[i];
    const SetupTriangle& t = *f.triangle;
    GouraudCorners g;
    for (int k = 0; k < 3; ++k) {
      const uint32_t ref = t.vertex[k];
      g.block[k] = ref & kClippedVertex ? f.chunk->clipped_vertices[ref & ~kClippedVertex].gouraud
                                        : blocks + std::size_t(ref) * stride;
    }
    g.side = t.back_facing() ? 1 : 0;
    const Weights w = weights[i];
    // layout.at(side, 0, 0) and, with specular, at(side, 0, 1) just after.
    Rgb color = g.at(first[g.side], w);
    if (specular) color = color + g.at(first[g.side] + 1, w);
    colors[f.index] = color;
  }
}

// Flat shading. Spec: "the colour is lit at the centroid; the texel, the
// shadow test and fog are per pixel".
void combine_flat(const Frame& frame, const BatchSurface& b, const ShadingScratch& scratch,
                  BatchArray<Rgb>& lit, EquationTerms* terms) {
  for (int i = 0; i < b.count; ++i) {
    Rgb color =
        b.texel[i] * scratch.flat_diffuse[0] + b.specular_texel[i] * scratch.flat_specular[0];
    for (std::size_t j = 1; j <= frame.groups.maps.size(); ++j)
      color +=
          (b.texel[i] * scratch.flat_diffuse[j] + b.specular_texel[i] * scratch.flat_specular[j]) *
          scratch.visibility[(j - 1) * kBatchSize + std::size_t(i)];
    lit[i] = color;
    if (!terms) continue;
    const Rgb texel = b.texel[i], specular_texel = b.specular_texel[i];
    terms[i] = textured_terms(scratch.flat_terms[0], texel, specular_texel);
    for (std::size_t j = 1; j <= frame.groups.maps.size(); ++j)
      add_shadowed_terms(terms[i], textured_terms(scratch.flat_terms[j], texel, specular_texel),
                         scratch.visibility[(j - 1) * kBatchSize + std::size_t(i)]);
  }
}

// Spec, "Additions: transparency, emission": I += emission * emission_map,
// after the lights (and after Gouraud's clamp, which bounds the lit part
// only: an emission above 1 stays so until the final clamp), before fog.
void add_emission(const Material& material, const BatchSurface& b, BatchArray<Rgb>& lit) {
  if (material.emission_map)
    for (int i = 0; i < b.count; ++i) lit[i] += material.emission * b.emission_texel[i];
  else
    for (int i = 0; i < b.count; ++i) lit[i] += material.emission;
}

// The diffuse reflectance k_d at fragment i, with its texel (and, under
// Gouraud, its vertex colour, which the vertices' lighting took).
Rgb albedo_at(const BatchPlan& plan, const Material& material, const BatchSurface& b,
              const SurfaceTexels* brdf_texels, int i) {
  Rgb kd = std::visit(
      [&](const auto& model) {
        if constexpr (TexturedModel<std::decay_t<decltype(model)>>)
          if (brdf_texels)
            return model
                .textured(brdf_texels->base_color[i], brdf_texels->roughness[i],
                          brdf_texels->metallic[i])
                .coefficients()
                .kd;
        return model.coefficients().kd;
      },
      material.brdf);
  kd = kd * b.texel[i];
  return plan.albedo_colors ? kd * b.corners.at(i, &ExtraVaryings::color) : kd;
}

// A frame that keeps AOVs: each fragment's terms and surface into the tile's.
void keep_aovs(const Frame& frame, const BatchPlan& plan, const Material& material,
               const Fragment* fragments, const BatchSurface& b, const SurfaceTexels* brdf_texels,
               const EquationTerms* terms, ShadingScratch& scratch) {
  AovTile& aovs = *scratch.aov_target;
  for (int i = 0; i < b.count; ++i) {
    const int at = fragments[i].index;
    const EquationTerms& t = terms[i];
    aovs.at(Aov::ambient, at) = t[kAmbientPart];
    aovs.at(Aov::diffuse, at) = t[kDiffusePart];
    aovs.at(Aov::specular, at) = t[kSpecularPart];
    aovs.at(Aov::environment, at) = t[kEnvironmentDiffusePart] + t[kEnvironmentSpecularPart];
    aovs.at(Aov::emission, at) =
        !plan.emits
            ? Rgb{}
            : (material.emission_map ? material.emission * b.emission_texel[i] : material.emission);
    aovs.at(Aov::albedo, at) = albedo_at(plan, material, b, brdf_texels, i);
    aovs.at(Aov::normal, at) = b.normal[i];
    aovs.depth[std::size_t(at)] = dot(b.position[i] - frame.eye, frame.view_axis);
    for (std::size_t j = 0; j < frame.groups.maps.size(); ++j)
      aovs.visibility_at(j, at) = scratch.visibility[j * kBatchSize + std::size_t(i)];
  }
}

// Shades `count` fragments of `draw`. Under flat shading they share one
// triangle, whose normal and lighting light_flat_triangle prepared. Each
// step runs over the whole batch, so that the loads of one fragment overlap
// the arithmetic of the next and the level of detail runs in lanes.
void shade_batch(const Frame& frame, const Draw& draw, const BatchPlan& plan,
                 const Fragment* fragments, int count, Vec3 flat_normal, ShadingScratch& scratch,
                 Rgb* colors) {
  static_assert(kBatchSize <= UvLanes::kCapacity);
  ILLUM_ASSERT(count > 0 && count <= kBatchSize, "a batch holds 1 to kBatchSize fragments");
  ILLUM_ASSERT(
      frame.shading != ShadingModel::flat ||
          std::all_of(fragments, fragments + count,
                      [&](const Fragment& f) { return f.triangle == fragments[0].triangle; }),
      "a flat-shaded batch lies on one triangle, lit once");
  if (plan.plain_gouraud) {
    shade_plain_gouraud(draw, fragments, count, colors);
    return;
  }
  BatchSurface b;
  b.count = count;
  SurfaceTexels* brdf_texels = plan.per_pixel_brdf ? &scratch.brdf_texels : nullptr;
  find_corners(plan, draw, fragments, b);
  interpolate_surface(plan, frame, fragments, flat_normal, b);
  if (plan.samples_maps) {
    BatchArray<Rgb> normal_texels;
    sample_maps(plan, *draw.material, brdf_texels, b, normal_texels);
    if (plan.perturbs) perturb_normals(draw, fragments, normal_texels, b);
  }
  test_shadows(frame, b, scratch);
  BatchArray<Rgb> lit;
  // On the heap: on the stack they would grow every batch's frame.
  if (plan.keeps_aovs) scratch.batch_terms.resize(kBatchSize);
  EquationTerms* terms = plan.keeps_aovs ? scratch.batch_terms.data() : nullptr;
  switch (frame.shading) {
    case ShadingModel::phong:
      combine_phong(frame, plan, *draw.material, b, brdf_texels, scratch, lit, terms);
      break;
    case ShadingModel::gouraud:
      combine_gouraud(frame, draw, fragments, b, scratch, lit, terms);
      break;
    case ShadingModel::flat:
      combine_flat(frame, b, scratch, lit, terms);
      break;
  }
  if (plan.emits) add_emission(*draw.material, b, lit);
  if (terms) keep_aovs(frame, plan, *draw.material, fragments, b, brdf_texels, terms, scratch);
  // Fog is per pixel in every shading model, from the eye-to-surface distance.
  for (int i = 0; i < count; ++i)
    colors[fragments[i].index] =
        plan.fogged ? apply_fog(frame.fog, lit[i], length(b.position[i] - frame.eye)) : lit[i];
}

// Spec: with a visible environment, the background is the environment
// seen through the camera at the sample.
const EnvironmentLight* visible_environment(const Frame& frame) {
  return frame.environment && frame.environment->visible() ? &*frame.environment : nullptr;
}

// Each shadowed light's row of lit fractions, and for Phong shading the
// same rows by light index (null for lights without shadows).
void prepare_visibility(const Frame& frame, ShadingScratch& scratch) {
  const std::size_t shadowed = frame.groups.maps.size();
  scratch.visibility.resize(shadowed * kBatchSize);
  scratch.light_visibility.assign(frame.lights.size(), nullptr);
  for (std::size_t l = 0, j = 0; l < frame.lights.size(); ++l)
    if (frame.shadows[l]) scratch.light_visibility[l] = &scratch.visibility[j++ * kBatchSize];
}

// Empty lists by draw, one for each of the frame's draws.
void start_lists(const std::vector<Draw>& draws, ShadingScratch& scratch) {
  if (scratch.fragments_by_draw.size() < draws.size())
    scratch.fragments_by_draw.resize(draws.size());
  scratch.draws_in_tile.clear();
}

// Appends a fragment to its draw's list, noting the draws met.
inline void gather(const TileTriangle& tt, const Fragment& f, ShadingScratch& scratch) {
  std::vector<Fragment>& list = scratch.fragments_by_draw[tt.chunk->draw];
  if (list.empty()) scratch.draws_in_tile.push_back(tt.chunk->draw);
  list.push_back(f);
}

// Shades `count` fragments of `draw` in batches; fragment f's colour goes
// to colors[f.index]. Under flat shading the fragments are reordered.
void shade_fragments(const Frame& frame, const Draw& draw, Fragment* fragments, std::size_t count,
                     ShadingScratch& scratch, Rgb* colors) {
  const BatchPlan plan = plan_batches(frame, draw);
  if (frame.shading != ShadingModel::flat) {
    for (std::size_t b = 0; b < count; b += kBatchSize)
      shade_batch(frame, draw, plan, fragments + b,
                  int(std::min<std::size_t>(kBatchSize, count - b)), {}, scratch, colors);
    return;
  }
  // Flat shading lights each triangle once: its fragments together.
  std::stable_sort(fragments, fragments + count,
                   [](const Fragment& p, const Fragment& q) { return p.triangle < q.triangle; });
  for (std::size_t begin = 0; begin < count;) {
    std::size_t end = begin;
    while (end < count && fragments[end].triangle == fragments[begin].triangle) ++end;
    Vec3 flat_normal = light_flat_triangle(frame, draw, *fragments[begin].triangle, scratch);
    for (std::size_t b = begin; b < end; b += kBatchSize)
      shade_batch(frame, draw, plan, fragments + b, int(std::min<std::size_t>(kBatchSize, end - b)),
                  flat_normal, scratch, colors);
    begin = end;
  }
}

// Shades the gathered lists, each draw's in batches. Empties the lists.
void shade_gathered(const Frame& frame, const std::vector<Draw>& draws, ShadingScratch& scratch,
                    Rgb* colors) {
  for (uint32_t d : scratch.draws_in_tile) {
    std::vector<Fragment>& list = scratch.fragments_by_draw[d];
    shade_fragments(frame, draws[d], list.data(), list.size(), scratch, colors);
    list.clear();
  }
  scratch.draws_in_tile.clear();
}

// The one draw all of the tile's triangles belong to, if they do (most
// tiles of a scene): its fragments need no lists by draw.
std::optional<uint32_t> single_draw(const TileBuffer& tile) {
  if (tile.triangles.empty()) return std::nullopt;
  const uint32_t draw = tile.triangles.front().chunk->draw;
  for (const TileTriangle& tt : tile.triangles)
    if (tt.chunk->draw != draw) return std::nullopt;
  return draw;
}

// The visible samples of a tile of one draw, in scan order, into
// scratch.tile_fragments, written through a pointer (push_back reloaded the
// list's end from memory at every sample); the background elsewhere.
// Returns how many there are.
std::size_t gather_single_draw(const Frame& frame, const TileBuffer& tile, ShadingScratch& scratch,
                               Rgb* colors) {
  scratch.tile_fragments.resize(std::size_t(kTileSize) * kTileSize);
  Fragment* const first = scratch.tile_fragments.data();
  Fragment* out = first;
  const TileTriangle* triangles = tile.triangles.data();
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      const int i = y * kTileSize + x;
      const uint32_t id = tile.triangle[i];
      if (id == kNoTriangle) {
        colors[i] = frame.background;
        continue;
      }
      *out++ = {i, tile.x0 + x, tile.y0 + y, triangles[id].triangle, triangles[id].chunk};
    }
  return std::size_t(out - first);
}

// The visible samples, in scan order, in the lists of their draws; the
// background elsewhere.
void gather_by_draw(const Frame& frame, const std::vector<Draw>& draws, const TileBuffer& tile,
                    ShadingScratch& scratch, Rgb* colors) {
  start_lists(draws, scratch);
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      const int i = y * kTileSize + x;
      if (tile.triangle[i] == kNoTriangle) {
        colors[i] = frame.background;
        continue;
      }
      const TileTriangle& tt = tile.triangles[tile.triangle[i]];
      gather(tt, {i, tile.x0 + x, tile.y0 + y, tt.triangle, tt.chunk}, scratch);
    }
}

// The equation's terms of a sample's blended layers over its own, as
// shade_layers composites the colours: compositing is linear, so the
// composited terms add up to the composited colour. The other AOVs stay
// the opaque surface's.
void composite_layer_terms(const TileBuffer& tile, const LayerBuffer& layers,
                           ShadingScratch& scratch) {
  for (Aov aov : {Aov::ambient, Aov::diffuse, Aov::specular, Aov::emission, Aov::environment})
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x) {
        const int i = y * kTileSize + x;
        Rgb c = scratch.aovs.at(aov, i);
        for (int l = layers.count[std::size_t(i)] - 1; l >= 0; --l) {
          const int slot = i * kMaxLayers + l;
          const float a = layers.layers[std::size_t(slot)].alpha;
          c = scratch.layer_aovs.at(aov, slot) * a + c * (1 - a);
        }
        scratch.aovs.at(aov, i) = c;
      }
}

}  // namespace

void shade_tile(const Frame& frame, const std::vector<Draw>& draws, const TileBuffer& tile,
                ShadingScratch& scratch, Rgb* colors) {
  prepare_visibility(frame, scratch);
  if (frame.keeps_aovs) scratch.aovs.prepare(frame.groups.maps.size());
  scratch.aov_target = &scratch.aovs;
  // The visible samples, in scan order, grouped by draw (one material each).
  const std::optional<uint32_t> only_draw = single_draw(tile);
  std::size_t single_draw_count = 0;
  if (only_draw)
    single_draw_count = gather_single_draw(frame, tile, scratch, colors);
  else
    gather_by_draw(frame, draws, tile, scratch, colors);
  // Apart, so that the loop above stays as it was without an environment
  // (a select in it cost 1% of a Gouraud frame).
  if (const EnvironmentLight* seen = visible_environment(frame))
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x)
        if (tile.triangle[y * kTileSize + x] == kNoTriangle)
          colors[y * kTileSize + x] =
              seen->radiance(normalize(frame.rays.through(tile.x0 + x, tile.y0 + y)));
  if (only_draw)
    shade_fragments(frame, draws[*only_draw], scratch.tile_fragments.data(), single_draw_count,
                    scratch, colors);
  else
    shade_gathered(frame, draws, scratch, colors);
  if (frame.keeps_aovs)
    for (int y = 0; y < tile.height; ++y)
      for (int x = 0; x < tile.width; ++x)
        if (tile.triangle[y * kTileSize + x] == kNoTriangle)
          scratch.aovs.set_background(y * kTileSize + x, colors[y * kTileSize + x]);
}

void shade_layers(const Frame& frame, const std::vector<Draw>& draws, const TileBuffer& tile,
                  const LayerBuffer& layers, ShadingScratch& scratch, Rgb* colors) {
  if (layers.fragments == 0) return;
  prepare_visibility(frame, scratch);
  // Every kept layer, shaded as the opaque samples are (the same batches
  // and code paths), its colour to layer_colors[sample * kMaxLayers + l].
  scratch.layer_colors.resize(layers.layers.size());
  start_lists(draws, scratch);
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      const int i = y * kTileSize + x;
      for (int l = 0; l < layers.count[std::size_t(i)]; ++l) {
        const int slot = i * kMaxLayers + l;
        const TileTriangle& tt = tile.triangles[layers.layers[std::size_t(slot)].triangle];
        gather(tt, {slot, tile.x0 + x, tile.y0 + y, tt.triangle, tt.chunk}, scratch);
      }
    }
  if (frame.keeps_aovs) scratch.layer_aovs.prepare(frame.groups.maps.size(), layers.layers.size());
  scratch.aov_target = &scratch.layer_aovs;
  shade_gathered(frame, draws, scratch, scratch.layer_colors.data());
  if (frame.keeps_aovs) composite_layer_terms(tile, layers, scratch);
  // Back to front over the opaque colour (or the background): spec,
  // C = a C_src + (1 - a) C_behind, in linear light, before any clamp.
  for (int y = 0; y < tile.height; ++y)
    for (int x = 0; x < tile.width; ++x) {
      const std::size_t i = std::size_t(y) * kTileSize + std::size_t(x);
      Rgb c = colors[i];
      for (int l = layers.count[i] - 1; l >= 0; --l) {
        const std::size_t slot = i * kMaxLayers + std::size_t(l);
        const float a = layers.layers[slot].alpha;
        c = scratch.layer_colors[slot] * a + c * (1 - a);
      }
      colors[i] = c;
    }
}

}  // namespace illum
