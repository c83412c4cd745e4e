// The Khronos glTF 2.0 sample models (../shared/realworld/gltf-sample-models,
// beside the repository), loaded and rendered as `illum render MODEL` does:
// each test checks something the model's screenshot shows. The renders are
// written to the test output folder, to be looked at beside the screenshots.
#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "illum/error.h"
#include "illum/image.h"
#include "illum/scene_loader.h"
#include "scene/gltf_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = ILLUM_REALWORLD_MODELS;

#define REQUIRE_MODELS() ILLUM_REQUIRE_FOLDER(kModels)

std::string load_error(const fs::path& path) {
  try {
    load_scene_or_model(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

// Seen head-on, down -z (azimuth and elevation 0): for the checks that
// measure a model's extent or its left and right halves as its screenshot
// shows them, not as the framed view's perspective skews them.
const ModelView kHeadOn{Framing{0, 0}, false, std::nullopt};

// The model rendered as `illum render MODEL` would (framed from 30 degrees
// azimuth and 20 up, unless `view` says otherwise), at a small size,
// written out as NAME.png to be looked at.
// Its materials go to `materials` when given.
LinearImage render_model(const fs::path& path, const std::string& name, int width = 320,
                         int height = 240, const ModelView& view = {},
                         std::vector<Material>* materials = nullptr) {
  Scene scene = load_scene_or_model(path, {}, view);
  if (materials) *materials = scene.materials;
  RenderOptions options;
  options.width = width;
  options.height = height;
  LinearImage image = test::render(scene, 2, options);
  fs::create_directories(test::output_dir() / "realworld");
  write_png(test::output_dir() / "realworld" / (name + ".png"), encode(image, Encoding::srgb));
  return image;
}

float luminance(Rgb c) {
  return 0.2126f * c.x + 0.7152f * c.y + 0.0722f * c.z;
}

// The box of the pixels brighter than the background (black).
struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
PixelBox lit_box(const LinearImage& image) {
  PixelBox b;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      if (luminance(image.at(x, y)) > 1e-3f) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
      }
  return b;
}

TEST(RealWorld, IncompleteModelsNameTheFileTheyLack) {
  REQUIRE_MODELS();
  fs::path lantern = kModels / "Lantern/glTF/Lantern.gltf";
  EXPECT_EQ(load_error(lantern),
            lantern.string() + ": materials[0].baseColorTexture: image 0's file " +
                (lantern.parent_path() / "Lantern_baseColor.png").string() + " is missing");
  fs::path boombox = kModels / "BoomBox/glTF/BoomBox.gltf";
  EXPECT_NE(load_error(boombox).find("BoomBox_occlusionRoughnessMetallic.png is missing"),
            std::string::npos)
      << load_error(boombox);
  EXPECT_NE(load_error(kModels / "Sponza/glTF/Sponza.gltf").find("Sponza.bin"), std::string::npos);
}

TEST(RealWorld, SparseAccessorsRaiseThePeaks) {
  REQUIRE_MODELS();
  fs::path path = kModels / "SimpleSparseAccessor/glTF-Embedded/SimpleSparseAccessor.gltf";
  // Base positions: a 6 x 1 strip; the sparse values move vertices 8, 10
  // and 12 to (1, 2), (3, 3) and (5, 4).
  LoadedModel model = load_gltf(path, "sparse");
  float top = 0;
  for (const auto& part : model.parts)
    for (Vec3 p : part.mesh.positions) top = std::max(top, p.y);
  EXPECT_FLOAT_EQ(top, 4);
}

// ---------------------------------------------------------------------------
// Every model of the README's table (issue 18's proof): each complete one
// rendered small with a check of something it must show, each incomplete
// one loaded for the message naming the file it lacks; and a contact sheet
// of the renders beside the screenshots.

// A fraction of the frame: (0, 0) its top left, (1, 1) its bottom right.
struct Rect {
  float x0 = 0, y0 = 0, x1 = 1, y1 = 1;
};

// A render, read by fractions of the frame.
struct Shot {
  LinearImage image;
  // The same scene rendered from another view, for a check that looks again.
  std::function<LinearImage(const ModelView&)> from;
  std::vector<Material> materials = {};  // as loaded, for what a picture cannot tell

  Shot again(const ModelView& view) const { return {from(view), from}; }

  template <class F>
  void each(Rect r, F f) const {
    const int x0 = int(r.x0 * float(image.width)), x1 = int(r.x1 * float(image.width));
    const int y0 = int(r.y0 * float(image.height)), y1 = int(r.y1 * float(image.height));
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) f(image.at(x, y));
  }
  // Whether the model is there: the background is black, and ambient light
  // (0.1 of k_a) shows even an unlit surface.
  static bool drawn(Rgb c) { return c.x + c.y + c.z > 1e-4f; }
  // The fraction of the rectangle the model covers.
  float covered(Rect r = {}) const {
    std::size_t n = 0, in = 0;
    each(r, [&](Rgb c) { ++n, in += drawn(c); });
    return n ? float(in) / float(n) : 0;
  }
  // The mean colour of what the model covers in the rectangle.
  Rgb colour(Rect r = {}) const {
    Rgb sum{0, 0, 0};
    std::size_t in = 0;
    each(r, [&](Rgb c) {
      if (drawn(c)) sum = sum + c, ++in;
    });
    return in ? sum * (1.0f / float(in)) : sum;
  }
  // The mean colour of the rectangle, background included: a dark model
  // lowers it however many pixels it covers.
  Rgb mean(Rect r) const {
    Rgb sum{0, 0, 0};
    std::size_t n = 0;
    each(r, [&](Rgb c) { sum = sum + c, ++n; });
    return n ? sum * (1.0f / float(n)) : sum;
  }
  // The box of what the model covers.
  Rect box() const {
    const PixelBox b = lit_box(image);
    const float w = float(image.width), h = float(image.height);
    return {float(b.x0) / w, float(b.y0) / h, float(b.x1 + 1) / w, float(b.y1 + 1) / h};
  }
  // Where the pixels for which `pred` holds are on average.
  template <class P>
  Vec2 centroid(P pred) const {
    double sx = 0, sy = 0, n = 0;
    for (int y = 0; y < image.height; ++y)
      for (int x = 0; x < image.width; ++x)
        if (drawn(image.at(x, y)) && pred(image.at(x, y))) sx += x, sy += y, ++n;
    if (n == 0) return {-1, -1};
    return {float(sx / n / image.width), float(sy / n / image.height)};
  }
  // The fraction of the rectangle's covered pixels for which `pred` holds.
  template <class P>
  float share(Rect r, P pred) const {
    std::size_t in = 0, yes = 0;
    each(r, [&](Rgb c) {
      if (drawn(c)) ++in, yes += pred(c);
    });
    return in ? float(yes) / float(in) : 0;
  }
};

// Hues, by a channel clearly above the others (linear light).
bool reddish(Rgb c) {
  return c.x > 1.5f * c.y && c.x > 1.5f * c.z;
}
bool greenish(Rgb c) {
  return c.y > 1.3f * c.x && c.y > 1.3f * c.z;
}
bool bluish(Rgb c) {
  return c.z > 1.3f * c.x && c.z > 1.3f * c.y;
}
bool yellowish(Rgb c) {
  return c.x > 2 * c.z && c.y > 2 * c.z && c.x < 2 * c.y && c.y < 2 * c.x;
}
bool greyish(Rgb c) {
  const float hi = std::max({c.x, c.y, c.z}), lo = std::min({c.x, c.y, c.z});
  return hi < 1.3f * lo + 1e-3f;
}

// Which check a model gets, and how it is seen.
struct SampleModel {
  std::string folder;   // as the README's table names it
  std::string file;     // inside the folder
  std::string missing;  // an incomplete model: the file its error must name
  ModelView view = {};
  std::function<void(const Shot&)> check = {};
  std::string twin = {};  // an earlier folder of the same model, to render alike
};

// AlphaBlendModeTest: the MASK bars are cut where their texture's alpha
// falls below the cutoff, showing the marble wall behind them above their
// green; the OPAQUE bar keeps its stripes to the top; the BLEND bar's
// stripes fade into the marble toward its top (alpha 0 there) and stay
// strong at its bottom (alpha 1).
void alpha_holes(const Shot& s) {
  const Rect opaque_top{0.22f, 0.43f, 0.27f, 0.48f}, cutoff75_top{0.7f, 0.43f, 0.74f, 0.5f};
  const Rect cutoff75_bottom{0.7f, 0.55f, 0.74f, 0.57f};
  const Rect blend_top{0.37f, 0.425f, 0.415f, 0.46f}, blend_bottom{0.37f, 0.55f, 0.415f, 0.575f};
  EXPECT_GT(s.share(opaque_top, greenish), 0.3f);
  EXPECT_LT(s.share(cutoff75_top, greenish), 0.1f) << "no hole";
  EXPECT_GT(s.share(cutoff75_bottom, greenish), 0.3f);
  EXPECT_LT(s.share(blend_top, greenish), 0.1f) << "not blended";
  EXPECT_GT(s.share(blend_bottom, greenish), 0.3f);
  // The modes and cutoffs as the materials have them.
  std::map<std::string, const Material*> by_name;
  for (const Material& m : s.materials) by_name[m.name] = &m;
  ASSERT_TRUE(by_name.count("MatBlend") && by_name.count("MatCutoff25") &&
              by_name.count("MatOpaque"));
  EXPECT_EQ(by_name["MatBlend"]->alpha_mode, AlphaMode::blend);
  EXPECT_TRUE(by_name["MatBlend"]->opacity_map);  // the base colour texture's alpha
  EXPECT_EQ(by_name["MatCutoff25"]->alpha_mode, AlphaMode::mask);
  EXPECT_FLOAT_EQ(by_name["MatCutoff25"]->alpha_cutoff, 0.25f);
  EXPECT_EQ(by_name["MatOpaque"]->alpha_mode, AlphaMode::opaque);
  EXPECT_FALSE(by_name["MatOpaque"]->opacity_map);  // opaque: alpha ignored, not decoded
}

// The first material with an emission map, or none.
const Material* emissive(const Shot& s) {
  for (const Material& m : s.materials)
    if (m.emission_map) return &m;
  return nullptr;
}

// MultiUVTest: the glTF logo is an emission map on the second uv set,
// bright against the dark base colour around it.
void emissive_logo(const Shot& s) {
  const float bright = s.share({0.3f, 0.3f, 0.7f, 0.7f}, [](Rgb c) { return c.y > 0.35f; });
  EXPECT_GT(bright, 0.1f);
  EXPECT_LT(bright, 0.7f);
  ASSERT_TRUE(emissive(s));
  EXPECT_EQ(emissive(s)->emission_map.uv_set, 1);
}

// The normal-map tests: hemispheres beside normal-mapped squares, each
// with highlights (brighter than twice the median) where the default light
// puts them; squares without their map would be flat, with none.
void highlights(const Shot& s) {
  EXPECT_GT(s.covered(), 0.1f);
  std::vector<float> l;
  s.each({}, [&](Rgb c) {
    if (Shot::drawn(c)) l.push_back(luminance(c));
  });
  ASSERT_FALSE(l.empty());
  std::nth_element(l.begin(), l.begin() + std::ptrdiff_t(l.size() / 2), l.end());
  const float median = l[l.size() / 2];
  EXPECT_GT(s.share({}, [&](Rgb c) { return luminance(c) > 2 * median; }), 0.02f);
}

// OrientationTest, framed from the front right and above: the green arrow
// on the top face, the red one on the right (+x) face, right of the blue.
void arrows(const Shot& s) {
  const Vec2 red = s.centroid(reddish), green = s.centroid(greenish), blue = s.centroid(bluish);
  EXPECT_LT(green.y, red.y);
  EXPECT_LT(green.y, blue.y);
  EXPECT_GT(red.x, blue.x);
}

// SimpleSparseAccessor: a 6 x 1 strip whose sparse values raise three
// peaks to heights 2, 3 and 4: two thirds as tall as it is wide.
void sparse_peaks(const Shot& s) {
  const Rect b = s.box();
  const float aspect =
      (b.y1 - b.y0) * float(s.image.height) / ((b.x1 - b.x0) * float(s.image.width));
  EXPECT_GT(aspect, 0.5f) << "the peaks are missing";
  EXPECT_LT(aspect, 0.8f);
}

// SpecGlossVsMetalRough: metal-rough at x = -0.08 (left), specular-
// glossiness at +0.08 (right); its README says they look almost the same.
void twin_bottles(const Shot& s) {
  const float metal_rough = luminance(s.mean({0, 0, 0.5f, 1}));
  const float spec_gloss = luminance(s.mean({0.5f, 0, 1, 1}));
  ASSERT_GT(metal_rough, 0.005f);
  EXPECT_NEAR(spec_gloss / metal_rough, 1, 0.2) << spec_gloss << " vs " << metal_rough;
}

// TextureCoordinateTest: yellow top left, orange top right, blue bottom
// left, green bottom right: a flipped or mirrored uv swaps them.
void quadrants(const Shot& s) {
  EXPECT_TRUE(yellowish(s.colour({0.25f, 0.2f, 0.4f, 0.35f})));
  EXPECT_TRUE(reddish(s.colour({0.6f, 0.2f, 0.75f, 0.35f})));
  EXPECT_TRUE(bluish(s.colour({0.25f, 0.65f, 0.4f, 0.8f})));
  EXPECT_TRUE(greenish(s.colour({0.6f, 0.65f, 0.75f, 0.8f})));
}

// TwoSidedPlane: double-sided, so lit seen from above and from below
// (from 80 degrees below: the default light comes from the camera's upper
// left, so from 30 below it still falls on the top). Unlit, the back would
// show only the ambient 0.1 of its base colour.
void both_sides(const Shot& s) {
  EXPECT_GT(s.covered(), 0.08f);
  const float above = luminance(s.colour());
  const float below = luminance(s.again({Framing{30, -80}, false, std::nullopt}).colour());
  EXPECT_GT(above, 0.05f);
  EXPECT_GT(below, 0.3f * above) << "the back is not lit";
}

// A check that the model covers between `lo` and `hi` of the frame.
std::function<void(const Shot&)> covers(float lo, float hi) {
  return [=](const Shot& s) {
    EXPECT_GT(s.covered(), lo);
    EXPECT_LT(s.covered(), hi);
  };
}

std::vector<SampleModel> sample_models();

// The folders the README's table lists, in its order.
std::vector<std::string> readme_folders() {
  std::ifstream in(kModels / "README.md");
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("| ")) continue;
    std::string cell = line.substr(2, line.find(" |", 2) - 2);
    if (cell.find('/') != std::string::npos) out.push_back(cell);
  }
  return out;
}

