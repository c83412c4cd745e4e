#include "scene/tangents.h"

#include <cmath>

namespace illum {

namespace {

// The unit vector in n's plane nearest to v; zero when v is along n.
Vec3 in_plane(Vec3 v, Vec3 n) {
  return normalize(v - n * dot(n, v));
}

// Any unit vector orthogonal to unit n (Frisvad 2012's branchless basis,
// Duff et al. 2017's revision).
Vec3 any_orthogonal(Vec3 n) {
  float sign = std::copysign(1.0f, n.z);
  float a = -1.0f / (sign + n.z);
  return {1 + sign * n.x * n.x * a, sign * n.x * n.y * a, -sign * n.x};
}

// The angle at corner p between the edges to q and r, measured in the plane
// of n as mikktspace.c does.
float corner_angle(Vec3 p, Vec3 q, Vec3 r, Vec3 n) {
  Vec3 a = in_plane(q - p, n), b = in_plane(r - p, n);
  return std::acos(std::clamp(dot(a, b), -1.0f, 1.0f));
}

}  // namespace

Mesh with_generated_tangents(const Mesh& mesh, int uv_set) {
  Mesh out = mesh;
  const std::vector<Vec2>& uvs = mesh.uv_set(uv_set);
  if (uvs.empty()) return out;
  const std::size_t vertices = mesh.positions.size();
  // Sums per (vertex, orientation); orientation 1 is left-handed (mirrored uv).
  std::vector<Vec3> sum[2] = {std::vector<Vec3>(vertices), std::vector<Vec3>(vertices)};
  std::vector<uint8_t> used[2] = {std::vector<uint8_t>(vertices), std::vector<uint8_t>(vertices)};
  std::vector<int8_t> orientation(mesh.triangle_count());
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
    const uint32_t* idx = &mesh.indices[3 * t];
    Vec3 p0 = mesh.positions[idx[0]], p1 = mesh.positions[idx[1]], p2 = mesh.positions[idx[2]];
    Vec2 t0 = uvs[idx[0]], t1 = uvs[idx[1]], t2 = uvs[idx[2]];
    Vec3 e1 = p1 - p0, e2 = p2 - p0;
    float du1 = t1.x - t0.x, dv1 = t1.y - t0.y, du2 = t2.x - t0.x, dv2 = t2.y - t0.y;
    float area = du1 * dv2 - du2 * dv1;  // twice the signed uv area
    // dP/du and dP/dv up to the factor 1 / area: directions are all that
    // count (mikktspace.c's default discards magnitudes).
    Vec3 dp_du = (e1 * dv2 - e2 * dv1) * (area < 0 ? -1.0f : 1.0f);
    Vec3 dp_dv = (e2 * du1 - e1 * du2) * (area < 0 ? -1.0f : 1.0f);
    // The orientation: whether (n, dP/du, dP/dv) is right-handed about the
    // triangle's normals. mikktspace.c reads it off the sign of the uv area,
    // which is the same for counter-clockwise triangles; this holds for
    // either winding.
    Vec3 n_sum = mesh.normals[idx[0]] + mesh.normals[idx[1]] + mesh.normals[idx[2]];
    int side = dot(cross(n_sum, dp_du), dp_dv) < 0 ? 1 : 0;
    orientation[t] = int8_t(side);
    bool degenerate = !(std::abs(area) > 0) || !(dot(dp_du, dp_du) > 0);
    for (int c = 0; c < 3; ++c) {
      uint32_t v = idx[c];
      used[side][v] = 1;
      if (degenerate) continue;
      Vec3 n = mesh.normals[v];
      Vec3 tangent = in_plane(dp_du, n);
      float angle = corner_angle(mesh.positions[v], mesh.positions[idx[(c + 1) % 3]],
                                 mesh.positions[idx[(c + 2) % 3]], n);
      if (std::isfinite(angle)) sum[side][v] += tangent * angle;
    }
  }
  // A vertex used from both sides gets a twin for its negative-area corners.
  std::vector<uint32_t> twin(vertices, UINT32_MAX);
  for (std::size_t v = 0; v < vertices; ++v)
    if (used[0][v] && used[1][v]) {
      twin[v] = uint32_t(out.positions.size());
      out.positions.push_back(mesh.positions[v]);
      out.normals.push_back(mesh.normals[v]);
      for (auto* set : {&out.uvs, &out.uvs1})
        if (!set->empty()) set->push_back((*set)[v]);
      if (!out.colors.empty()) out.colors.push_back(mesh.colors[v]);
    }
  for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
    if (orientation[t] == 1)
      for (int c = 0; c < 3; ++c) {
        uint32_t& v = out.indices[3 * t + std::size_t(c)];
        if (twin[v] != UINT32_MAX) v = twin[v];
      }
  out.tangents.resize(out.positions.size());
  auto finish = [&](std::size_t v, int side) {
    Vec3 n = mesh.normals[v];
    Vec3 t = in_plane(sum[side][v], n);
    if (!(dot(t, t) > 0)) t = any_orthogonal(n);
    return Vec4{t.x, t.y, t.z, side == 1 ? -1.0f : 1.0f};
  };
  for (std::size_t v = 0; v < vertices; ++v) {
    out.tangents[v] = finish(v, used[1][v] && !used[0][v] ? 1 : 0);
    if (twin[v] != UINT32_MAX) out.tangents[twin[v]] = finish(v, 1);
  }
  return out;
}

}  // namespace illum
