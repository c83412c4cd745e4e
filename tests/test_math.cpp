#include <gtest/gtest.h>

#include <cmath>
#include <type_traits>

#include "illum/fast_math.h"
#include "illum/math.h"
#include "test_support.h"

using namespace illum;

using illum::test::expect_near;

TEST(Math, InverseTimesMatrixIsIdentity) {
  Mat4 m = translation({1, -2, 3}) * rotation_y(30) * rotation_x(-70) * scaling({2, 0.5f, 3});
  Mat4 inv;
  ASSERT_TRUE(invert(m, inv));
  Mat4 p = m * inv;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(p(r, c), r == c ? 1.0f : 0.0f, 1e-5f);
}

TEST(Math, SingularMatrixIsNotInverted) {
  Mat4 inv;
  EXPECT_FALSE(invert(scaling({1, 0, 1}), inv));
}

TEST(Math, RotationsAreCounterClockwiseAboutTheirAxis) {
  expect_near(Transform(rotation_z(90)).point({1, 0, 0}), {0, 1, 0});
  expect_near(Transform(rotation_x(90)).point({0, 1, 0}), {0, 0, 1});
  expect_near(Transform(rotation_y(90)).point({0, 0, 1}), {1, 0, 0});
}

TEST(Math, LookAtPutsTheTargetOnTheNegativeZAxis) {
  Transform eye_from_world(look_at({3, 4, 5}, {1, 1, 1}, {0, 1, 0}));
  Vec3 t = eye_from_world.point({1, 1, 1});
  expect_near(t, {0, 0, -length(Vec3{2, 3, 4})}, 1e-5f);
  expect_near(eye_from_world.point({3, 4, 5}), {0, 0, 0});
}

TEST(Math, PerspectiveMapsNearAndFarToMinusOneAndOne) {
  Mat4 p = perspective(60, 1.5f, 0.5f, 20);
  Vec4 n = p * Vec4{0, 0, -0.5f, 1}, f = p * Vec4{0, 0, -20, 1};
  EXPECT_NEAR(n.z / n.w, -1, 1e-6f);
  EXPECT_NEAR(f.z / f.w, 1, 1e-5f);
  // The top of the view at distance 1 is tan(30 degrees).
  Vec4 top = p * Vec4{0, std::tan(radians(30)), -1, 1};
  EXPECT_NEAR(top.y / top.w, 1, 1e-6f);
}

TEST(Math, NormalsStayPerpendicularUnderNonUniformScale) {
  // A 45-degree slope squashed in y: the transformed tangent and the
  // inverse-transpose normal must stay perpendicular.
  Transform t(scaling({1, 0.25f, 1}) * rotation_z(10));
  Vec3 tangent = t.vector(normalize(Vec3{1, 1, 0}));
  Vec3 normal = t.normal(normalize(Vec3{-1, 1, 0}));
  EXPECT_NEAR(dot(tangent, normal), 0, 1e-6f);
  EXPECT_NEAR(length(normal), 1, 1e-6f);
  // Transforming the normal like a vector would not be perpendicular.
  EXPECT_GT(std::abs(dot(tangent, normalize(t.vector(normalize(Vec3{-1, 1, 0}))))), 0.1f);
}

TEST(Math, NormalizeOfZeroIsZero) {
  expect_near(normalize(Vec3{}), {0, 0, 0});
}

// The shading loops' exp, log and pow (illum/fast_math.h) against libm's.
TEST(FastMath, ExpLogAndPowAgreeWithLibm) {
  double worst_log = 0, worst_exp = 0, worst_pow = 0;
  for (float x = 1e-30f; x < 1e30f; x *= 1.01317f) {
    // log near 1 is near 0: its error is measured against max(1, |ln x|).
    double exact = std::log(double(x));
    worst_log =
        std::max(worst_log, std::abs(fast::log(x) - exact) / std::max(1.0, std::abs(exact)));
  }
  for (float x = -87; x < 88; x += 0.0173f) {
    double exact = std::exp(double(x));
    worst_exp = std::max(worst_exp, std::abs(fast::exp(x) - exact) / exact);
  }
  // The specular powers: cosines in (0, 1], exponents of the spec's range.
  for (float p : {0.5f, 1.0f, 2.0f, 10.0f, 40.0f, 128.0f, 1000.0f})
    for (float c = 0.0005f; c <= 1.0f; c += 0.0005f) {
      double exact = std::pow(double(c), double(p));
      if (exact < 1e-6) continue;  // far below what an 8-bit image shows
      worst_pow = std::max(worst_pow, std::abs(fast::pow(c, p) - exact) / exact);
    }
  EXPECT_LT(worst_log, 3e-7);
  EXPECT_LT(worst_exp, 3e-7);
  EXPECT_LT(worst_pow, 1e-5);
  EXPECT_EQ(fast::pow(0.0f, 40.0f), 0.0f);
  EXPECT_EQ(fast::exp(-100.0f), 0.0f);
  EXPECT_FLOAT_EQ(fast::pow(1.0f, 1000.0f), 1.0f);
}

// Repeated squaring for whole exponents: within (p + 8) roundings of the
// exact power (one per product), chosen by with_power for 1..255 only,
// and at 0 and 1 exact.
TEST(FastMath, WholePowersAreWithinTheirRoundings) {
  int whole = 0, any = 0;
  for (int p = 1; p <= 256; ++p) {
    double worst = 0;
    fast::with_power(float(p), [&](auto power) {
      constexpr bool is_whole = !std::is_same_v<decltype(power), fast::AnyPower>;
      ++(is_whole ? whole : any);
      if (is_whole) {
        EXPECT_EQ(power(0.0f), 0.0f) << p;
        EXPECT_EQ(power(1.0f), 1.0f) << p;
      }
      for (float c = 0.0005f; c <= 1.0f; c += 0.0005f) {
        const double exact = std::pow(double(c), double(p));
        // Subnormal results keep fewer bits; fast::pow is held to its own
        // test's range above.
        if (exact < (is_whole ? 1e-30 : 1e-6)) continue;
        worst = std::max(worst, std::abs(power(c) - exact) / exact);
      }
    });
    EXPECT_LT(worst, p <= 255 ? (p + 8) * 0x1p-24 : 1e-5) << p;
  }
  EXPECT_EQ(whole, 255);
  EXPECT_EQ(any, 1);
  fast::with_power(2.5f, [](auto power) {
    EXPECT_TRUE((std::is_same_v<decltype(power), fast::AnyPower>));
    EXPECT_FLOAT_EQ(power(0.25f), 0.03125f);
  });
}
