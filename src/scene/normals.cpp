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

}  // namespace illum
