#include "illum/math.h"

namespace illum {

bool invert(const Mat4& a, Mat4& out) {
  // Gauss-Jordan elimination with partial pivoting, in double so that the
  // normal matrix of a badly scaled transform keeps its precision.
  double w[4][8];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      w[r][c] = a(r, c);
      w[r][c + 4] = r == c ? 1.0 : 0.0;
    }
  for (int col = 0; col < 4; ++col) {
    int pivot = col;
    for (int r = col + 1; r < 4; ++r)
      if (std::abs(w[r][col]) > std::abs(w[pivot][col])) pivot = r;
    if (std::abs(w[pivot][col]) < 1e-30) return false;
    if (pivot != col)
      for (int c = 0; c < 8; ++c) std::swap(w[pivot][c], w[col][c]);
    double inv = 1.0 / w[col][col];
    for (int c = 0; c < 8; ++c) w[col][c] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == col) continue;
      double f = w[r][col];
      if (f == 0) continue;
      for (int c = 0; c < 8; ++c) w[r][c] -= f * w[col][c];
    }
  }
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out(r, c) = static_cast<float>(w[r][c + 4]);
  return true;
}

namespace {

// A matrix as textbooks print it, row by row.
Mat4 from_rows(const float (&rows)[4][4]) {
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = rows[r][c];
  return m;
}

}  // namespace

Mat4 translation(Vec3 t) {
  return from_rows({{1, 0, 0, t.x}, {0, 1, 0, t.y}, {0, 0, 1, t.z}, {0, 0, 0, 1}});
}

Mat4 scaling(Vec3 s) {
  return from_rows({{s.x, 0, 0, 0}, {0, s.y, 0, 0}, {0, 0, s.z, 0}, {0, 0, 0, 1}});
}

// Right-handed rotations: counter-clockwise seen from the axis's positive end.
Mat4 rotation_x(float degrees) {
  const float c = std::cos(radians(degrees)), s = std::sin(radians(degrees));
  return from_rows({{1, 0, 0, 0}, {0, c, -s, 0}, {0, s, c, 0}, {0, 0, 0, 1}});
}

Mat4 rotation_y(float degrees) {
  const float c = std::cos(radians(degrees)), s = std::sin(radians(degrees));
  return from_rows({{c, 0, s, 0}, {0, 1, 0, 0}, {-s, 0, c, 0}, {0, 0, 0, 1}});
}

Mat4 rotation_z(float degrees) {
  const float c = std::cos(radians(degrees)), s = std::sin(radians(degrees));
  return from_rows({{c, -s, 0, 0}, {s, c, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}});
}

Mat4 look_at(Vec3 eye, Vec3 target, Vec3 up) {
  // gluLookAt (OpenGL 2.1 reference pages): f = forward, s = f x up, u = s x f.
  Vec3 f = normalize(target - eye);
  Vec3 s = normalize(cross(f, up));
  Vec3 u = cross(s, f);
  Mat4 r = Mat4::identity();
  r(0, 0) = s.x;
  r(0, 1) = s.y;
  r(0, 2) = s.z;
  r(1, 0) = u.x;
  r(1, 1) = u.y;
  r(1, 2) = u.z;
  r(2, 0) = -f.x;
  r(2, 1) = -f.y;
  r(2, 2) = -f.z;
  r(0, 3) = -dot(s, eye);
  r(1, 3) = -dot(u, eye);
  r(2, 3) = dot(f, eye);
  return r;
}

Mat4 perspective(float fov_y_degrees, float aspect, float near, float far) {
  // gluPerspective: f = cot(fovy / 2).
  float f = 1.0f / std::tan(radians(fov_y_degrees) * 0.5f);
  Mat4 r;
  r(0, 0) = f / aspect;
  r(1, 1) = f;
  r(2, 2) = (far + near) / (near - far);
  r(2, 3) = 2 * far * near / (near - far);
  r(3, 2) = -1;
  return r;
}

Mat4 orthographic(float l, float r, float b, float t, float n, float f) {
  // glOrtho (OpenGL 2.1 reference pages).
  Mat4 m = Mat4::identity();
  m(0, 0) = 2 / (r - l);
  m(1, 1) = 2 / (t - b);
  m(2, 2) = -2 / (f - n);
  m(0, 3) = -(r + l) / (r - l);
  m(1, 3) = -(t + b) / (t - b);
  m(2, 3) = -(f + n) / (f - n);
  return m;
}

Transform::Transform(const Mat4& matrix) : matrix_(matrix) {
  Mat4 inverse;
  // Only the linear 3x3 part matters for normals; the translation column of
  // the inverse transpose lands in the bottom row and meets w = 0.
  invertible_ = invert(matrix, inverse);
  normal_matrix_ = invertible_ ? transpose(inverse) : Mat4::identity();
  const Mat4& m = matrix;
  float det = m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1)) -
              m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0)) +
              m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0));
  mirrors_ = det < 0;
}

}  // namespace illum
