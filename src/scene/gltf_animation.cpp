#include "scene/gltf_animation.h"

#include <algorithm>
#include <cmath>

namespace illum {

Mat4 unit_quaternion_matrix(double x, double y, double z, double w) {
  Mat4 r = Mat4::identity();
  r(0, 0) = float(1 - 2 * (y * y + z * z));
  r(0, 1) = float(2 * (x * y - z * w));
  r(0, 2) = float(2 * (x * z + y * w));
  r(1, 0) = float(2 * (x * y + z * w));
  r(1, 1) = float(1 - 2 * (x * x + z * z));
  r(1, 2) = float(2 * (y * z - x * w));
  r(2, 0) = float(2 * (x * z - y * w));
  r(2, 1) = float(2 * (y * z + x * w));
  r(2, 2) = float(1 - 2 * (x * x + y * y));
  return r;
}

namespace {

Vec4 normalized(Vec4 q) {
  double len =
      std::sqrt(double(q.x) * q.x + double(q.y) * q.y + double(q.z) * q.z + double(q.w) * q.w);
  if (!(len > 0)) return {0, 0, 0, 1};
  return {float(q.x / len), float(q.y / len), float(q.z / len), float(q.w / len)};
}

Mat4 rotation_matrix(Vec4 q) {
  return unit_quaternion_matrix(q.x, q.y, q.z, q.w);
}

// The key segment [i, i + 1] holding t, and how far along it t is.
void segment(const std::vector<float>& input, float t, std::size_t& i, double& s, double& dt) {
  auto after = std::upper_bound(input.begin(), input.end(), t);
  i = std::size_t(after - input.begin()) - 1;
  dt = double(input[i + 1]) - double(input[i]);
  s = dt > 0 ? (double(t) - double(input[i])) / dt : 0;
}

}  // namespace

Vec4 slerp(Vec4 a, Vec4 b, float s) {
  double d = double(a.x) * b.x + double(a.y) * b.y + double(a.z) * b.z + double(a.w) * b.w;
  // q and -q are one rotation: go the shorter way.
  if (d < 0) {
    b = {-b.x, -b.y, -b.z, -b.w};
    d = -d;
  }
  double wa = 1 - s, wb = s;
  // Nearly parallel: the sine below vanishes, and lerp is as exact.
  if (d < 0.9995) {
    double theta = std::acos(std::min(d, 1.0)), sine = std::sin(theta);
    wa = std::sin((1 - s) * theta) / sine;
    wb = std::sin(s * theta) / sine;
  }
  return normalized({float(wa * a.x + wb * b.x), float(wa * a.y + wb * b.y),
                     float(wa * a.z + wb * b.z), float(wa * a.w + wb * b.w)});
}

std::vector<float> sample(const GltfSampler& s, float t, bool rotation) {
  const std::size_t n = std::size_t(s.components), keys = s.input.size();
  const bool cubic = s.interpolation == GltfInterpolation::cubic_spline;
  // Key k's value: element k, or the middle of in-tangent, value, out-tangent.
  auto value = [&](std::size_t k, std::size_t c) {
    return cubic ? s.output[(3 * k + 1) * n + c] : s.output[k * n + c];
  };
  std::vector<float> out(n);
  auto key_value = [&](std::size_t k) {
    for (std::size_t c = 0; c < n; ++c) out[c] = value(k, c);
  };
  if (keys == 1 || t <= s.input.front()) {
    key_value(0);
  } else if (t >= s.input.back()) {
    key_value(keys - 1);
  } else {
    std::size_t i = 0;
    double u = 0, dt = 0;
    segment(s.input, t, i, u, dt);
    if (s.interpolation == GltfInterpolation::step) {
      key_value(i);
    } else if (!cubic && rotation) {
      Vec4 q =
          slerp({value(i, 0), value(i, 1), value(i, 2), value(i, 3)},
                {value(i + 1, 0), value(i + 1, 1), value(i + 1, 2), value(i + 1, 3)}, float(u));
      out = {q.x, q.y, q.z, q.w};
    } else if (!cubic) {
      for (std::size_t c = 0; c < n; ++c)
        out[c] = float(value(i, c) + (double(value(i + 1, c)) - value(i, c)) * u);
    } else {
      // Appendix C: p(u) = (2u^3 - 3u^2 + 1) v_k + dt (u^3 - 2u^2 + u) b_k
      //                  + (-2u^3 + 3u^2) v_k+1 + dt (u^3 - u^2) a_k+1,
      // b_k key k's out-tangent, a_k+1 key k+1's in-tangent.
      double u2 = u * u, u3 = u2 * u;
      for (std::size_t c = 0; c < n; ++c) {
        double out_tangent = s.output[(3 * i + 2) * n + c];
        double in_tangent = s.output[(3 * (i + 1)) * n + c];
        out[c] = float((2 * u3 - 3 * u2 + 1) * value(i, c) + dt * (u3 - 2 * u2 + u) * out_tangent +
                       (-2 * u3 + 3 * u2) * value(i + 1, c) + dt * (u3 - u2) * in_tangent);
      }
    }
  }
  if (rotation && n == 4) {
    Vec4 q = normalized({out[0], out[1], out[2], out[3]});
    out = {q.x, q.y, q.z, q.w};
  }
  return out;
}

Mat4 local_matrix(const GltfNode& node) {
  if (node.matrix) return *node.matrix;
  return translation(node.translation) * rotation_matrix(normalized(node.rotation)) *
         scaling(node.scale);
}

GltfPose pose(const GltfRig& rig, const GltfClip* clip, float t) {
  std::vector<GltfNode> nodes = rig.nodes;
  if (clip)
    for (const GltfChannel& ch : clip->channels) {
      GltfNode& node = nodes[std::size_t(ch.node)];
      std::vector<float> v = sample(clip->samplers[std::size_t(ch.sampler)], t,
                                    ch.path == GltfChannel::Path::rotation);
      switch (ch.path) {
        case GltfChannel::Path::translation:
          node.translation = {v[0], v[1], v[2]};
          break;
        case GltfChannel::Path::rotation:
          node.rotation = {v[0], v[1], v[2], v[3]};
          break;
        case GltfChannel::Path::scale:
          node.scale = {v[0], v[1], v[2]};
          break;
        case GltfChannel::Path::weights:
          node.weights = v;
          break;
      }
    }
  GltfPose p;
  p.world.assign(nodes.size(), Mat4::identity());
  p.weights.resize(nodes.size());
  std::vector<bool> seen(nodes.size(), false);
  // Depth first from the roots, parents before children; a node reached
  // twice keeps its first world, as the loader's first instance does.
  std::vector<std::pair<int, Mat4>> stack;
  for (auto r = rig.roots.rbegin(); r != rig.roots.rend(); ++r)
    stack.push_back({*r, Mat4::identity()});
  while (!stack.empty()) {
    auto [index, parent] = stack.back();
    stack.pop_back();
    std::size_t i = std::size_t(index);
    if (seen[i]) continue;
    seen[i] = true;
    p.world[i] = parent * local_matrix(nodes[i]);
    p.weights[i] = nodes[i].weights;
    for (auto c = nodes[i].children.rbegin(); c != nodes[i].children.rend(); ++c)
      stack.push_back({*c, p.world[i]});
  }
  return p;
}

namespace {

// The part's vertices with its morph targets weighted in (glTF 2.0,
// 3.7.2.2: p = p_0 + sum of w_i d_i).
void morph(const GltfPart& part, const std::vector<float>& weights, std::vector<Vec3>& positions,
           std::vector<Vec3>& normals) {
  positions = part.positions;
  normals = part.normals;
  for (std::size_t k = 0; k < part.morph_positions.size() && k < weights.size(); ++k) {
    float w = weights[k];
    if (w == 0) continue;
    for (std::size_t v = 0; v < positions.size(); ++v)
      positions[v] += part.morph_positions[k][v] * w;
    if (k < part.morph_normals.size() && !part.morph_normals[k].empty())
      for (std::size_t v = 0; v < normals.size(); ++v) normals[v] += part.morph_normals[k][v] * w;
  }
}

}  // namespace

PosedPart pose_part(const GltfRig& rig, std::size_t index, const GltfPose& pose,
                    const std::shared_ptr<const Mesh>& loaded) {
  const GltfPart& part = rig.parts[index];
  const std::size_t node = std::size_t(part.path.back());
  PosedPart out;
  if (!part.deforms()) {
    Mat4 rest_inverse;
    if (invert(part.rest_world, rest_inverse)) out.moved = pose.world[node] * rest_inverse;
    return out;
  }
  // A mesh the scene remade with other vertices cannot be matched up.
  if (loaded->positions.size() != part.positions.size()) return out;
  std::vector<Vec3> positions, normals;
  morph(part, pose.weights[node], positions, normals);
  auto mesh = std::make_shared<Mesh>(*loaded);
  const std::size_t n = positions.size();
  if (part.skin < 0) {
    Transform world(pose.world[node]);
    for (std::size_t v = 0; v < n; ++v) {
      mesh->positions[v] = world.point(positions[v]);
      if (v < normals.size()) mesh->normals[v] = world.normal(normals[v]);
    }
  } else {
    // glTF 2.0, 3.7.3: joint matrix j = world(joint j) * inverseBindMatrix j;
    // a vertex goes by the weighted sum of its joints' matrices, and the
    // skinned mesh's own node transform is not applied.
    const GltfSkin& skin = rig.skins[std::size_t(part.skin)];
    std::vector<Mat4> joint(skin.joints.size());
    for (std::size_t j = 0; j < joint.size(); ++j)
      joint[j] = pose.world[std::size_t(skin.joints[j])] * skin.inverse_bind[j];
    const std::size_t k = std::size_t(part.influences);
    for (std::size_t v = 0; v < n; ++v) {
      Mat4 m;
      for (std::size_t i = 0; i < k; ++i) {
        float w = part.weights[v * k + i];
        if (w == 0) continue;
        const Mat4& jm = joint[part.joints[v * k + i]];
        for (int c = 0; c < 4; ++c)
          for (int r = 0; r < 4; ++r) m(r, c) += w * jm(r, c);
      }
      Transform skinning(m);
      mesh->positions[v] = skinning.point(positions[v]);
      if (v < normals.size()) mesh->normals[v] = skinning.normal(normals[v]);
    }
  }
  out.mesh = std::move(mesh);
  return out;
}

}  // namespace illum
