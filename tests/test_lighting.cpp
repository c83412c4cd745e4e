// Each formula of the illumination equation against values worked out by
// hand from the spec and the lecture.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>
#include <vector>

#include "light/incident_lanes.h"
#include "shade/illumination.h"

using namespace illum;

namespace {

const Vec3 kUp{0, 1, 0};

Vec3 dir_at(float degrees_from_up) {  // unit vector in the x-y plane
  return {std::sin(radians(degrees_from_up)), std::cos(radians(degrees_from_up)), 0};
}

void expect_rgb(Rgb a, float v, float eps = 1e-6f) {
  EXPECT_NEAR(a.x, v, eps);
  EXPECT_NEAR(a.y, v, eps);
  EXPECT_NEAR(a.z, v, eps);
}

}  // namespace

TEST(Lambert, CosineLawGivesHalfAtSixtyDegrees) {
  Lambert l{{0.8f, 0.8f, 0.8f}};
  expect_rgb(l.reflect(kUp, dir_at(0), kUp).diffuse, 0.8f);
  expect_rgb(l.reflect(kUp, dir_at(60), kUp).diffuse, 0.4f);
  // Light behind the surface: max(cos, 0) = 0.
  expect_rgb(l.reflect(kUp, dir_at(120), kUp).diffuse, 0);
  expect_rgb(l.reflect(kUp, dir_at(60), kUp).specular, 0);
}

TEST(Phong, ReflectedRayDotViewToThePowerP) {
  Phong p{{0.5f, 0.5f, 0.5f}, {1, 1, 1}, 10};
  // s at 30 degrees one side: r at 30 degrees the other side.
  Vec3 s = dir_at(-30), r = dir_at(30);
  expect_rgb(p.reflect(kUp, s, r).specular, 1);  // viewing along r: (r.v)^p = 1
  // Viewing straight down the normal: r.v = cos 30.
  expect_rgb(p.reflect(kUp, s, kUp).specular, std::pow(std::cos(radians(30)), 10.0f), 1e-6f);
  // The diffuse term is the Lambert one.
  expect_rgb(p.reflect(kUp, s, kUp).diffuse, 0.5f * std::cos(radians(30)), 1e-6f);
  // Viewing from beyond 90 degrees of r: r.v < 0 clamps to 0.
  expect_rgb(p.reflect(kUp, s, dir_at(-80)).specular, 0);
}

TEST(Phong, NoSpecularWhenTheLightIsBehind) {
  Phong p{{0.5f, 0.5f, 0.5f}, {1, 1, 1}, 0};
  Reflectance r = p.reflect(kUp, dir_at(100), dir_at(-80));
  expect_rgb(r.specular, 0);
  expect_rgb(r.diffuse, 0);
}

TEST(Phong, ZeroToTheZeroIsOne) {
  // p = 0: S = max(r.v, 0)^0 = 1 even where r.v <= 0, while n.s > 0.
  Phong p{{0, 0, 0}, {1, 1, 1}, 0};
  expect_rgb(p.reflect(kUp, dir_at(-30), dir_at(-80)).specular, 1);
}

TEST(BlinnPhong, HalfVectorDotNormalToThePowerP) {
  BlinnPhong b{{0, 0, 0}, {1, 1, 1}, 8};
  // s at -20, v at 60 degrees: h at 20 degrees from n.
  expect_rgb(b.reflect(kUp, dir_at(-20), dir_at(60)).specular,
             std::pow(std::cos(radians(20)), 8.0f), 1e-6f);
  // Mirror configuration: h = n.
  expect_rgb(b.reflect(kUp, dir_at(-40), dir_at(40)).specular, 1);
}

TEST(BlinnPhong, OppositeLightAndViewGiveNoSpecular) {
  // s + v = 0: the spec sets S = 0 (h is undefined).
  BlinnPhong b{{0, 0, 0}, {1, 1, 1}, 0};
  Vec3 s = dir_at(80);
  expect_rgb(b.reflect(kUp, s, -s).specular, 0);
}

