// Emission (spec, "Additions: transparency, emission, environment light"):
// a material's `emission` times its `emission_map` is added to I after the
// lights and before fog, in every shading model.
#include <gtest/gtest.h>
#include <stb_image_write.h>

#include <cstdlib>
#include <set>

#include "illum/image.h"
#include "shade/illumination.h"
#include "test_support.h"

using namespace illum;
namespace fs = std::filesystem;

namespace {

const char* kShadings[] = {"flat", "gouraud", "phong"};

// A curved and a flat surface, in the two families of models (the Phong
// family factored in lanes, Cook-Torrance point by point), seen against a
// blue background; MATERIAL is each one's material body.
std::string two_objects(const std::string& top, const std::string& material, const char* shading) {
  return R"({"image": {"width": 160, "height": 120, "background": [0, 0, 1]},
    "camera": {"position": [0, 1, 6], "target": [0, 0, 0], "fov_y": 45, "near": 1, "far": 30},
    "shading": ")" +
         std::string(shading) + R"(", )" + top + R"(,
    "materials": {"a": {"model": "blinn-phong", )" +
         material + R"(}, "b": {"model": "cook-torrance", "roughness": 0.3, )" + material +
         R"(}},
    "objects": [
      {"primitive": "sphere", "radius": 1, "material": "a", "transform": {"translate": [-1.2, 0, 0]}},
      {"primitive": "cube", "size": 1.5, "material": "b", "transform": {"translate": [1.3, 0, -1], "rotate": [20, 30, 0]}}]})";
}

Image8 render_json(const std::string& json, const fs::path& dir = ".") {
  return encode(test::render(parse_scene(json, "emission.json", dir)), Encoding::srgb);
}

// The largest difference of any channel of any pixel.
int max_difference(const Image8& a, const Image8& b) {
  int worst = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i)
    worst = std::max(worst, std::abs(int(a.rgb[i]) - int(b.rgb[i])));
  return worst;
}

bool is_background(const uint8_t* p) {
  return p[0] == 0 && p[1] == 0 && p[2] == 255;
}

}  // namespace

TEST(Emission, AnEmissionOnlySurfaceRendersExactlyItsEmission) {
  // No lights, no ambient: I is the emission alone at every covered pixel,
  // whatever the normal, the model or where the equation is evaluated.
  const Rgb e{0.25f, 0.5f, 0.75f};
  const uint8_t expected[3] = {quantize(srgb_from_linear(e.x)), quantize(srgb_from_linear(e.y)),
                               quantize(srgb_from_linear(e.z))};
  for (const char* shading : kShadings) {
    Image8 img = render_json(two_objects(R"("ambient": [0, 0, 0], "lights": [])",
                                         R"("emission": [0.25, 0.5, 0.75])", shading));
    int covered = 0, other = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) {
        const uint8_t* p = img.at(x, y);
        if (is_background(p)) continue;
        ++covered;
        other += p[0] != expected[0] || p[1] != expected[1] || p[2] != expected[2];
      }
    EXPECT_GT(covered, 3000) << shading;
    EXPECT_EQ(other, 0) << shading << ": " << other << " of " << covered << " pixels differ";
    write_png(test::output_dir() / ("emission_only_" + std::string(shading) + ".png"), img);
  }
}

TEST(Emission, AddsToTheLitColour) {
  // With a light, the emission adds to what it lights: every covered pixel
  // is brighter than without, by at least the emission where nothing clips.
  for (const char* shading : kShadings) {
    const std::string top =
        R"("ambient": [0.1, 0.1, 0.1], "lights": [{"type": "directional", "direction": [-1, -1, -1], "intensity": 0.5}])";
    Image8 lit = render_json(two_objects(top, R"("kd": [0.3, 0.3, 0.3])", shading));
    Image8 glowing =
        render_json(two_objects(top, R"("kd": [0.3, 0.3, 0.3], "emission": [0.2, 0, 0])", shading));
    int covered = 0, redder = 0;
    for (int y = 0; y < lit.height; ++y)
      for (int x = 0; x < lit.width; ++x) {
        if (is_background(lit.at(x, y))) continue;
        ++covered;
        redder += glowing.at(x, y)[0] > lit.at(x, y)[0] && glowing.at(x, y)[1] == lit.at(x, y)[1];
      }
    EXPECT_GT(covered, 3000) << shading;
    EXPECT_EQ(redder, covered) << shading;
  }
}