TEST(RealWorld, EveryModelOfTheReadmeHasACheck) {
  REQUIRE_MODELS();
  std::vector<std::string> listed = readme_folders(), checked;
  for (const SampleModel& m : sample_models()) checked.push_back(m.folder);
  ASSERT_GT(listed.size(), 30u);
  EXPECT_EQ(checked, listed) << "each folder of the README's table, in its order, needs a check";
  for (const SampleModel& m : sample_models()) {
    EXPECT_TRUE(fs::is_regular_file(kModels / m.folder / m.file)) << m.folder << "/" << m.file;
    EXPECT_NE(m.missing.empty(), !m.check) << m.folder << ": a check, or the file it lacks";
  }
}

// `src` shrunk into a w x h box by averaging (its aspect ratio kept, the
// rest black), for the contact sheet.
Image8 fit(const Image8& src, int w, int h) {
  const double scale = std::min(double(w) / src.width, double(h) / src.height);
  const int fw = std::max(1, int(src.width * scale)), fh = std::max(1, int(src.height * scale));
  const int ox = (w - fw) / 2, oy = (h - fh) / 2;
  Image8 out{w, h, std::vector<uint8_t>(std::size_t(w) * std::size_t(h) * 3, 0)};
  for (int y = 0; y < fh; ++y)
    for (int x = 0; x < fw; ++x) {
      const int sx0 = int(x / scale), sx1 = std::max(sx0 + 1, int((x + 1) / scale));
      const int sy0 = int(y / scale), sy1 = std::max(sy0 + 1, int((y + 1) / scale));
      unsigned sum[3] = {0, 0, 0}, n = 0;
      for (int sy = sy0; sy < std::min(sy1, src.height); ++sy)
        for (int sx = sx0; sx < std::min(sx1, src.width); ++sx, ++n)
          for (int c = 0; c < 3; ++c) sum[c] += src.at(sx, sy)[c];
      uint8_t* p = &out.rgb[(std::size_t(oy + y) * std::size_t(w) + std::size_t(ox + x)) * 3];
      for (int c = 0; c < 3; ++c) p[c] = uint8_t(n ? sum[c] / n : 0);
    }
  return out;
}