TEST(CookTorrance, WhiteLambertianLobeEqualsLambert) {
  // Spec: "a white Lambertian surface gives the same image under both" -
  // the diffuse lobe with F -> 0 is base_color * n.s. With metallic 0 and the
  // light at normal incidence F = F0 = 0.04 at the mirror direction.
  CookTorrance ct{{1, 1, 1}, 1.0f, 0};
  Reflectance r = ct.reflect(kUp, kUp, kUp);
  expect_rgb(r.diffuse, 1 - 0.04f, 1e-6f);
}

TEST(CookTorrance, MatchesTheFormulasEvaluatedHere) {
  // An independent evaluation from Walter et al. 2007 (GGX D), Heitz 2014
  // (height-correlated Smith G2 = 1 / (1 + Lambda(v) + Lambda(l))) and
  // Schlick 1994, in double precision.
  const double alpha = 0.3, metallic = 0.25;
  const Vec3 base{0.9f, 0.5f, 0.2f};
  CookTorrance ct{base, float(alpha), float(metallic)};
  Vec3 s = normalize(Vec3{0.3f, 0.8f, 0.2f}), v = normalize(Vec3{-0.5f, 0.7f, 0.1f});
  Reflectance r = ct.reflect(kUp, s, v);
  auto lambda = [&](double cos_t) {
    double tan2 = (1 - cos_t * cos_t) / (cos_t * cos_t);
    return (-1 + std::sqrt(1 + alpha * alpha * tan2)) / 2;
  };
  Vec3 h = normalize(s + v);
  double ns = s.y, nv = v.y, nh = h.y, vh = dot(v, h);
  double d = alpha * alpha / (M_PI * std::pow(nh * nh * (alpha * alpha - 1) + 1, 2));
  double g = 1 / (1 + lambda(nv) + lambda(ns));
  for (int c = 0; c < 3; ++c) {
    double f0 = 0.04 * (1 - metallic) + base[c] * metallic;
    double f = f0 + (1 - f0) * std::pow(1 - vh, 5);
    double spec = M_PI * d * g * f / (4 * ns * nv) * ns;
    double diff = (1 - f) * (1 - metallic) * base[c] * ns;
    EXPECT_NEAR(r.specular[c], spec, 1e-5 * std::max(1.0, spec)) << c;
    EXPECT_NEAR(r.diffuse[c], diff, 1e-6) << c;
  }
}

TEST(CookTorrance, Reciprocity) {
  // Helmholtz: f_r(s, v) = f_r(v, s). The bracket is pi f_r (n.s), so divide it out.
  CookTorrance ct{{0.7f, 0.6f, 0.5f}, 0.2f, 0.5f};
  for (int i = 0; i < 50; ++i) {
    Vec3 a = normalize(
        Vec3{std::sin(i * 1.3f), 0.2f + std::abs(std::cos(i * 0.7f)), std::cos(i * 2.1f)});
    Vec3 b = normalize(
        Vec3{std::cos(i * 0.9f), 0.1f + std::abs(std::sin(i * 1.1f)), std::sin(i * 0.4f)});
    Reflectance ab = ct.reflect(kUp, a, b), ba = ct.reflect(kUp, b, a);
    for (int c = 0; c < 3; ++c)
      EXPECT_NEAR(ab.specular[c] / a.y, ba.specular[c] / b.y, 1e-4f * (1 + ab.specular[c] / a.y))
          << i;
  }
}

TEST(Attenuation, InverseQuadratic) {
  Attenuation a{1, 0.5f, 0.25f};
  EXPECT_FLOAT_EQ(a.factor(0), 1);
  EXPECT_FLOAT_EQ(a.factor(2), 1.0f / (1 + 1 + 1));
  EXPECT_FLOAT_EQ(a.factor(4), 1.0f / (1 + 2 + 4));
  EXPECT_FLOAT_EQ((Attenuation{0, 1, 0}).factor(5), 0.2f);  // the lecture's 1/d
}

