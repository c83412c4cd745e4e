// A glTF file's animations and skins (glTF 2.0, 3.7.3 skins, 3.7.2.2 morph
// targets, 3.11 animations and Appendix C's interpolation), kept from
// loading so that every frame poses the model at its time without reading
// the file again: node transforms, morph weights and joint matrices.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "illum/scene.h"

namespace illum {

struct GltfNode {
  Vec3 translation{0, 0, 0};
  Vec4 rotation{0, 0, 0, 1};  // unit quaternion, x y z w
  Vec3 scale{1, 1, 1};
  std::optional<Mat4> matrix;  // a node given by `matrix` is not animated
  std::vector<float> weights;  // the morph weights: the node's, else its mesh's
  std::vector<int> children;
};

enum class GltfInterpolation { linear, step, cubic_spline };

struct GltfSampler {
  std::vector<float> input;   // key times, seconds, increasing
  std::vector<float> output;  // per key `components` values (x3 for cubic: in, value, out)
  int components = 3;
  GltfInterpolation interpolation = GltfInterpolation::linear;
};

struct GltfChannel {
  enum class Path { translation, rotation, scale, weights };
  int node = 0;
  Path path = Path::translation;
  int sampler = 0;
};

struct GltfClip {
  std::string name;
  std::vector<GltfSampler> samplers;
  std::vector<GltfChannel> channels;
  float duration = 0;  // the last key time over its samplers
};

struct GltfSkin {
  std::vector<int> joints;
  std::vector<Mat4> inverse_bind;  // one per joint
};

// One part of the loaded model (LoadedModel::parts, in order) and what
// poses it: the node path from a root that placed it, its world at rest
// (baked into the loaded mesh), and for a skinned or morphed part its
// vertices in the mesh's own space with their joints, weights and targets.
struct GltfPart {
  std::vector<int> path;
  Mat4 rest_world = Mat4::identity();
  int skin = -1;
  int influences = 0;                    // joints per vertex: 4 per JOINTS_n set
  std::vector<uint32_t> joints;          // influences per vertex, into the skin's joints
  std::vector<float> weights;            // as many
  std::vector<Vec3> positions, normals;  // the mesh's own, before any transform
  std::vector<std::vector<Vec3>> morph_positions, morph_normals;  // per target
  bool deforms() const { return skin >= 0 || !morph_positions.empty(); }
};

struct GltfRig {
  std::vector<GltfNode> nodes;
  std::vector<int> roots;  // the scene's root nodes
  std::vector<GltfSkin> skins;
  std::vector<GltfClip> clips;
  std::vector<GltfPart> parts;
};

// A sampler's value at t (Appendix C): step, linear (slerp for a rotation,
// `rotation` true) or the cubic Hermite spline of its tangents; the first
// value before the first key, the last after the last.
std::vector<float> sample(const GltfSampler& s, float t, bool rotation);

// The spherical linear interpolation of unit quaternions, the shorter way.
Vec4 slerp(Vec4 a, Vec4 b, float s);

// A node's local matrix, T * R * S (glTF 2.0, 3.5.3).
Mat4 local_matrix(const GltfNode& node);

// The rotation of the unit quaternion (x, y, z, w) (glTF 2.0, 3.5.2), in
// double, as the node's own matrix and its animated pose both take it.
Mat4 unit_quaternion_matrix(double x, double y, double z, double w);

// Each node's world matrix with `clip` playing at t (none: the rest pose):
// the nodes reached from the parts' paths and the skins' joints.
struct GltfPose {
  std::vector<Mat4> world;                  // per node
  std::vector<std::vector<float>> weights;  // per node
};
GltfPose pose(const GltfRig& rig, const GltfClip* clip, float t);

// How a part is drawn in a pose: a rigid part moves its loaded mesh by
// `moved` (its world now times its world at rest inverted); a deformed one
// gets a mesh of its own, in the model's space, from `loaded`'s.
struct PosedPart {
  Mat4 moved = Mat4::identity();
  std::shared_ptr<const Mesh> mesh;  // null for a rigid part
};
PosedPart pose_part(const GltfRig& rig, std::size_t part, const GltfPose& pose,
                    const std::shared_ptr<const Mesh>& loaded);

}  // namespace illum