// The model's screenshot (screenshot/screenshot.png, .jpg or .gif: stb
// reads the first frame of a GIF).
Image8 screenshot_of(const std::string& folder) {
  const fs::path dir = kModels / fs::path(folder).parent_path() / "screenshot";
  for (const char* ext : {".png", ".jpg", ".gif"})
    if (fs::exists(dir / ("screenshot" + std::string(ext))))
      return read_png(dir / ("screenshot" + std::string(ext)));
  return {1, 1, {0, 0, 0}};
}

// Renders and screenshots in pairs, four pairs a row, in the table's order.
void write_contact_sheet(const std::vector<std::pair<std::string, Image8>>& renders, int w, int h,
                         const std::string& file = "sample_models.png") {
  constexpr int kPairs = 4, kGap = 6;
  const int pair_w = 2 * w + 2, rows = int(renders.size() + kPairs - 1) / kPairs;
  Image8 sheet{kPairs * pair_w + (kPairs - 1) * kGap, rows * h + (rows - 1) * kGap, {}};
  sheet.rgb.assign(std::size_t(sheet.width) * std::size_t(sheet.height) * 3, 48);
  auto blit = [&](const Image8& tile, int ox, int oy) {
    for (int y = 0; y < h; ++y)
      std::copy_n(
          tile.at(0, y), 3 * w,
          &sheet.rgb[(std::size_t(oy + y) * std::size_t(sheet.width) + std::size_t(ox)) * 3]);
  };
  for (std::size_t i = 0; i < renders.size(); ++i) {
    const int ox = int(i % kPairs) * (pair_w + kGap), oy = int(i / kPairs) * (h + kGap);
    blit(renders[i].second, ox, oy);
    blit(fit(screenshot_of(renders[i].first), w, h), ox + w + 2, oy);
  }
  // Its own folder: a test run alone comes here before any other made it.
  fs::create_directories(test::output_dir() / "realworld");
  write_png(test::output_dir() / "realworld" / file, sheet);
}

