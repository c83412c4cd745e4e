// The gallery's plates show what the lecture says: each test renders a
// plate's panels small and measures the effect the plate is about.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "gallery/plates.h"
#include "illum/render.h"

namespace illum::gallery {
namespace {

constexpr int kW = 120, kH = 90;

const Plate& plate(const std::vector<Plate>& plates, const std::string& file) {
  for (const Plate& p : plates)
    if (p.file == file) return p;
  throw std::runtime_error("no plate " + file);
}

std::vector<Image8> render_panels(const Plate& p) {
  Renderer renderer(2);
  std::vector<Image8> out;
  for (const Panel& panel : p.panels) out.push_back(panel.draw(renderer, kW, kH));
  return out;
}

int luma(const uint8_t* p) {
  return (p[0] * 3 + p[1] * 6 + p[2]) / 10;
}

int max_luma(const Image8& image) {
  int m = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) m = std::max(m, luma(image.at(x, y)));
  return m;
}

int count_above(const Image8& image, int threshold) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += luma(image.at(x, y)) > threshold;
  return n;
}

TEST(Gallery, FourteenPlatesEachTitledAndExplained) {
  std::vector<Plate> plates = lecture_plates();
  ASSERT_EQ(plates.size(), 14u);
  std::set<std::string> files;
  for (const Plate& p : plates) {
    EXPECT_TRUE(files.insert(p.file).second) << p.file;
    EXPECT_FALSE(p.title.empty());
    EXPECT_GT(p.explanation.size(), 40u) << p.file;
    EXPECT_FALSE(p.panels.empty()) << p.file;
    for (const Panel& panel : p.panels) EXPECT_FALSE(panel.label.empty()) << p.file;
  }
}

TEST(Gallery, WithoutAmbientTheFarSideIsBlack) {
  std::vector<Image8> panels = render_panels(plate(lecture_plates(), "02_ambient"));
  auto black = [](const Image8& image) {
    int n = 0;
    for (std::size_t i = 0; i < image.rgb.size(); i += 3)
      n += image.rgb[i] == 0 && image.rgb[i + 1] == 0 && image.rgb[i + 2] == 0;
    return n;
  };
  EXPECT_GT(black(panels[0]), 300);  // the unlit part of the sphere
  EXPECT_EQ(black(panels[1]), 0);
}

TEST(Gallery, GouraudLosesAHighlightInsideAPolygonAndSpreadsOneAtAVertex) {
  std::vector<Image8> p = render_panels(plate(lecture_plates(), "09_gouraud_highlights"));
  EXPECT_GT(max_luma(p[0]), 240);  // Phong: the highlight inside a square
  EXPECT_LT(max_luma(p[1]), 160);  // Gouraud: gone
  // At the vertex, Gouraud's highlight covers far more of the floor.
  EXPECT_GT(count_above(p[3], 200), 3 * count_above(p[2], 200));
}

TEST(Gallery, ATVertexMakesAGouraudSeam) {
  std::vector<Image8> p = render_panels(plate(lecture_plates(), "10_t_vertices"));
  // The largest jump between neighbouring pixels inside the panel (away
  // from its outline): the seam at the T-vertex, or none.
  auto largest_step = [](const Image8& image) {
    int worst = 0;
    for (int y = kH / 3; y < 2 * kH / 3; ++y)
      for (int x = kW / 6; x < 5 * kW / 6; ++x)
        worst = std::max(worst, std::abs(luma(image.at(x + 1, y)) - luma(image.at(x, y))));
    return worst;
  };
  EXPECT_GT(largest_step(p[0]), 20);
  EXPECT_LT(largest_step(p[1]), 15);
  EXPECT_LT(largest_step(p[2]), 15);
}

TEST(Gallery, ParallelVertexNormalsHideTheRidges) {
  std::vector<Image8> p = render_panels(plate(lecture_plates(), "11_parallel_normals"));
  // The spread of brightness over the middle of the strip.
  auto spread = [](const Image8& image) {
    int lo = 255, hi = 0;
    for (int y = kH / 2 - 5; y < kH / 2 + 5; ++y)
      for (int x = kW / 4; x < 3 * kW / 4; ++x) {
        int l = luma(image.at(x, y));
        lo = std::min(lo, l), hi = std::max(hi, l);
      }
    return hi - lo;
  };
  EXPECT_GT(spread(p[0]), 60);  // flat shading shows the ridges
  EXPECT_LT(spread(p[1]), 12);  // Gouraud: averaged normals all point up
  EXPECT_LT(spread(p[2]), 12);  // Phong likewise
}

TEST(Gallery, LargerKsIsShinierAndLargerPMoreFocused) {
  std::vector<Image8> p = render_panels(plate(lecture_plates(), "05_ks_p"));
  // Rows k_s 0.1, 0.3, 0.6, 1; columns p 3, 12, 50, 250.
  for (int column = 0; column < 4; ++column)
    for (int row = 1; row < 4; ++row)
      EXPECT_GE(max_luma(p[std::size_t(row * 4 + column)]),
                max_luma(p[std::size_t((row - 1) * 4 + column)]))
          << row << ", " << column;
  for (int column = 1; column < 4; ++column)
    EXPECT_LT(count_above(p[std::size_t(12 + column)], 200),
              count_above(p[std::size_t(12 + column - 1)], 200))
        << column;
}

