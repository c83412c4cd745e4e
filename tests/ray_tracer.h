// Exact visibility for tests: a bounding volume hierarchy over a scene's
// world-space triangles (median split) and Moller-Trumbore ray-triangle
// intersection (Moller & Trumbore 1997).
#pragma once

#include <algorithm>
#include <cstdint>
#include <vector>

#include "illum/scene.h"

namespace illum::test {

class RayTracer {
 public:
  struct Hit {
    float t = 1e30f;
    Vec3 point, normal;  // geometric normal, unit
    uint32_t instance = 0;
  };

  explicit RayTracer(const Scene& scene) {
    for (uint32_t i = 0; i < scene.instances.size(); ++i) {
      const Instance& inst = scene.instances[i];
      const Mesh& m = *inst.mesh;
      for (std::size_t t = 0; t < m.triangle_count(); ++t)
        triangles_.push_back({inst.world_from_object.point(m.positions[m.indices[3 * t]]),
                              inst.world_from_object.point(m.positions[m.indices[3 * t + 1]]),
                              inst.world_from_object.point(m.positions[m.indices[3 * t + 2]]), i});
    }
    order_.resize(triangles_.size());
    for (uint32_t i = 0; i < order_.size(); ++i) order_[i] = i;
    build(0, uint32_t(order_.size()));
  }

  bool intersect(Vec3 origin, Vec3 dir, float t_max, Hit* hit) const {
    bool any = false;
    float best = t_max;
    Vec3 inv{1 / dir.x, 1 / dir.y, 1 / dir.z};
    std::vector<uint32_t> stack = {0};
    while (!stack.empty()) {
      const Node& n = nodes_[stack.back()];
      stack.pop_back();
      if (!box_hit(n, origin, inv, best)) continue;
      if (n.count) {
        for (uint32_t k = n.first; k < n.first + n.count; ++k) {
          const Tri& tr = triangles_[order_[k]];
          float t;
          if (triangle_hit(tr, origin, dir, t) && t < best) {
            best = t;
            any = true;
            if (!hit) return true;
            hit->t = t;
            hit->point = origin + dir * t;
            hit->normal = normalize(cross(tr.b - tr.a, tr.c - tr.a));
            hit->instance = tr.instance;
          }
        }
      } else {
        stack.push_back(n.first);
        stack.push_back(n.right);
      }
    }
    return any;
  }

 private:
  struct Tri {
    Vec3 a, b, c;
    uint32_t instance;
  };
  struct Node {
    Vec3 lo, hi;
    uint32_t first = 0, count = 0;  // leaf: triangles order_[first, first + count)
    uint32_t right = 0;             // inner (count 0): children `first` and `right`
  };

  uint32_t build(uint32_t begin, uint32_t end) {
    uint32_t index = uint32_t(nodes_.size());
    nodes_.push_back({});
    Vec3 lo{1e30f, 1e30f, 1e30f}, hi = -lo;
    for (uint32_t k = begin; k < end; ++k) {
      const Tri& t = triangles_[order_[k]];
      lo = min(lo, min(t.a, min(t.b, t.c)));
      hi = max(hi, max(t.a, max(t.b, t.c)));
    }
    nodes_[index].lo = lo;
    nodes_[index].hi = hi;
    if (end - begin <= 4) {
      nodes_[index].first = begin;
      nodes_[index].count = end - begin;
      return index;
    }
    Vec3 size = hi - lo;
    int axis = size.x > size.y && size.x > size.z ? 0 : (size.y > size.z ? 1 : 2);
    uint32_t mid = (begin + end) / 2;
    std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                     [&](uint32_t a, uint32_t b) {
                       const Tri &ta = triangles_[a], &tb = triangles_[b];
                       return (ta.a + ta.b + ta.c)[axis] < (tb.a + tb.b + tb.c)[axis];
                     });
    uint32_t left = build(begin, mid);
    uint32_t right = build(mid, end);
    nodes_[index].first = left;
    nodes_[index].right = right;
    nodes_[index].count = 0;
    return index;
  }

  static bool box_hit(const Node& n, Vec3 o, Vec3 inv, float t_max) {
    float t0 = 0, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
      float near = (n.lo[a] - o[a]) * inv[a], far = (n.hi[a] - o[a]) * inv[a];
      if (near > far) std::swap(near, far);
      t0 = std::max(t0, near);
      t1 = std::min(t1, far * 1.0000001f);
      if (t0 > t1) return false;
    }
    return true;
  }

  static bool triangle_hit(const Tri& tr, Vec3 o, Vec3 d, float& t) {
    Vec3 e1 = tr.b - tr.a, e2 = tr.c - tr.a;
    Vec3 p = cross(d, e2);
    float det = dot(e1, p);
    if (std::abs(det) < 1e-12f) return false;
    float inv = 1 / det;
    Vec3 s = o - tr.a;
    float u = dot(s, p) * inv;
    if (u < 0 || u > 1) return false;
    Vec3 q = cross(s, e1);
    float v = dot(d, q) * inv;
    if (v < 0 || u + v > 1) return false;
    t = dot(e2, q) * inv;
    return t > 0;
  }

  std::vector<Tri> triangles_;
  std::vector<uint32_t> order_;
  std::vector<Node> nodes_;
};

}  // namespace illum::test
