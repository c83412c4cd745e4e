#include "scene/primitives.h"

#include <cmath>

namespace illum {

namespace {

// Appends the two triangles of the quad (a, b, c, d), counter-clockwise.
void quad(Mesh& m, uint32_t a, uint32_t b, uint32_t c, uint32_t d) {
  m.indices.insert(m.indices.end(), {a, b, d, b, c, d});
}

void vertex(Mesh& m, Vec3 p, Vec3 n, Vec2 uv) {
  m.positions.push_back(p);
  m.normals.push_back(n);
  m.uvs.push_back(uv);
}

}  // namespace

Mesh make_sphere(float radius, int segments, int rings) {
  // three.js SphereGeometry: theta from the +y pole down, phi around y.
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    float v = float(i) / float(rings);
    float theta = v * kPi;
    for (int j = 0; j <= segments; ++j) {
      float u = float(j) / float(segments);
      float phi = u * 2 * kPi;
      Vec3 n{-std::cos(phi) * std::sin(theta), std::cos(theta), std::sin(phi) * std::sin(theta)};
      vertex(m, n * radius, n, {u, 1 - v});
    }
  }
  auto at = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      uint32_t a = at(i, j + 1), b = at(i, j), c = at(i + 1, j), d = at(i + 1, j + 1);
      // The pole rows would give zero-area triangles: leave them out.
      if (i != 0) m.indices.insert(m.indices.end(), {a, b, d});
      if (i != rings - 1) m.indices.insert(m.indices.end(), {b, c, d});
    }
  return m;
}

Mesh make_cube(float size) {
  // Six faces of four vertices each, with the face normal at every corner.
  Mesh m;
  float h = size / 2;
  struct Face {
    Vec3 n, u, v;  // normal, and the face's right and up axes (u x v = n)
  };
  const Face faces[6] = {{{1, 0, 0}, {0, 0, -1}, {0, 1, 0}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                         {{0, 1, 0}, {1, 0, 0}, {0, 0, -1}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                         {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}},  {{0, 0, -1}, {-1, 0, 0}, {0, 1, 0}}};
  for (const Face& f : faces) {
    uint32_t base = uint32_t(m.positions.size());
    const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
    for (auto& c : corners)
      vertex(m, (f.n + f.u * c[0] + f.v * c[1]) * h, f.n, {(c[0] + 1) / 2, (c[1] + 1) / 2});
    quad(m, base, base + 1, base + 2, base + 3);
  }
  return m;
}

Mesh make_plane(float size, int subdivisions) {
  Mesh m;
  int n = subdivisions;
  for (int i = 0; i <= n; ++i)      // along -z (rows, back to front in uv)
    for (int j = 0; j <= n; ++j) {  // along +x
      float u = float(j) / float(n), v = float(i) / float(n);
      vertex(m, {(u - 0.5f) * size, 0, (0.5f - v) * size}, {0, 1, 0}, {u, v});
    }
  auto at = [&](int i, int j) { return uint32_t(i * (n + 1) + j); };
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) quad(m, at(i, j), at(i, j + 1), at(i + 1, j + 1), at(i + 1, j));
  return m;
}

Mesh make_torus(float radius, float tube, int segments, int rings) {
  // three.js TorusGeometry: the ring lies in the x-y plane around z;
  // `segments` go around the ring, `rings` around the tube.
  Mesh m;
  for (int i = 0; i <= rings; ++i) {
    float v = float(i) / float(rings) * 2 * kPi;
    for (int j = 0; j <= segments; ++j) {
      float u = float(j) / float(segments) * 2 * kPi;
      Vec3 centre{radius * std::cos(u), radius * std::sin(u), 0};
      Vec3 p{(radius + tube * std::cos(v)) * std::cos(u),
             (radius + tube * std::cos(v)) * std::sin(u), tube * std::sin(v)};
      vertex(m, p, normalize(p - centre), {float(j) / float(segments), float(i) / float(rings)});
    }
  }
  auto at = [&](int i, int j) { return uint32_t(i * (segments + 1) + j); };
  for (int i = 1; i <= rings; ++i)
    for (int j = 1; j <= segments; ++j)
      quad(m, at(i, j - 1), at(i - 1, j - 1), at(i - 1, j), at(i, j));
  return m;
}

Mesh make_cylinder(float radius, float height, int segments) {
  // three.js CylinderGeometry (one height segment) with both caps; the axis is y.
  Mesh m;
  float h = height / 2;
  for (int row = 0; row <= 1; ++row) {
    float y = row == 0 ? h : -h;
    for (int j = 0; j <= segments; ++j) {
      float u = float(j) / float(segments);
      float theta = u * 2 * kPi;
      Vec3 n{std::sin(theta), 0, std::cos(theta)};
      vertex(m, {radius * n.x, y, radius * n.z}, n, {u, 1.0f - float(row)});
    }
  }
  for (int j = 0; j < segments; ++j) {
    uint32_t a = uint32_t(j), b = uint32_t(segments + 1 + j);
    m.indices.insert(m.indices.end(), {a, b, a + 1, b, b + 1, a + 1});
  }
  for (int top = 1; top >= 0; --top) {
    float y = top ? h : -h;
    Vec3 n{0, top ? 1.0f : -1.0f, 0};
    uint32_t centre = uint32_t(m.positions.size());
    vertex(m, {0, y, 0}, n, {0.5f, 0.5f});
    for (int j = 0; j <= segments; ++j) {
      float theta = float(j) / float(segments) * 2 * kPi;
      float sx = std::sin(theta), cz = std::cos(theta);
      vertex(m, {radius * sx, y, radius * cz}, n, {sx * 0.5f + 0.5f, cz * 0.5f * n.y + 0.5f});
    }
    for (int j = 0; j < segments; ++j) {
      uint32_t a = centre + 1 + uint32_t(j);
      if (top)
        m.indices.insert(m.indices.end(), {a, a + 1, centre});
      else
        m.indices.insert(m.indices.end(), {a + 1, a, centre});
    }
  }
  return m;
}

}  // namespace illum