TEST(Emission, IsFoggedLikeLitColour) {
  // Emission e with no light against a surface lit to e by the ambient
  // term alone (I_a = 1, k_a = e): under the same fog, the same image. Were
  // emission added after fog, the far pixels would keep their full colour.
  const std::string fog =
      R"("fog": {"mode": "linear", "color": [0.9, 0.9, 0.9], "start": 4, "end": 9})";
  const Rgb e{0.25f, 0.5f, 0.75f};
  const uint8_t unfogged[3] = {quantize(srgb_from_linear(e.x)), quantize(srgb_from_linear(e.y)),
                               quantize(srgb_from_linear(e.z))};
  for (const char* shading : kShadings) {
    Image8 emitted = render_json(two_objects(R"("ambient": [0, 0, 0], "lights": [], )" + fog,
                                             R"("emission": [0.25, 0.5, 0.75])", shading));
    Image8 lit = render_json(two_objects(R"("ambient": [1, 1, 1], "lights": [], )" + fog,
                                         R"("ka": [0.25, 0.5, 0.75])", shading));
    // Gouraud interpolates the lit colour (weights summing to 1 within a
    // rounding): one level at most.
    EXPECT_LE(max_difference(emitted, lit), 1) << shading;
    int covered = 0, fogged = 0;
    for (int y = 0; y < emitted.height; ++y)
      for (int x = 0; x < emitted.width; ++x) {
        const uint8_t* p = emitted.at(x, y);
        if (is_background(p)) continue;
        ++covered;
        fogged += p[0] > unfogged[0] + 10;
      }
    EXPECT_GT(covered, 3000) << shading;
    EXPECT_GT(fogged, covered * 9 / 10) << shading;
    write_png(test::output_dir() / ("emission_fogged_" + std::string(shading) + ".png"), emitted);
  }
}

TEST(Emission, TheEmissionMapMultipliesTheEmission) {
  // A 4 x 4 map of distinct colours: emission e times the map against a
  // surface whose ambient term alone lights it to e times the same image as
  // its colour map (the texel multiplies k_a): the same lookups, the same
  // products.
  fs::path dir = test::output_dir() / "emission";
  fs::create_directories(dir);
  const int n = 4;
  std::vector<unsigned char> texels;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i)
      for (unsigned char c : {(unsigned char)(60 * i + 20), (unsigned char)(60 * j + 20),
                              (unsigned char)((i + j) % 2 ? 230 : 40)})
        texels.push_back(c);
  ASSERT_TRUE(stbi_write_png((dir / "glow.png").c_str(), n, n, 3, texels.data(), n * 3));
  for (const char* shading : kShadings) {
    Image8 emitted = render_json(
        two_objects(
            R"("ambient": [0, 0, 0], "lights": [])",
            R"("emission": [1, 0.5, 1], "emission_map": "glow.png", "texture_filter": "nearest")",
            shading),
        dir);
    Image8 lit = render_json(
        two_objects(R"("ambient": [1, 1, 1], "lights": [])",
                    R"("ka": [1, 0.5, 1], "texture": "glow.png", "texture_filter": "nearest")",
                    shading),
        dir);
    EXPECT_LE(max_difference(emitted, lit), 1) << shading;
    // The map shows: many colours, and none brighter in green than half of
    // the map's brightest green.
    std::set<std::array<uint8_t, 3>> colours;
    for (int y = 0; y < emitted.height; ++y)
      for (int x = 0; x < emitted.width; ++x) {
        const uint8_t* p = emitted.at(x, y);
        if (is_background(p)) continue;
        colours.insert({p[0], p[1], p[2]});
        EXPECT_LE(p[1], quantize(srgb_from_linear(0.5f))) << shading << " at " << x << ", " << y;
      }
    EXPECT_GE(colours.size(), 8u) << shading;
    write_png(dir / ("emission_map_" + std::string(shading) + ".png"), emitted);
  }
}
