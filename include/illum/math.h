// Small linear-algebra vocabulary for the pipeline: vectors, 4x4 matrices and
// affine transforms. Matrices are column-major and act on column vectors, as in
// OpenGL, so `clip_from_world * p` reads right to left (destination-from-source).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace illum {

inline constexpr float kPi = std::numbers::pi_v<float>;

constexpr float radians(float degrees) {
  return degrees * (kPi / 180.0f);
}

struct Vec2 {
  float x = 0, y = 0;
};

constexpr Vec2 operator+(Vec2 a, Vec2 b) {
  return {a.x + b.x, a.y + b.y};
}
constexpr Vec2 operator*(Vec2 a, float s) {
  return {a.x * s, a.y * s};
}
constexpr Vec2 lerp(Vec2 a, Vec2 b, float t) {
  return {a.x + (b.x - a.x) * t, a.y + (b.y - a.y) * t};
}

struct Vec3 {
  float x = 0, y = 0, z = 0;

  constexpr float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
  constexpr Vec3& operator+=(Vec3 o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  constexpr Vec3& operator-=(Vec3 o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  constexpr Vec3& operator*=(float s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend constexpr bool operator==(Vec3, Vec3) = default;
};

// Linear RGB, one float per channel, not clamped.
using Rgb = Vec3;

constexpr Vec3 operator+(Vec3 a, Vec3 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z};
}
constexpr Vec3 operator-(Vec3 a, Vec3 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z};
}
constexpr Vec3 operator-(Vec3 a) {
  return {-a.x, -a.y, -a.z};
}
constexpr Vec3 operator*(Vec3 a, float s) {
  return {a.x * s, a.y * s, a.z * s};
}
constexpr Vec3 operator*(float s, Vec3 a) {
  return a * s;
}
constexpr Vec3 operator/(Vec3 a, float s) {
  return {a.x / s, a.y / s, a.z / s};
}
// Component-wise product: how a reflectance filters a light's colour.
constexpr Vec3 operator*(Vec3 a, Vec3 b) {
  return {a.x * b.x, a.y * b.y, a.z * b.z};
}

constexpr float dot(Vec3 a, Vec3 b) {
  return a.x * b.x + a.y * b.y + a.z * b.z;
}
constexpr Vec3 cross(Vec3 a, Vec3 b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline float length(Vec3 a) {
  return std::sqrt(dot(a, a));
}
// Unit vector along a; the zero vector stays zero rather than becoming NaN.
inline Vec3 normalize(Vec3 a) {
  float len2 = dot(a, a);
  return len2 > 0 ? a * (1.0f / std::sqrt(len2)) : Vec3{};
}
constexpr Vec3 lerp(Vec3 a, Vec3 b, float t) {
  return a + (b - a) * t;
}
constexpr Vec3 min(Vec3 a, Vec3 b) {
  return {std::min(a.x, b.x), std::min(a.y, b.y), std::min(a.z, b.z)};
}
constexpr Vec3 max(Vec3 a, Vec3 b) {
  return {std::max(a.x, b.x), std::max(a.y, b.y), std::max(a.z, b.z)};
}
constexpr Vec3 clamp01(Vec3 a) {
  return {std::clamp(a.x, 0.0f, 1.0f), std::clamp(a.y, 0.0f, 1.0f), std::clamp(a.z, 0.0f, 1.0f)};
}
inline bool is_finite(Vec3 a) {
  return std::isfinite(a.x) && std::isfinite(a.y) && std::isfinite(a.z);
}

struct Vec4 {
  float x = 0, y = 0, z = 0, w = 0;

  constexpr float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : (i == 2 ? z : w)); }
  constexpr Vec3 xyz() const { return {x, y, z}; }
};

