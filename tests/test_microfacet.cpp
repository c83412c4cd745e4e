// Cook-Torrance's energy and highlight against Phong's (issue: "Phong's
// artefacts: energy not preserved, maximum always in the specular
// direction"): white-furnace integrals, the normalization of both
// distributions, the Beckmann option against its published formulas.
#include <gtest/gtest.h>

#include <cmath>

#include "illum/brdf.h"

using namespace illum;

namespace {

const Vec3 kUp{0, 1, 0};

Vec3 dir_at(double degrees_from_up, double azimuth_degrees = 0) {
  double t = degrees_from_up * M_PI / 180, p = azimuth_degrees * M_PI / 180;
  return {float(std::sin(t) * std::cos(p)), float(std::cos(t)), float(std::sin(t) * std::sin(p))};
}

// A perfect reflector's Cook-Torrance: F = F0 = 1 (white metal), no diffuse.
CookTorrance white_metal(double roughness, Microfacet d = Microfacet::ggx) {
  MaterialCoefficients c;
  c.base_color = {1, 1, 1};
  c.metallic = 1;
  c.roughness = float(roughness);
  c.distribution = d;
  return CookTorrance::from(c);
}

// Directional albedo E(v) = integral over the hemisphere of f_r(s, v) (n.s)
// ds. The model returns the bracket pi f_r (n.s), so E = (1/pi) of its
// integral. Integrated by importance sampling the half vector with the
// distribution's pdf D(h)(n.h), worked out here from Walter et al. 2007
// (eqs. 35-36 for GGX, 28-29 for Beckmann), on a deterministic stratified
// grid: the estimate is of the implementation's reflect(), whatever its D.
template <class Brdf>
double albedo(const Brdf& brdf, Vec3 v, double alpha, Microfacet d, int n = 768) {
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      double xi = (i + 0.5) / n, phi = 2 * M_PI * (j + 0.5) / n;
      double tan2 =
          d == Microfacet::ggx ? alpha * alpha * xi / (1 - xi) : -alpha * alpha * std::log(1 - xi);
      double cos_h = 1 / std::sqrt(1 + tan2), sin_h = std::sqrt(1 - cos_h * cos_h);
      Vec3 h{float(sin_h * std::cos(phi)), float(cos_h), float(sin_h * std::sin(phi))};
      double v_dot_h = dot(v, h);
      if (v_dot_h <= 0) continue;
      Vec3 s = h * float(2 * v_dot_h) - v;
      if (s.y <= 0) continue;
      double c2 = cos_h * cos_h;
      double pdf_h =
          d == Microfacet::ggx
              ? alpha * alpha / (M_PI * std::pow(c2 * (alpha * alpha - 1) + 1, 2)) * cos_h
              : std::exp(-tan2 / (alpha * alpha)) / (M_PI * alpha * alpha * c2 * c2) * cos_h;
      double pdf_s = pdf_h / (4 * v_dot_h);
      Reflectance r = brdf.reflect(kUp, s, v);
      sum += (r.specular.x + r.diffuse.x) / M_PI / pdf_s;
    }
  return sum / (double(n) * n);
}

TEST(CookTorrance, WhiteFurnaceAlbedoNeverExceedsOne) {
  // Single-scattering microfacet models lose energy (Kulla & Conty 2017),
  // never gain it: E <= 1 for every roughness and incidence. At low
  // roughness the loss vanishes: E -> 1 at normal incidence.
  for (Microfacet d : {Microfacet::ggx, Microfacet::beckmann})
    for (double roughness : {0.05, 0.1, 0.25, 0.5, 0.75, 1.0})
      for (double theta : {0.0, 30.0, 60.0, 75.0, 85.0}) {
        CookTorrance ct = white_metal(roughness, d);
        double e = albedo(ct, dir_at(theta), ct.alpha, d);
        EXPECT_LE(e, 1.005) << "roughness " << roughness << " at " << theta;
        EXPECT_GT(e, 0.3) << "roughness " << roughness << " at " << theta;
        if (roughness <= 0.1 && theta <= 30) {
          EXPECT_NEAR(e, 1, 0.01) << "roughness " << roughness << " at " << theta;
        }
      }
}

TEST(CookTorrance, WhiteFurnaceMatchesTheClosedFormAtRoughnessOne) {
  // GGX at alpha = 1 is uniform, D = 1/pi; seen from the normal, Lambda(v) = 0
  // and G2 = 2 cos / (1 + cos), so f_r = 1 / (2 pi (1 + cos)) and
  // E = integral of cos / (1 + cos) dcos over [0, 1] = 1 - ln 2.
  CookTorrance ct = white_metal(1);
  EXPECT_NEAR(albedo(ct, kUp, ct.alpha, Microfacet::ggx), 1 - std::log(2.0), 0.003);
}

TEST(CookTorrance, DistributionsAreNormalized) {
  // Walter et al. 2007, eq. 4: the microfacets' projected area is the
  // surface's, integral of D(m) (n.m) dm = 1, here by the midpoint rule in theta.
  for (double alpha : {0.0025, 0.01, 0.1, 0.5, 1.0})
    for (Microfacet d : {Microfacet::ggx, Microfacet::beckmann}) {
      const int n = 200000;
      double sum = 0, dt = (M_PI / 2) / n;
      for (int i = 0; i < n; ++i) {
        double t = (i + 0.5) * dt, c = std::cos(t);
        double dm = d == Microfacet::ggx
                        ? microfacet::distribution_ggx(float(c), float(alpha))
                        : microfacet::distribution_beckmann(float(c), float(alpha));
        sum += dm * c * std::sin(t) * dt * 2 * M_PI;
      }
      EXPECT_NEAR(sum, 1, 0.01) << "alpha " << alpha;
    }
}