TEST(Gallery, PhongKeepsItsPeakWhileCookTorrancesRises) {
  std::vector<Image8> p = render_panels(plate(lecture_plates(), "14_cook_torrance"));
  // Phong's peak stays (k_s fixed); its bright area shrinks with p.
  for (int i = 1; i < 4; ++i) {
    EXPECT_NEAR(max_luma(p[std::size_t(i)]), max_luma(p[0]), 12) << i;
    EXPECT_LT(count_above(p[std::size_t(i)], 150), count_above(p[std::size_t(i - 1)], 150)) << i;
  }
  // Cook-Torrance at roughness 0.1 is brighter at its peak than Phong at
  // any p.
  EXPECT_GT(max_luma(p[7]), max_luma(p[0]) + 20);
}

TEST(Gallery, TheShadowPlateShowsTheDepthMapAndTheShadow) {
  std::vector<Image8> p = render_panels(plate(lecture_plates(), "12_shadow_buffer"));
  std::set<int> greys;
  for (std::size_t i = 0; i < p[0].rgb.size(); i += 3) greys.insert(p[0].rgb[i]);
  EXPECT_GT(greys.size(), 20u);  // a depth ramp, not a blank
  auto mean = [](const Image8& image) {
    double s = 0;
    for (uint8_t v : image.rgb) s += v;
    return s / double(image.rgb.size());
  };
  EXPECT_LT(mean(p[1]), mean(p[2]) - 2);  // the shadow darkens the floor
}

TEST(Gallery, TheAdditionsFollowTheLecturesPlates) {
  std::vector<Plate> all = gallery_plates();
  ASSERT_EQ(all.size(), lecture_plates().size() + 6);
  std::set<std::string> files;
  for (const Plate& p : all) {
    EXPECT_TRUE(files.insert(p.file).second) << p.file;
    EXPECT_GT(p.explanation.size(), 40u) << p.file;
  }
  for (const char* f :
       {"15_alpha_mask", "16_alpha_blend", "17_emission", "18_environment_cook_torrance",
        "19_environment_blinn_phong", "20_equation_terms"})
    EXPECT_TRUE(files.count(f)) << f;
}

// The mean of each channel over the image.
Rgb mean_colour(const Image8& image) {
  double s[3] = {};
  for (std::size_t i = 0; i < image.rgb.size(); ++i) s[i % 3] += image.rgb[i];
  const double n = double(image.rgb.size() / 3);
  return {float(s[0] / n), float(s[1] / n), float(s[2] / n)};
}

int count_if(const Image8& image, const std::function<bool(const uint8_t*)>& pred) {
  int n = 0;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x) n += pred(image.at(x, y));
  return n;
}

TEST(Gallery, TheCutOutLeafCastsLessShadowThanItsSquare) {
  std::vector<Image8> p = render_panels(plate(gallery_plates(), "15_alpha_mask"));
  // The light floor shows where the square's corners and its shadow's were.
  auto lit_floor = [](const uint8_t* c) {
    return luma(c) > 150 && std::abs(int(c[0]) - int(c[2])) < 30;
  };
  auto shadowed_floor = [](const uint8_t* c) {
    return luma(c) > 60 && luma(c) < 120 && std::abs(int(c[0]) - int(c[2])) < 20;
  };
  EXPECT_GT(count_if(p[0], lit_floor), count_if(p[1], lit_floor) + 300);
  EXPECT_GT(count_if(p[0], shadowed_floor), 100);  // the leaf's shadow is there
  // The leaf is green in both, the whole square in the opaque one.
  auto green = [](const uint8_t* c) { return c[1] > c[0] + 20 && c[1] > c[2] + 20; };
  EXPECT_GT(count_if(p[0], green), 300);
  EXPECT_GT(count_if(p[1], green), count_if(p[0], green) + 200);
}

TEST(Gallery, TheGlassPanesAreOrderIndependentAndCastNoShadow) {
  std::vector<Image8> p = render_panels(plate(gallery_plates(), "16_alpha_blend"));
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].rgb, p[1].rgb);  // drawn in reverse order: the same picture
  EXPECT_NE(p[0].rgb, p[2].rgb);
  // The opaque panes shadow the floor; the blended ones leave only the
  // sphere's and the cube's shadows.
  // (The floor fills the image's lower half, which the background does not reach.)
  auto shadowed_floor = [](const Image8& image) {
    int n = 0;
    for (int y = image.height / 2; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x) {
        const uint8_t* c = image.at(x, y);
        n += luma(c) < 150 && std::abs(int(c[0]) - int(c[2])) < 12;
      }
    return n;
  };
  EXPECT_GT(shadowed_floor(p[2]), shadowed_floor(p[0]) + 100);
  // The red sphere is seen through the blue glass (pink: red above green,
  // blue not below it, unlike the amber pane), and hidden behind the opaque panes.
  auto pink = [](const uint8_t* c) { return c[0] > c[1] + 40 && c[2] + 15 > c[1]; };
  EXPECT_GT(count_if(p[0], pink), count_if(p[2], pink) + 50);
}