TEST(RealWorld, EveryCompleteModelShowsWhatItMust) {
  REQUIRE_MODELS();
  constexpr int kWidth = 160, kHeight = 120;
  std::vector<std::pair<std::string, Image8>> renders;
  std::map<std::string, Shot> shots;
  for (const SampleModel& m : sample_models()) {
    SCOPED_TRACE(m.folder);
    const fs::path path = kModels / m.folder / m.file;
    if (!m.check) {
      EXPECT_NE(load_error(path).find(m.missing), std::string::npos) << load_error(path);
      continue;
    }
    std::string name = m.folder;
    std::replace(name.begin(), name.end(), '/', '-');
    std::vector<Material> materials;
    LinearImage image = render_model(path, name, kWidth, kHeight, m.view, &materials);
    Shot shot{
        std::move(image),
        [=](const ModelView& v) { return render_model(path, name + "-again", kWidth, kHeight, v); },
        std::move(materials)};
    m.check(shot);
    if (!m.twin.empty()) {
      // The same model in another container (or Draco-compressed): the same
      // picture, give or take a pixel of its outline.
      const Shot& first = shots.at(m.twin);
      const Rect a = shot.box(), b = first.box();
      for (float d : {a.x0 - b.x0, a.x1 - b.x1, a.y0 - b.y0, a.y1 - b.y1})
        EXPECT_LE(std::abs(d) * float(kWidth), 2.0f) << "unlike " << m.twin;
      EXPECT_NEAR(luminance(shot.mean({})), luminance(first.mean({})),
                  0.02f * luminance(first.mean({})) + 1e-4f);
    }
    renders.emplace_back(m.folder, encode(shot.image, Encoding::srgb));
    shots.emplace(m.folder, std::move(shot));
  }
  write_contact_sheet(renders, kWidth, kHeight);
}