constexpr Vec4 operator+(Vec4 a, Vec4 b) {
  return {a.x + b.x, a.y + b.y, a.z + b.z, a.w + b.w};
}
constexpr Vec4 operator-(Vec4 a, Vec4 b) {
  return {a.x - b.x, a.y - b.y, a.z - b.z, a.w - b.w};
}
constexpr Vec4 operator*(Vec4 a, float s) {
  return {a.x * s, a.y * s, a.z * s, a.w * s};
}
constexpr Vec4 lerp(Vec4 a, Vec4 b, float t) {
  return a + (b - a) * t;
}

// Column-major 4x4 matrix: m[c][r] is row r of column c.
struct Mat4 {
  std::array<std::array<float, 4>, 4> m{};

  static constexpr Mat4 identity() {
    Mat4 r;
    for (int i = 0; i < 4; ++i) r.m[i][i] = 1;
    return r;
  }
  constexpr float operator()(int row, int col) const { return m[col][row]; }
  constexpr float& operator()(int row, int col) { return m[col][row]; }
};

constexpr Mat4 operator*(const Mat4& a, const Mat4& b) {
  Mat4 r;
  for (int c = 0; c < 4; ++c)
    for (int row = 0; row < 4; ++row) {
      float s = 0;
      for (int k = 0; k < 4; ++k) s += a(row, k) * b(k, c);
      r(row, c) = s;
    }
  return r;
}

constexpr Vec4 operator*(const Mat4& a, Vec4 v) {
  return {a(0, 0) * v.x + a(0, 1) * v.y + a(0, 2) * v.z + a(0, 3) * v.w,
          a(1, 0) * v.x + a(1, 1) * v.y + a(1, 2) * v.z + a(1, 3) * v.w,
          a(2, 0) * v.x + a(2, 1) * v.y + a(2, 2) * v.z + a(2, 3) * v.w,
          a(3, 0) * v.x + a(3, 1) * v.y + a(3, 2) * v.z + a(3, 3) * v.w};
}

constexpr Mat4 transpose(const Mat4& a) {
  Mat4 r;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) r(i, j) = a(j, i);
  return r;
}

// General inverse by cofactors; returns false for a singular matrix.
bool invert(const Mat4& a, Mat4& out);

Mat4 translation(Vec3 t);
Mat4 scaling(Vec3 s);
Mat4 rotation_x(float degrees);
Mat4 rotation_y(float degrees);
Mat4 rotation_z(float degrees);
// gluLookAt: world -> eye space, eye at the origin looking down -z.
Mat4 look_at(Vec3 eye, Vec3 target, Vec3 up);
// gluPerspective: eye -> clip space, z_ndc in [-1, 1].
Mat4 perspective(float fov_y_degrees, float aspect, float near, float far);
// glOrtho: the box [l, r] x [b, t] x [-n, -f] of eye space -> the clip cube.
Mat4 orthographic(float l, float r, float b, float t, float n, float f);

// An affine transform with its normal matrix (inverse transpose), so that
// points, directions and normals each go through the right matrix by name.
class Transform {
 public:
  Transform() = default;
  explicit Transform(const Mat4& matrix);

  const Mat4& matrix() const { return matrix_; }
  const Mat4& normal_matrix() const { return normal_matrix_; }
  bool invertible() const { return invertible_; }
  // Whether the transform mirrors (a negative determinant): it turns
  // counter-clockwise triangles clockwise and flips tangent frames.
  bool mirrors() const { return mirrors_; }

  Vec3 point(Vec3 p) const { return (matrix_ * Vec4{p.x, p.y, p.z, 1}).xyz(); }
  Vec3 vector(Vec3 v) const { return (matrix_ * Vec4{v.x, v.y, v.z, 0}).xyz(); }
  // Normals go by the inverse transpose so they stay perpendicular to
  // surfaces under non-uniform scale; the result is renormalized.
  Vec3 normal(Vec3 n) const { return normalize((normal_matrix_ * Vec4{n.x, n.y, n.z, 0}).xyz()); }

 private:
  Mat4 matrix_ = Mat4::identity();
  Mat4 normal_matrix_ = Mat4::identity();
  bool invertible_ = true;
  bool mirrors_ = false;
};

}  // namespace illum