TEST(Gallery, TheGlowingRingIsBrighterThanAnythingLit) {
  std::vector<Image8> p = render_panels(plate(gallery_plates(), "17_emission"));
  // Orange (1, 0.55, 0.15) and more in sRGB; the dim light gives no more than grey.
  auto glowing = [](const uint8_t* c) { return c[0] > 240 && c[1] > 170 && c[2] < 140; };
  EXPECT_GT(count_if(p[0], glowing), 200);
  // The emission map's checks: bright cyan squares on the ball.
  auto cyan = [](const uint8_t* c) { return c[2] > 200 && c[1] > 150 && c[0] < 160; };
  EXPECT_GT(count_if(p[1], cyan), 100);
  EXPECT_EQ(count_if(p[0], cyan), 0);
  EXPECT_GT(mean_colour(p[1]).z, mean_colour(p[0]).z);
}

}  // namespace
namespace {

// The spread of luma over the middle of a panel (inside its sphere): a
// sharp reflection of the map's checks and sun spreads it, a blurred one
// does not.
double centre_spread(const Image8& image) {
  double sum = 0, sum2 = 0;
  int n = 0;
  for (int y = image.height * 3 / 8; y < image.height * 5 / 8; ++y)
    for (int x = image.width * 3 / 8; x < image.width * 5 / 8; ++x) {
      const double l = luma(image.at(x, y));
      sum += l;
      sum2 += l * l;
      ++n;
    }
  const double mean = sum / n;
  return std::sqrt(std::max(sum2 / n - mean * mean, 0.0));
}

}  // namespace

TEST(Gallery, EnvironmentReflectionsBlurWithRoughnessAndSharpenWithTheExponent) {
  // 18: metals (top row) and dielectrics by roughness 0.05, 0.25, 0.5, 0.85.
  std::vector<Image8> ct = render_panels(plate(gallery_plates(), "18_environment_cook_torrance"));
  ASSERT_EQ(ct.size(), 8u);
  for (int i = 0; i < 3; ++i)
    EXPECT_GT(centre_spread(ct[std::size_t(i)]), centre_spread(ct[std::size_t(i) + 1]))
        << "metal, panel " << i;
  EXPECT_GT(centre_spread(ct[0]), 4 * centre_spread(ct[3]));
  // A metal reflects more of the checks than the dielectric of its roughness.
  EXPECT_GT(centre_spread(ct[0]), 2 * centre_spread(ct[4]));
  // 19: Blinn-Phong (top) and Phong by p 5, 30, 200, 1000.
  std::vector<Image8> pf = render_panels(plate(gallery_plates(), "19_environment_blinn_phong"));
  ASSERT_EQ(pf.size(), 8u);
  for (std::size_t row : {0u, 4u}) {
    for (std::size_t i = row; i < row + 3; ++i)
      EXPECT_LT(centre_spread(pf[i]), centre_spread(pf[i + 1])) << "panel " << i;
    EXPECT_GT(centre_spread(pf[row + 3]), 2 * centre_spread(pf[row]));
  }
  // Phong's lobe of the same exponent is the narrower.
  EXPECT_GT(centre_spread(pf[5]), centre_spread(pf[1]));
}

TEST(Gallery, TheEquationsTermsAddUpToTheImage) {
  std::vector<Image8> p = render_panels(plate(gallery_plates(), "20_equation_terms"));
  ASSERT_EQ(p.size(), 8u);
  for (int row = 0; row < 2; ++row) {
    const Image8 *ambient = &p[std::size_t(4 * row)], *diffuse = ambient + 1,
                 *specular = ambient + 2, *sum = ambient + 3;
    // Decoded to linear, the terms add up to the image up to each one's
    // 8-bit rounding, where the sum is not clamped.
    double worst = 0;
    int compared = 0;
    for (std::size_t i = 0; i < sum->rgb.size(); ++i) {
      auto lin = [&](const Image8* im) { return linear_from_srgb(im->rgb[i] / 255.0f); };
      const double terms = lin(ambient) + lin(diffuse) + lin(specular);
      if (terms > 0.95) continue;
      worst = std::max(worst, std::abs(terms - lin(sum)));
      ++compared;
    }
    EXPECT_GT(compared, int(sum->rgb.size()) / 4);
    EXPECT_LT(worst, 0.012) << "row " << row;
    // Each term is there: the highlight is specular only, the lit side diffuse.
    EXPECT_GT(max_luma(*specular), 100) << row;
    EXPECT_GT(max_luma(*diffuse), 100) << row;
    EXPECT_GT(max_luma(*ambient), 40) << row;
    EXPECT_LT(max_luma(*ambient), 120) << row;  // I_a k_a: uniform and dim
  }
  // Gouraud's highlight on the coarse sphere is spread out: fewer bright
  // specular pixels than Phong's peak makes.
  EXPECT_NE(p[2].rgb, p[6].rgb);
}

}  // namespace illum::gallery