TEST(RealWorld, TheDefaultEnvironmentLightsTheSampleModels) {
  // Issue 19: metals that rendered flat and dark under the default light
  // alone reflect `--environment sky`; every model's own pixels (where the
  // render without it is not the black background) are brighter with it.
  REQUIRE_MODELS();
  constexpr int kWidth = 240, kHeight = 180;
  std::map<std::string, SampleModel> by_folder;
  for (const SampleModel& m : sample_models()) by_folder[m.folder] = m;
  std::vector<std::pair<std::string, Image8>> renders;
  for (const char* folder :
       {"DamagedHelmet/glTF-Binary", "WaterBottle/glTF", "NormalTangentTest/glTF-Binary",
        "AlphaBlendModeTest/glTF-Binary", "MultiUVTest/glTF-Binary"}) {
    SCOPED_TRACE(folder);
    const SampleModel& m = by_folder.at(folder);
    Scene scene = load_scene_or_model(kModels / m.folder / m.file, {}, m.view);
    RenderOptions options;
    options.width = kWidth;
    options.height = kHeight;
    const LinearImage plain = test::render(scene, 2, options);
    scene.environment = sky_environment();
    const LinearImage lit = test::render(scene, 2, options);
    double before = 0, after = 0;
    for (std::size_t i = 0; i < plain.pixels.size(); ++i)
      if (plain.pixels[i] != Rgb{0, 0, 0}) {
        before += luminance(plain.pixels[i]);
        after += luminance(lit.pixels[i]);
      }
    EXPECT_GT(after, 1.1 * before);
    renders.emplace_back(m.folder, encode(lit, Encoding::srgb));
  }
  write_contact_sheet(renders, kWidth, kHeight, "environment_models.png");
}

