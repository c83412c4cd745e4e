#include "vertex/vertex_stage.h"

#include "core/assert.h"
#include "shade/illumination.h"
#include "vertex/transform_lanes.h"

namespace illum {

namespace {

// Vertices per work item: large enough to amortize dispatch, a multiple of
// the lighting batch.
constexpr std::size_t kVerticesPerItem = 16 * kBatchSize;
static_assert(kVerticesPerItem % kVertexBlock == 0 && kVertexBlock % kBatchSize == 0,
              "work items hold whole vertex blocks, blocks whole lighting batches");

struct WorkItem {
  std::size_t draw, begin, end;
};

// The AOVs' terms of light group k on `side`, tinted and clamped as its
// colours are: each part of the colour that the clamp scales scales its
// terms alike, so that they add up to the stored colour.
void store_terms(const GouraudLayout& layout, int side, int k, const ExtraVaryings* extra,
                 const EquationTerms* terms, Rgb* out, int count) {
  const std::size_t stride = std::size_t(layout.stride());
  Rgb* block = out + std::size_t(layout.terms_at(side, k));
  for (int i = 0; i < count; ++i, block += stride) {
    EquationTerms t = terms[i];
    if (extra)
      for (TermPart p : {kAmbientPart, kDiffusePart, kEnvironmentDiffusePart})
        t[p] = t[p] * extra[i].color;
    Rgb diffuse_ratio, specular_ratio;
    if (layout.parts == 2) {
      diffuse_ratio = clamp_ratio(t.diffuse_sum());
      specular_ratio = clamp_ratio(t.specular_sum());
    } else {
      diffuse_ratio = specular_ratio = clamp_ratio(t.diffuse_sum() + t.specular_sum());
    }
    for (TermPart p : {kAmbientPart, kDiffusePart, kEnvironmentDiffusePart})
      block[p] = t[p] * diffuse_ratio;
    for (TermPart p : {kSpecularPart, kEnvironmentSpecularPart}) block[p] = t[p] * specular_ratio;
  }
}

// `extra` is null for a mesh without colours.
void light_vertices(const Frame& frame, const Material& material, const GouraudLayout& layout,
                    const SurfaceVaryings* v, const ExtraVaryings* extra, Rgb* out, int count) {
  ILLUM_ASSERT(layout.groups == 1 + int(frame.groups.shadowed.size()),
               "a colour block per light group");
  const std::size_t stride = std::size_t(layout.stride());
  SurfaceBatch surface;
  surface.count = count;
  for (int i = 0; i < count; ++i) {
    surface.position.set(i, v[i].world_position);
    surface.normal.set(i, v[i].world_normal);
    surface.to_viewer.set(i, normalize(frame.eye - v[i].world_position));
  }
  for (int side = 0; side < layout.sides; ++side) {
    // Two-sided lighting: the back face is lit with the flipped normal.
    if (side == 1)
      for (int i = 0; i < count; ++i) surface.normal.set(i, -surface.normal[i]);
    // Spec, Gouraud: the vertex colours are clamped to [0,1], then
    // interpolated; with a texture, the diffuse and specular parts apart.
    const bool textured = layout.parts == 2;
    auto store = [&](int k, const Rgb* diffuse, const Rgb* specular) {
      Rgb* block = out + std::size_t(layout.at(side, k, 0));
      for (int i = 0; i < count; ++i, block += stride) {
        block[0] = clamp01(textured ? diffuse[i] : diffuse[i] + specular[i]);
        if (textured) block[1] = clamp01(specular[i]);
      }
    };
    // Vertex colours scale the diffuse part (k_d, k_a) where it is lit.
    auto tint = [&](Rgb* diffuse) {
      if (extra)
        for (int i = 0; i < count; ++i) diffuse[i] = diffuse[i] * extra[i].color;
    };
    illuminate_groups(frame.groups, indirect_light(frame), material, surface,
                      [&](int k, Rgb* diffuse, const Rgb* specular) {
                        tint(diffuse);
                        store(k, diffuse, specular);
                      });
    if (layout.terms)
      illuminate_group_terms(frame.groups, indirect_light(frame), material, surface,
                             [&](int k, const EquationTerms* terms) {
                               store_terms(layout, side, k, extra, terms, out, count);
                             });
  }
}

// Vertices [begin, end) of `draw` to world space (points by the matrix,
// normals by its inverse transpose) and to clip space; only to clip space
// in a depth-only pass.
void transform_vertices(const Mesh& mesh, const Mat4& clip_from_world, Draw& draw,
                        std::size_t begin, std::size_t end) {
  const Transform& world_from_object = draw.instance->world_from_object;
  const bool positions_only = draw.surface.empty();
  transform_vertex_lanes(
      {world_from_object.matrix(), world_from_object.normal_matrix(), clip_from_world},
      &mesh.positions[begin], positions_only ? nullptr : &mesh.normals[begin],
      positions_only || mesh.uvs.empty() ? nullptr : &mesh.uvs[begin], end - begin,
      &draw.clip[begin], positions_only ? nullptr : &draw.surface[begin]);
  if (draw.extra.empty()) return;
  for (std::size_t i = begin; i < end; ++i) {
    // Every member, the defaults where the mesh lacks one: the stream is
    // kept from frame to frame, and from scene to scene.
    ExtraVaryings& extra = draw.extra[i];
    extra = {};
    if (!mesh.uvs1.empty()) extra.uv1 = mesh.uvs1[i];
    if (!mesh.colors.empty()) extra.color = mesh.colors[i];
    if (!mesh.tangents.empty()) {
      // Tangents go by the matrix (they lie in the surface); a mirror
      // reverses the frame's handedness.
      const Vec4& t = mesh.tangents[i];
      Vec3 world = normalize(world_from_object.vector(t.xyz()));
      extra.world_tangent = {world.x, world.y, world.z, world_from_object.mirrors() ? -t.w : t.w};
    }
  }
}

// One vertex block [begin, end) of `draw`: transformed, or where its
// world-space varyings are current (Draw::world_current) only to clip
// space, from the same points, so to the same clip positions; lit with
// `gouraud`'s frame under Gouraud shading.
void process_block(const Mesh& mesh, const Mat4& clip_from_world, const Frame* gouraud, Draw& draw,
                   std::size_t begin, std::size_t end) {
  // None without world-space varyings to keep (a depth-only pass, or
  // keeping nothing).
  uint8_t* current =
      draw.world_current.empty() ? nullptr : &draw.world_current[begin / kVertexBlock];
  if (current && *current) {
    for (std::size_t i = begin; i < end; ++i) {
      const Vec3 p = draw.surface[i].world_position;
      draw.clip[i] = clip_from_world * Vec4{p.x, p.y, p.z, 1};
    }
  } else {
    transform_vertices(mesh, clip_from_world, draw, begin, end);
    if (current) *current = 1;
  }
  if (gouraud)
    for (std::size_t b = begin; b < end; b += kBatchSize)
      light_vertices(*gouraud, *draw.material, draw.gouraud_layout, &draw.surface[b],
                     mesh.colors.empty() ? nullptr : &draw.extra[b],
                     &draw.gouraud[b * std::size_t(draw.gouraud_layout.stride())],
                     int(std::min<std::size_t>(kBatchSize, end - b)));
}

// A draw's world-space varyings stay current while its instance's mesh
// and transform are those they were made with; else, or with `never`,
// none is.
void keep_world_varyings_if_unmoved(const Instance& inst, bool never, std::size_t n, Draw& draw) {
  const std::size_t blocks = (n + kVertexBlock - 1) / kVertexBlock;
  const bool unmoved = !never && draw.world_mesh == inst.mesh &&
                       draw.world_matrix.m == inst.world_from_object.matrix().m &&
                       draw.world_current.size() == blocks;
  draw.kept_blocks = 0;
  if (unmoved) {
    for (uint8_t c : draw.world_current) draw.kept_blocks += c;
    return;
  }
  draw.world_mesh = never ? nullptr : inst.mesh;
  draw.world_matrix = inst.world_from_object.matrix();
  draw.world_current.assign(never ? 0 : blocks, 0);
}

}  // namespace

void process_vertices(const Scene& scene, const Mat4& clip_from_world, const Frame* shading,
                      const std::vector<DrawCulling>* culling, ThreadPool& pool,
                      std::vector<Draw>& draws, bool keep_unmoved) {
  draws.resize(scene.instances.size());
  const bool depth_only = shading == nullptr;
  const bool gouraud = shading && shading->shading == ShadingModel::gouraud;
  const std::size_t shadowed_lights = shading ? shading->groups.shadowed.size() : 0;
  std::vector<WorkItem> items;
  for (std::size_t d = 0; d < draws.size(); ++d) {
    const Instance& inst = scene.instances[d];
    draws[d].instance = &inst;
    draws[d].material = &scene.materials[inst.material];
    draws[d].culling = culling ? &(*culling)[d] : nullptr;
    std::size_t n =
        skipped_in_pass(*draws[d].material, depth_only) ? 0 : inst.mesh->positions.size();
    draws[d].clip.resize(n);
    // A masked material's alpha test reads its uv in the depth-only pass too.
    const bool positions_only = depth_only && draws[d].material->alpha_mode != AlphaMode::mask;
    draws[d].surface.resize(positions_only ? 0 : n);
    const Mesh& mesh = *inst.mesh;
    const bool extras = !mesh.uvs1.empty() || !mesh.tangents.empty() || !mesh.colors.empty();
    draws[d].extra.resize(positions_only || !extras ? 0 : n);
    keep_world_varyings_if_unmoved(inst, positions_only || !keep_unmoved, n, draws[d]);
    GouraudLayout& layout = draws[d].gouraud_layout;
    layout = GouraudLayout::make(draws[d].material->double_sided ? 2 : 1, 1 + int(shadowed_lights),
                                 draws[d].material->has_colour_maps() ? 2 : 1,
                                 shading && shading->keeps_aovs);
    draws[d].gouraud.resize(gouraud ? n * std::size_t(layout.stride()) : 0);
    for (std::size_t b = 0; b < n; b += kVerticesPerItem)
      items.push_back({d, b, std::min(n, b + kVerticesPerItem)});
  }
  pool.parallel_for(items.size(), [&](std::size_t item, int) {
    const WorkItem& w = items[item];
    Draw& draw = draws[w.draw];
    for (std::size_t b = w.begin; b < w.end; b += kVertexBlock)
      if (!draw.culling || draw.culling->block_used(b / kVertexBlock))
        process_block(*draw.instance->mesh, clip_from_world, gouraud ? shading : nullptr, draw, b,
                      std::min(w.end, b + kVertexBlock));
  });
}

}  // namespace illum