TEST(Lights, PointLightDirectionAndAttenuation) {
  PointLight light{{0, 4, 0}, {2, 2, 2}, {1, 0, 1}};
  Vec3 p[2] = {{0, 0, 0}, {3, 4, 0}};
  IncidentBatch in;
  incident_lanes(light, VectorLanes::of(p, 2), 2, in);
  EXPECT_EQ(in.to_light[0], (Vec3{0, 1, 0}));
  expect_rgb(in.arriving(0), 2.0f / 17);
  EXPECT_EQ(in.to_light[1], (Vec3{-1, 0, 0}));
  expect_rgb(in.arriving(1), 2.0f / 10);
  // The scalar formula, which the lanes run.
  EXPECT_EQ(light.at(p[1]).to_light, (Vec3{-1, 0, 0}));
  EXPECT_FLOAT_EQ(light.at(p[1]).falloff, 1.0f / 10);
}

TEST(Lights, DirectionalLightIsTheSameEverywhere) {
  DirectionalLight light{{0, 1, 0}, {0.5f, 0.5f, 0.5f}};
  Vec3 p[2] = {{0, 0, 0}, {100, -40, 7}};
  IncidentBatch in;
  incident_lanes(light, VectorLanes::of(p, 2), 2, in);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(in.to_light[i], (Vec3{0, 1, 0}));
    expect_rgb(in.arriving(i), 0.5f);
  }
}

TEST(Lights, SpotCutoffAndExponent) {
  SpotLight spot;
  spot.position = {0, 1, 0};
  spot.axis = {0, -1, 0};
  spot.radiance = {1, 1, 1};
  spot.cos_cutoff = std::cos(radians(30));
  spot.exponent = 2;
  // On the axis: c = 1, spot = 1.
  EXPECT_FLOAT_EQ(spot.falloff(1), 1);
  // Just inside the cutoff: c^exponent; just outside: 0.
  float inside = std::cos(radians(29.9f)), outside = std::cos(radians(30.1f));
  EXPECT_FLOAT_EQ(spot.falloff(inside), inside * inside);
  EXPECT_EQ(spot.falloff(outside), 0);
  // Exactly at the cutoff the point is in the cone (c < cos(cutoff) is outside).
  EXPECT_FLOAT_EQ(spot.falloff(spot.cos_cutoff), spot.cos_cutoff * spot.cos_cutoff);
  spot.exponent = 0;
  EXPECT_FLOAT_EQ(spot.falloff(inside), 1);  // 0^0 = 1 style: a flat cone
  // Through at(), in lanes: a point 45 degrees off the axis is dark.
  Vec3 p[2] = {{0, 0, 0}, {1, 0, 0}};
  IncidentBatch in;
  incident_lanes(spot, VectorLanes::of(p, 2), 2, in);
  expect_rgb(in.arriving(0), 1);
  expect_rgb(in.arriving(1), 0);
}

namespace {

// The same float, NaN included (a NaN's payload aside).
bool same_float(float a, float b) {
  return (std::isnan(a) && std::isnan(b)) ||
         std::bit_cast<uint32_t>(a) == std::bit_cast<uint32_t>(b);
}

// Points around a light: random ones near and far, the light's own
// position (d = 0), and points at infinite or NaN distance.
std::vector<Vec3> points_around(Vec3 light) {
  std::mt19937 random(17);
  std::uniform_real_distribution<float> near(-3, 3), scale(-30, 30);
  std::vector<Vec3> points = {light, {INFINITY, 0, 0}, {NAN, 1, 2}, {3e19f, 0, 0}, {1e-30f, 0, 0}};
  for (int i = 0; i < 2000; ++i) {
    const float s = std::exp2(scale(random) / 10);
    points.push_back(light + Vec3{near(random), near(random), near(random)} * s);
  }
  return points;
}

}  // namespace