// The checks of the models whose pictures are simpler than a test layout.
// 2CylinderEngine: wide, seen from the side, not edge-on.
void engine(const Shot& s) {
  const Rect b = s.box();
  EXPECT_GT(b.x1 - b.x0, 0.5f);
  EXPECT_GT(b.x1 - b.x0, 1.5f * (b.y1 - b.y0));
  EXPECT_GT(s.covered(), 0.1f);
}
// AnimatedMorphCube: a cube (the morph targets' base), grey.
void morph_cube(const Shot& s) {
  EXPECT_GT(s.covered(), 0.2f);
  EXPECT_GT(s.share({}, greyish), 0.9f);
}
// Avocado: green skin and flesh, the brown stone at its centre.
void avocado(const Shot& s) {
  EXPECT_GT(s.share({}, greenish), 0.3f);
  const Rgb stone = s.colour({0.42f, 0.45f, 0.58f, 0.65f});
  EXPECT_GT(stone.x, 1.5f * stone.z);
  EXPECT_FALSE(greenish(stone));
}
// BoxTextured: the Cesium logo's blue and green on every face.
void box_textured(const Shot& s) {
  EXPECT_GT(s.covered(), 0.25f);
  EXPECT_GT(s.share({}, bluish), 0.1f);
  EXPECT_GT(s.share({}, greenish), 0.05f);
}
// BoxVertexColors: the vertex colours' rainbow.
void vertex_rainbow(const Shot& s) {
  EXPECT_GT(s.share({}, reddish), 0.03f);
  EXPECT_GT(s.share({}, greenish), 0.03f);
  EXPECT_GT(s.share({}, bluish), 0.03f);
}
// Cameras: a white square, lit.
void white_square(const Shot& s) {
  EXPECT_GT(s.covered(), 0.15f);
  EXPECT_GT(s.share({}, greyish), 0.95f);
  EXPECT_GT(luminance(s.colour()), 0.3f);
}
// CesiumMilkTruck: a long white truck with the blue and green logo.
void truck(const Shot& s) {
  const Rect b = s.box();
  EXPECT_GT(b.x1 - b.x0, b.y1 - b.y0);
  EXPECT_GT(s.share({}, greyish), 0.3f);
  EXPECT_GT(s.share({}, bluish), 0.01f);
}
// DamagedHelmet: its emissive visor display glows cyan (3.8% of the
// helmet's pixels here; 0.06% with its emission taken away).
void helmet(const Shot& s) {
  EXPECT_GT(s.covered(), 0.12f);
  EXPECT_GT(s.share({}, [](Rgb c) { return luminance(c) > 0.1f && c.z > 1.3f * c.x; }), 0.015f);
  ASSERT_TRUE(emissive(s));
  EXPECT_TRUE(emissive(s)->occlusion_map);
  test::expect_near(emissive(s)->emission, {1, 1, 1});
}
// Duck: yellow, the orange beak up front, not upside down.
void duck(const Shot& s) {
  EXPECT_GT(s.share({}, yellowish), 0.5f);
  EXPECT_LT(s.centroid(reddish).y, s.centroid(yellowish).y);
}
// ReciprocatingSaw: long, lying along x.
void saw(const Shot& s) {
  const Rect b = s.box();
  EXPECT_GT(b.x1 - b.x0, 2 * (b.y1 - b.y0));
  EXPECT_GT(s.covered(), 0.03f);
}
// TextureSettingsTest: green ticks and squares in both columns, no red cross.
void texture_settings(const Shot& s) {
  EXPECT_GT(s.share({0.55f, 0.2f, 0.8f, 0.8f}, greenish), 0.03f);
  EXPECT_LT(s.share({}, reddish), 0.01f);
  EXPECT_GT(s.share({}, bluish), 0.3f);
}
// TextureTransformTest: the "correct" ticks, green and blue; no red "error".
void texture_transforms(const Shot& s) {
  EXPECT_TRUE(greenish(s.colour({0.25f, 0.28f, 0.35f, 0.4f})));
  EXPECT_TRUE(bluish(s.colour({0.43f, 0.28f, 0.53f, 0.4f})));
  EXPECT_LT(s.share({}, reddish), 0.01f);
}
// VertexColorTest: the top row's ticks take the vertex colours.
void vertex_colour_ticks(const Shot& s) {
  EXPECT_GT(s.share({0.27f, 0.35f, 0.4f, 0.5f}, reddish), 0.2f);
  EXPECT_GT(s.share({0.42f, 0.35f, 0.57f, 0.5f}, greenish), 0.2f);
  EXPECT_GT(s.share({0.27f, 0.2f, 0.73f, 0.8f}, bluish), 0.3f);
}
// VC, through its own camera 0 (framed, the scene is seen from outside
// its backdrop): inside the city, the frame full, its sunset orange.
void city(const Shot& s) {
  EXPECT_GT(s.covered(), 0.95f);
  EXPECT_GT(s.share({}, [](Rgb c) { return c.x > c.y && c.y > c.z && c.x > 1.5f * c.z; }), 0.3f);
}
// A figure standing upright, covering [lo, hi] of the frame.
std::function<void(const Shot&)> standing(float lo, float hi) {
  return [=](const Shot& s) {
    const Rect b = s.box();
    EXPECT_GT(b.y1 - b.y0, b.x1 - b.x0);
    EXPECT_GT(s.covered(), lo);
    EXPECT_LT(s.covered(), hi);
  };
}

