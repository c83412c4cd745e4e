#include "scene/normals.h"

namespace illum {

std::vector<Vec3> average_face_normals(std::span<const Vec3> positions,
                                       std::span<const uint32_t> indices) {
  std::vector<Vec3> sum(positions.size());
  for (std::size_t t = 0; t + 2 < indices.size(); t += 3) {
    uint32_t a = indices[t], b = indices[t + 1], c = indices[t + 2];
    Vec3 n = face_normal(positions[a], positions[b], positions[c]);
    sum[a] += n;
    sum[b] += n;
    sum[c] += n;
  }
  for (Vec3& n : sum) n = normalize(n);
  return sum;
}

Vec3 polygon_normal(std::span<const Vec3> positions, std::span<const uint32_t> corners) {
  Vec3 n{};
  for (std::size_t i = 0; i < corners.size(); ++i) {
    Vec3 a = positions[corners[i]], b = positions[corners[(i + 1) % corners.size()]];
    n += {(a.y - b.y) * (a.z + b.z), (a.z - b.z) * (a.x + b.x), (a.x - b.x) * (a.y + b.y)};
  }
  return normalize(n);
}

std::vector<Vec3> average_polygon_normals(std::span<const Vec3> positions,
                                          std::span<const uint32_t> corners,
                                          std::span<const uint32_t> start) {
  std::vector<Vec3> sum(positions.size());
  for (std::size_t f = 0; f + 1 < start.size(); ++f) {
    std::span<const uint32_t> polygon = corners.subspan(start[f], start[f + 1] - start[f]);
    Vec3 n = polygon_normal(positions, polygon);
    for (uint32_t v : polygon) sum[v] += n;
  }
  for (Vec3& n : sum) n = normalize(n);
  return sum;
}

}  // namespace illum