// The lighting loops take at<true>() where simple() holds: it must be at()
// to the bit, or images would depend on the lights' defaults.
TEST(Lights, SimpleFormsGiveTheGeneralFormsFloats) {
  for (float constant : {1.0f, 0.25f, 3.0f}) {
    PointLight point{{0.5f, 2, -1}, {1, 1, 1}, {constant, 0, 0}};
    ASSERT_TRUE(point.simple());
    SpotLight spot;
    spot.position = point.position;
    spot.axis = normalize(Vec3{0.2f, -1, 0.1f});
    spot.attenuation = point.attenuation;
    spot.cos_cutoff = std::cos(radians(40));
    ASSERT_TRUE(spot.simple());
    for (Vec3 p : points_around(point.position)) {
      const Incident a = point.at(p), b = point.at<true>(p);
      EXPECT_TRUE(same_float(a.falloff, b.falloff)) << p.x << " " << p.y << " " << p.z;
      const Incident c = spot.at(p), d = spot.at<true>(p);
      EXPECT_TRUE(same_float(c.falloff, d.falloff)) << p.x << " " << p.y << " " << p.z;
      EXPECT_TRUE(same_float(c.to_light.x, d.to_light.x));
    }
  }
  // Any attenuation, range, exponent or smooth edge takes the general form.
  EXPECT_FALSE((PointLight{{}, {1, 1, 1}, {1, 0.1f, 0}}.simple()));
  EXPECT_FALSE((PointLight{{}, {1, 1, 1}, {1, 0, 0.1f}}.simple()));
  EXPECT_FALSE((PointLight{{}, {1, 1, 1}, {1, 0, 0, 5}}.simple()));
  EXPECT_FALSE((PointLight{{}, {1, 1, 1}, {0, 0, 0}}.simple()));
  SpotLight spot;
  spot.cos_cutoff = 0.5f;
  EXPECT_TRUE(spot.simple());
  spot.exponent = 2;
  EXPECT_FALSE(spot.simple());
  spot.exponent = 0;
  spot.cos_inner_cutoff = 0.9f;
  EXPECT_FALSE(spot.simple());
}

TEST(Fog, LinearExpAndExp2) {
  Fog fog;
  fog.mode = FogMode::linear;
  fog.start = 10;
  fog.end = 20;
  EXPECT_FLOAT_EQ(fog_factor(fog, 5), 1);  // before d_min: 100% object
  EXPECT_FLOAT_EQ(fog_factor(fog, 10), 1);
  EXPECT_FLOAT_EQ(fog_factor(fog, 15), 0.5f);
  EXPECT_FLOAT_EQ(fog_factor(fog, 20), 0);  // d_max: 100% fog
  EXPECT_FLOAT_EQ(fog_factor(fog, 30), 0);
  fog.color = {1, 0, 0};
  Rgb mid = apply_fog(fog, {0, 0, 1}, 15);
  EXPECT_FLOAT_EQ(mid.x, 0.5f);
  EXPECT_FLOAT_EQ(mid.z, 0.5f);
  fog.mode = FogMode::exp;
  fog.density = 0.1f;
  EXPECT_FLOAT_EQ(fog_factor(fog, 10), std::exp(-1.0f));
  fog.mode = FogMode::exp2;
  EXPECT_FLOAT_EQ(fog_factor(fog, 20), std::exp(-4.0f));
  fog.mode = FogMode::none;
  EXPECT_EQ(apply_fog(fog, {0.3f, 0.3f, 0.3f}, 1000).x, 0.3f);
}

TEST(Illumination, AmbientOnceAndEveryLightSummed) {
  Material m;
  m.ka = {0.5f, 0.5f, 0.5f};
  m.brdf = Lambert{{0.8f, 0.8f, 0.8f}};
  std::vector<Light> lights = {{DirectionalLight{{0, 1, 0}, {1, 1, 1}}, std::nullopt},
                               {DirectionalLight{dir_at(60), {0.5f, 0.5f, 0.5f}}, std::nullopt},
                               {PointLight{{0, 2, 0}, {4, 4, 4}, {1, 0, 0}}, std::nullopt}};
  SurfaceBatch surface;
  surface.count = 1;
  surface.position.set(0, {0, 0, 0});
  surface.normal.set(0, kUp);
  surface.to_viewer.set(0, kUp);
  Rgb out;
  illuminate(lights, Rgb{0.2f, 0.2f, 0.2f}, m, surface, &out);
  // I = I_a k_a + 0.8 (1 * 1 + 0.5 * cos 60 + 4 * 1) - with three lights the
  // ambient term still counts once.
  expect_rgb(out, 0.2f * 0.5f + 0.8f * (1 + 0.25f + 4), 1e-5f);
}