// The README's table in its order: what each model must show, seen as
// `illum render MODEL` frames it or head-on; twins (the same model in
// another container, or Draco-compressed) get the first one's check.
std::vector<SampleModel> sample_models() {
  const ModelView framed;
  return {
      {"2CylinderEngine/glTF-Binary", "2CylinderEngine.glb", "", framed, engine},
      {"2CylinderEngine/glTF-Draco", "2CylinderEngine.gltf", "", framed, engine,
       "2CylinderEngine/glTF-Binary"},
      {"AlphaBlendModeTest/glTF-Binary", "AlphaBlendModeTest.glb", "", kHeadOn, alpha_holes},
      {"AnimatedMorphCube/glTF-Binary", "AnimatedMorphCube.glb", "", framed, morph_cube},
      {"Avocado/glTF", "Avocado.gltf", "", framed, avocado},
      {"BoomBox/glTF", "BoomBox.gltf", "BoomBox_occlusionRoughnessMetallic.png"},
      {"BoxTextured/glTF", "BoxTextured.gltf", "", framed, box_textured},
      {"BoxTextured/glTF-Binary", "BoxTextured.glb", "", framed, box_textured, "BoxTextured/glTF"},
      {"BoxTextured/glTF-Embedded", "BoxTextured.gltf", "", framed, box_textured,
       "BoxTextured/glTF"},
      {"BoxVertexColors/glTF-Binary", "BoxVertexColors.glb", "", framed, vertex_rainbow},
      {"BrainStem/glTF-Binary", "BrainStem.glb", "", framed, standing(0.03f, 0.4f)},
      {"Cameras/glTF-Embedded", "Cameras.gltf", "", framed, white_square},
      {"CesiumMan/glTF-Binary", "CesiumMan.glb", "", framed, standing(0.03f, 0.4f)},
      {"CesiumMilkTruck/glTF", "CesiumMilkTruck.gltf", "", framed, truck},
      {"DamagedHelmet/glTF", "DamagedHelmet.gltf", "", framed, helmet},
      {"DamagedHelmet/glTF-Binary", "DamagedHelmet.glb", "", framed, helmet, "DamagedHelmet/glTF"},
      {"Duck/glTF", "Duck.gltf", "", framed, duck},
      {"Duck/glTF-Binary", "Duck.glb", "", framed, duck, "Duck/glTF"},
      {"Duck/glTF-Embedded", "Duck.gltf", "", framed, duck, "Duck/glTF"},
      {"Lantern/glTF", "Lantern.gltf", "Lantern_baseColor.png"},
      {"Monster/glTF-Binary", "Monster.glb", "", framed, standing(0.03f, 0.5f)},
      {"MultiUVTest/glTF-Binary", "MultiUVTest.glb", "", kHeadOn, emissive_logo},
      {"NormalTangentMirrorTest/glTF-Binary", "NormalTangentMirrorTest.glb", "", kHeadOn,
       highlights},
      {"NormalTangentTest/glTF-Binary", "NormalTangentTest.glb", "", kHeadOn, highlights},
      {"OrientationTest/glTF-Binary", "OrientationTest.glb", "", framed, arrows},
      {"ReciprocatingSaw/glTF-Binary", "ReciprocatingSaw.glb", "", framed, saw},
      {"SimpleSparseAccessor/glTF-Embedded", "SimpleSparseAccessor.gltf", "", kHeadOn,
       sparse_peaks},
      {"SpecGlossVsMetalRough/glTF", "SpecGlossVsMetalRough.gltf", "", kHeadOn, twin_bottles},
      {"Sponza/glTF", "Sponza.gltf", "Sponza.bin"},
      // Dark metal, as in its screenshot (no environment to reflect).
      {"Suzanne/glTF", "Suzanne.gltf", "", framed, covers(0.08f, 0.5f)},
      {"TextureCoordinateTest/glTF", "TextureCoordinateTest.gltf", "", kHeadOn, quadrants},
      {"TextureSettingsTest/glTF-Binary", "TextureSettingsTest.glb", "", kHeadOn, texture_settings},
      {"TextureTransformTest/glTF", "TextureTransformTest.gltf", "", kHeadOn, texture_transforms},
      {"TwoSidedPlane/glTF", "TwoSidedPlane.gltf", "", framed, both_sides},
      {"VC/glTF-Binary", "VC.glb", "", {Framing{}, false, "0"}, city},
      {"VertexColorTest/glTF-Binary", "VertexColorTest.glb", "", kHeadOn, vertex_colour_ticks},
      {"WaterBottle/glTF", "WaterBottle.gltf", "", framed, standing(0.1f, 0.6f)},
  };
}