TEST(CookTorrance, BeckmannMatchesItsPublishedFormulas) {
  // Walter et al. 2007: D (eq. 25) and Smith's Lambda (from eq. 27),
  // (erf(a) - 1) / 2 + exp(-a^2) / (2 a sqrt(pi)) with a = 1 / (alpha tan).
  double alpha = 0.4;
  for (double theta : {5.0, 20.0, 40.0, 60.0, 80.0}) {
    double c = std::cos(theta * M_PI / 180), t2 = (1 - c * c) / (c * c);
    double d = std::exp(-t2 / (alpha * alpha)) / (M_PI * alpha * alpha * std::pow(c, 4));
    EXPECT_NEAR(microfacet::distribution_beckmann(float(c), float(alpha)), d, 1e-5 * d + 1e-30);
    double a = 1 / (alpha * std::sqrt(t2));
    double exact = (std::erf(a) - 1) / 2 + std::exp(-a * a) / (2 * a * std::sqrt(M_PI));
    EXPECT_NEAR(microfacet::lambda_beckmann(float(c), float(alpha)), exact, 1e-4 * exact + 1e-6)
        << theta;
  }
}

TEST(CookTorrance, BeckmannIsReciprocal) {
  CookTorrance ct = white_metal(0.4, Microfacet::beckmann);
  for (int i = 0; i < 40; ++i) {
    Vec3 a = dir_at(5 + (i * 37) % 80, i * 53), b = dir_at(5 + (i * 23) % 80, i * 101 + 7);
    Reflectance ab = ct.reflect(kUp, a, b), ba = ct.reflect(kUp, b, a);
    EXPECT_NEAR(ab.specular.x / a.y, ba.specular.x / b.y, 1e-4 * (1 + ab.specular.x / a.y)) << i;
  }
}

// The specular lobe in the plane of incidence for light at `incidence`
// degrees: returns the peak of f_r (n.s) over outgoing angles, and its angle.
template <class Brdf>
std::pair<double, double> lobe_peak(const Brdf& brdf, double incidence) {
  Vec3 s = dir_at(incidence, 180);
  double best = -1, best_angle = 0;
  for (int k = 0; k <= 8900; ++k) {
    double out = k * 0.01;
    double value = brdf.reflect(kUp, s, dir_at(out)).specular.x;
    if (value > best) best = value, best_angle = out;
  }
  return {best, best_angle};
}

TEST(CookTorranceVersusPhong, NarrowerHighlightsRiseWhileTheEnergyStaysBounded) {
  // Cook-Torrance: as roughness falls the peak rises (about as 1 / alpha^2)
  // and the albedo stays within [0.9, 1] at normal incidence.
  double last_peak = 0;
  for (double roughness : {0.5, 0.3, 0.2, 0.1}) {
    CookTorrance ct = white_metal(roughness);
    double peak = lobe_peak(ct, 0).first;
    double e = albedo(ct, kUp, ct.alpha, Microfacet::ggx);
    EXPECT_GT(peak, 2 * last_peak) << roughness;
    EXPECT_LE(e, 1.005) << roughness;
    EXPECT_GT(e, 0.9) << roughness;
    last_peak = peak;
  }
  // Phong with a fixed k_s = 1: the peak stays k_s whatever p, and the
  // reflected energy falls as p grows: not preserved.
  double last_albedo = 2;
  for (float p : {10.0f, 50.0f, 200.0f, 1000.0f}) {
    Phong phong{{0, 0, 0}, {1, 1, 1}, p};
    EXPECT_NEAR(lobe_peak(phong, 0).first, 1, 1e-3) << p;
    // The bracket's specular term k_s (r.v)^p carries no (n.s), so with
    // v = n (r.v = n.s) E = (1/pi) integral of (n.s)^p ds = 2 / (p + 1).
    double e = 0;
    const int n = 20000;
    for (int i = 0; i < n; ++i) {
      double t = (i + 0.5) * (M_PI / 2) / n;
      e += phong.reflect(kUp, dir_at(t * 180 / M_PI), kUp).specular.x * std::sin(t) * (M_PI / 2) /
           n * 2 * M_PI / M_PI;
    }
    EXPECT_NEAR(e, 2 / (p + 1.0), 0.01 * 2 / (p + 1.0)) << p;
    EXPECT_LT(e, last_albedo) << p;
    last_albedo = e;
  }
  EXPECT_LT(last_albedo, 0.01);
}

TEST(CookTorranceVersusPhong, OnlyCookTorranceHasAnOffSpecularPeak) {
  // Lecture: Phong's maximum is always in the specular direction. At 70
  // degrees incidence, Phong's lobe peaks at the mirror angle (70); the
  // microfacet lobe, shadowed and Fresnel-weighted, peaks beyond it.
  Phong phong{{0, 0, 0}, {1, 1, 1}, 20};
  EXPECT_NEAR(lobe_peak(phong, 70).second, 70, 0.02);
  CookTorrance ct = white_metal(0.6);
  EXPECT_GT(lobe_peak(ct, 70).second, 72);
}

}  // namespace