TEST(Illumination, BatchDispatchMatchesOnePointAtATime) {
  Material m;
  m.ka = {0.1f, 0.2f, 0.3f};
  m.brdf = Phong{{0.5f, 0.4f, 0.3f}, {0.6f, 0.6f, 0.6f}, 20};
  SpotLight spot;
  spot.position = {0, 3, 1};
  spot.axis = normalize(Vec3{0, -1, -0.2f});
  spot.radiance = {2, 2, 2};
  spot.cos_cutoff = std::cos(radians(40));
  spot.exponent = 3;
  std::vector<Light> lights = {{spot, std::nullopt},
                               {PointLight{{2, 1, 2}, {1, 1, 1}, {1, 0.1f, 0}}, std::nullopt}};
  SurfaceBatch all;
  all.count = kBatchSize;
  for (int i = 0; i < kBatchSize; ++i) {
    all.position.set(i, {std::sin(i * 0.37f) * 2, 0, std::cos(i * 0.21f) * 2});
    all.normal.set(i, normalize(Vec3{std::sin(i * 0.1f) * 0.3f, 1, 0}));
    all.to_viewer.set(i, normalize(Vec3{0, 1, 1}));
  }
  Rgb batch[kBatchSize];
  illuminate(lights, Rgb{0.3f, 0.3f, 0.3f}, m, all, batch);
  for (int i = 0; i < kBatchSize; ++i) {
    SurfaceBatch one;
    one.count = 1;
    one.position.set(0, all.position[i]);
    one.normal.set(0, all.normal[i]);
    one.to_viewer.set(0, all.to_viewer[i]);
    Rgb single;
    illuminate(lights, Rgb{0.3f, 0.3f, 0.3f}, m, one, &single);
    EXPECT_EQ(single, batch[i]) << i;
  }
}

// The `factors` of the Phong-type models, which the renderer runs in lanes,
// give what reflect() gives for one point, over directions all around
// (lit, unlit, grazing, s + v = 0) and exponents including 0.
TEST(ReflectanceFactors, EqualReflectForEveryPhongTypeModel) {
  std::vector<Vec3> n, s, v;
  for (int i = 0; i < kBatchSize; ++i) {
    float a = float(i) * 0.7f, b = float(i) * 1.3f;
    n.push_back(normalize({std::sin(a) * 0.3f, 1, std::cos(b) * 0.3f}));
    s.push_back(normalize({std::cos(a), std::sin(b) * 1.5f, std::sin(a + b)}));
    v.push_back(i == 7 ? -s.back() : normalize({std::sin(b), std::cos(a) + 0.5f, std::cos(a + b)}));
  }
  auto check = [&](const auto& model) {
    const Reflectance tint = model.tints();
    int lit = 0;
    for (int i = 0; i < kBatchSize; ++i) {
      const std::size_t k = std::size_t(i);
      const ReflectanceFactors f = model.factors(n[k], s[k], v[k]);
      const float diffuse = f.diffuse, specular = f.specular;
      Reflectance r = model.reflect(n[k], s[k], v[k]);
      // The power the lighting loops choose for the exponent gives the same.
      if constexpr (requires { model.shininess; })
        fast::with_power(model.shininess, [&](auto power) {
          const ReflectanceFactors chosen = model.factors(n[k], s[k], v[k], power);
          EXPECT_EQ(chosen.diffuse, diffuse) << i;
          EXPECT_NEAR(chosen.specular, specular, 1e-5f * std::max(1.0f, specular)) << i;
        });
      EXPECT_NEAR((tint.diffuse * diffuse).x, r.diffuse.x, 1e-6f) << i;
      EXPECT_NEAR((tint.specular * specular).y, r.specular.y, 1e-5f * std::max(1.0f, r.specular.y))
          << i;
      lit += diffuse > 0;
    }
    EXPECT_GT(lit, 10);
    EXPECT_LT(lit, kBatchSize);
  };
  for (float p : {0.0f, 1.0f, 8.0f, 40.0f, 500.0f}) {
    check(Phong{{0.5f, 0.5f, 0.5f}, {1, 1, 1}, p});
    check(BlinnPhong{{0.5f, 0.5f, 0.5f}, {1, 1, 1}, p});
  }
  check(Lambert{{0.5f, 0.5f, 0.5f}});
}