// How many of `check`'s expectations fail on `shot`, without failing the
// test that asks.
int failures(const std::function<void(const Shot&)>& check, const Shot& shot) {
  ::testing::TestPartResultArray results;
  {
    ::testing::ScopedFakeTestPartResultReporter reporter(
        ::testing::ScopedFakeTestPartResultReporter::INTERCEPT_ONLY_CURRENT_THREAD, &results);
    check(shot);
  }
  return results.size();
}

// The model of `folder` rendered as its check sees it, after `spoil` has
// changed its scene, and its image mirrored if `flip_x` or `flip_y`.
Shot spoiled(const SampleModel& m, const std::function<void(Scene&)>& spoil, bool flip_x = false,
             bool flip_y = false) {
  auto render = [=](const ModelView& view) {
    Scene scene = load_scene_or_model(kModels / m.folder / m.file, {}, view);
    spoil(scene);
    RenderOptions options;
    options.width = 160;
    options.height = 120;
    return test::render(scene, 2, options);
  };
  Scene scene = load_scene_or_model(kModels / m.folder / m.file, {}, m.view);
  spoil(scene);
  RenderOptions options;
  options.width = 160;
  options.height = 120;
  Shot shot{test::render(scene, 2, options), render, scene.materials};
  const LinearImage image = shot.image;
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      shot.image.pixels[std::size_t(y * image.width + x)] =
          image.at(flip_x ? image.width - 1 - x : x, flip_y ? image.height - 1 - y : y);
  return shot;
}

// Each check fails on the picture its model gives when rendered wrong in a
// way it plausibly could: the checks above are not true of any picture.
TEST(RealWorld, TheChecksFailOnWrongPictures) {
  REQUIRE_MODELS();
  std::map<std::string, SampleModel> by_folder;
  for (const SampleModel& m : sample_models()) by_folder[m.folder] = m;
  auto each_material = [](auto f) {
    return [=](Scene& s) {
      for (Material& m : s.materials) f(m);
    };
  };
  auto no_colours = [](Scene& s) {
    for (Instance& i : s.instances) {
      auto mesh = std::make_shared<Mesh>(*i.mesh);
      mesh->colors.clear();
      i.mesh = mesh;
    }
  };
  auto none = [](Scene&) {};
  // The picture blending as opaque, the materials as loaded: only the
  // picture can fail the check.
  const SampleModel& blend_test = by_folder["AlphaBlendModeTest/glTF-Binary"];
  Shot blend_drawn_opaque = spoiled(blend_test, each_material([](Material& m) {
                                      if (m.alpha_mode == AlphaMode::blend)
                                        m.alpha_mode = AlphaMode::opaque;
                                    }));
  blend_drawn_opaque.materials =
      load_scene_or_model(kModels / blend_test.folder / blend_test.file, {}, blend_test.view)
          .materials;
  const std::vector<std::tuple<std::string, std::string, Shot>> wrong = {
      {"BoxTextured/glTF", "untextured",
       spoiled(by_folder["BoxTextured/glTF"], each_material([](Material& m) { m.texture = {}; }))},
      {"BoxVertexColors/glTF-Binary", "no vertex colours",
       spoiled(by_folder["BoxVertexColors/glTF-Binary"], no_colours)},
      {"VertexColorTest/glTF-Binary", "no vertex colours",
       spoiled(by_folder["VertexColorTest/glTF-Binary"], no_colours)},
      {"MultiUVTest/glTF-Binary", "no emission",
       spoiled(by_folder["MultiUVTest/glTF-Binary"], each_material([](Material& m) {
                 m.emission = {0, 0, 0};
               }))},
      {"TextureTransformTest/glTF", "transforms ignored",
       spoiled(by_folder["TextureTransformTest/glTF"],
               each_material([](Material& m) { m.texture.transform = {}; }))},
      {"TwoSidedPlane/glTF", "single-sided",
       spoiled(by_folder["TwoSidedPlane/glTF"],
               each_material([](Material& m) { m.double_sided = false; }))},
      {"Duck/glTF", "upside down", spoiled(by_folder["Duck/glTF"], none, false, true)},
      {"TextureCoordinateTest/glTF", "v flipped",
       spoiled(by_folder["TextureCoordinateTest/glTF"], none, false, true)},
      {"OrientationTest/glTF-Binary", "mirrored",
       spoiled(by_folder["OrientationTest/glTF-Binary"], none, true)},
      {"AlphaBlendModeTest/glTF-Binary", "blend drawn opaque", blend_drawn_opaque},
  };
  for (const auto& [folder, how, shot] : wrong)
    EXPECT_GT(failures(by_folder[folder].check, shot), 0) << folder << " " << how;
}

}  // namespace
}  // namespace illum
