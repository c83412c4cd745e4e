// The scene as the renderer sees it: what a scene file (spec:
// shared/spec/scene-format.md) says, with every default applied and every
// mesh loaded. Loading fills it (illum/scene_loader.h); rendering only reads it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "illum/brdf.h"
#include "illum/environment.h"
#include "illum/light.h"
#include "illum/math.h"
#include "illum/texture.h"

namespace illum {

class Animation;  // src/scene/animation.h; illum/animation.h evaluates it

enum class Encoding { srgb, linear };
enum class ShadingModel { flat, gouraud, phong };
enum class FogMode { none, linear, exp, exp2 };

struct ImageSettings {
  int width = 640;
  int height = 480;
  Rgb background{0, 0, 0};
  Encoding encoding = Encoding::srgb;
  int samples = 1;  // 1, 4 or 16: k x k ordered grid per pixel
};

struct Camera {
  Vec3 position{0, 0, 5};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 1, 0};
  float fov_y = 45;  // degrees, vertical
  float near = 0.1f;
  float far = 100;
};

// Atmospheric attenuation (lecture): blends the surface colour with a fog
// colour by the eye-to-surface distance.
struct Fog {
  FogMode mode = FogMode::none;
  Rgb color{0.7f, 0.7f, 0.7f};
  float start = 5;  // d_min: 100% object colour
  float end = 20;   // d_max: 100% fog colour
  float density = 1;
};

// How a material's alpha (opacity times its map) is used (spec, "Additions:
// transparency"): ignored, a cutoff, or blending.
enum class AlphaMode { opaque, mask, blend };

struct Material {
  std::string name;
  Rgb ka{0.8f, 0.8f, 0.8f};  // ambient reflectance
  Brdf brdf = BlinnPhong{{0.8f, 0.8f, 0.8f}, {0, 0, 0}, 32};
  bool double_sided = false;
  // Image maps, paths resolved against the scene file's folder, loaded with
  // the scene: the colour map sRGB-decoded, the height and normal maps as
  // data. The bump height is bump_scale times the map's grey value, in world
  // units along the normal.
  TextureMap texture;
  TextureMap bump;
  float bump_scale = 1;
  TextureMap normal_map;
  // A specular colour map (MTL map_Ks; the scene key `specular_map` is an
  // extension): sRGB-decoded, it multiplies k_s.
  TextureMap specular_map;
  // glTF's metallicRoughnessTexture: green scales Cook-Torrance's roughness,
  // blue its metallic (glTF 2.0, 3.9.2), per pixel under Phong shading.
  TextureMap metallic_roughness;
  // The spec's "Additions: transparency, emission": `emission` (linear RGB,
  // times emission_map, sRGB-decoded), `occlusion_map` (its red channel,
  // blended toward 1 by occlusion_strength: glTF 2.0, 3.9.3), `opacity`
  // times opacity_map (an alpha channel as data: the base-colour texture's,
  // or MTL map_d), used as alpha_mode says with alpha_cutoff.
  Rgb emission{0, 0, 0};
  TextureMap emission_map;
  TextureMap occlusion_map;
  float occlusion_strength = 1;
  float opacity = 1;
  TextureMap opacity_map;
  AlphaMode alpha_mode = AlphaMode::opaque;
  float alpha_cutoff = 0.5f;

  bool has_colour_maps() const { return texture || specular_map; }
  // Whether shading adds an emission term: a zero `emission` adds nothing,
  // whatever its map.
  bool emits() const { return emission.x > 0 || emission.y > 0 || emission.z > 0; }
  bool reads_second_uv_set() const {
    for (const TextureMap* m :
         {&texture, &bump, &normal_map, &specular_map, &metallic_roughness, &emission_map})
      if (*m && m->uv_set == 1) return true;
    return false;
  }
};

// An indexed triangle mesh with one material. Vertex attributes are parallel
// arrays; `normals` always has one entry per position once loaded; `uvs` is
// empty or has one entry per position, as has `tangents` (xyz the unit
// tangent along increasing u, w = +-1 the handedness: cross(normal, xyz) * w
// points along increasing v, glTF 2.0 3.7.2.1), which normal maps need.
struct Mesh {
  std::vector<Vec3> positions;
  std::vector<Vec3> normals;
  std::vector<Vec2> uvs;
  // A second texture-coordinate set, for maps that read another one (glTF's
  // texCoord); empty or one per position.
  std::vector<Vec2> uvs1;
  std::vector<Vec4> tangents;
  // Linear vertex colours (glTF COLOR_0), empty or one per position: they
  // multiply k_d and k_a (base_color), as OpenGL's GL_COLOR_MATERIAL with
  // GL_AMBIENT_AND_DIFFUSE and glTF do.
  std::vector<Rgb> colors;
  std::vector<uint32_t> indices;  // three per triangle, counter-clockwise front

  std::size_t triangle_count() const { return indices.size() / 3; }
  const std::vector<Vec2>& uv_set(int set) const { return set == 1 ? uvs1 : uvs; }
};

// One mesh placed in the world.
struct Instance {
  std::shared_ptr<const Mesh> mesh;
  uint32_t material = 0;  // index into Scene::materials
  Transform world_from_object;
};

// Where a camera framed from the bounding box looks from, in degrees: it
// sits at the target plus d (sin az cos el, sin el, cos az cos el) (spec,
// "Additions: framing a model"). A scene file's is (0, 0): the spec's
// "Default camera", looking down -z; a model given alone is seen from
// (30, 20).
struct Framing {
  float azimuth = 0;
  float elevation = 0;  // in [-90, 90]
};

struct Scene {
  std::string source;  // the file it came from, for messages
  ImageSettings image;
  std::optional<Camera> camera;  // none: framed from the bounding box
  Framing framing;               // how, when there is no camera
  ShadingModel shading = ShadingModel::phong;
  Rgb ambient{0.1f, 0.1f, 0.1f};  // I_a, including every ambient light
  Fog fog;
  std::optional<Environment> environment;    // none: no light from all around
  std::optional<std::vector<Light>> lights;  // none: the spec's default light
  std::vector<Material> materials;           // [0] is the default material
  std::vector<Instance> instances;           // in file order: depth ties go to the first
  // What loading read past rather than refused (an OBJ whose MTL file is
  // missing draws with the default material), one line each naming the
  // file, for the caller to show.
  std::vector<std::string> warnings;
  // The `animation` block, shared by every frame's copy; none: the scene
  // does not move (illum/animation.h).
  std::shared_ptr<const Animation> animation;

  // Bounding box of all instances in world space; empty when lo > hi.
  struct Bounds {
    Vec3 lo{1e30f, 1e30f, 1e30f}, hi{-1e30f, -1e30f, -1e30f};
    bool empty() const { return lo.x > hi.x; }
  };
  Bounds world_bounds() const;
};

// The camera a render uses: the scene's, or the spec's framing of the
// bounding box for the image's aspect ratio when the scene has none.
Camera resolve_camera(const Scene& scene, int width, int height);

// What `illum render --stats` reports of a scene: triangles over every
// instance, and the distinct images its materials' maps hold with the
// bytes their mip pyramids take.
struct SceneSize {
  std::size_t triangles = 0;
  std::size_t textures = 0;
  std::uint64_t texture_bytes = 0;
};
SceneSize scene_size(const Scene& scene);

// The lights a render uses: the scene's, or the spec's default light (white,
// directional, from the camera's upper left) when the scene lists none.
std::vector<Light> resolve_lights(const Scene& scene, const Camera& camera);

}  // namespace illum
