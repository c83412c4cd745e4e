// How `illum render MODEL` frames a model given alone (spec, "Additions:
// framing a model"): from 30 degrees azimuth and 20 up, `--azimuth`,
// `--elevation`, `--up z`, a glTF camera only with `--camera`; and what
// `--stats` prints. The renders stay in the test output folder, to be
// looked at.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "illum/image.h"
#include "illum/scene_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = ILLUM_REALWORLD_MODELS;

#define REQUIRE_MODELS() ILLUM_REQUIRE_FOLDER(kModels)

fs::path dir() {
  fs::path d = fs::path(ILLUM_TEST_OUTPUT) / "framing";
  fs::create_directories(d);
  return d;
}

test::CommandResult run(const std::string& args) {
  return test::run_command("timeout 60 " + std::string(ILLUM_BINARY) + " " + args + " 2>&1");
}

// `illum render MODEL ARGS` at 160 x 120, read back.
Image8 render(const fs::path& model, const std::string& name, const std::string& args = "") {
  fs::path out = dir() / (name + ".png");
  fs::remove(out);
  test::CommandResult r = run("render " + model.string() + " --width 160 --height 120 " + args +
                              " --threads 2 -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  return read_png(out);
}

// Which pixels a surface covers: brighter than the black background.
struct Mask {
  int width = 0, height = 0;
  std::vector<bool> lit;
  bool at(int x, int y) const { return lit[std::size_t(y * width + x)]; }
  std::size_t count() const { return std::size_t(std::count(lit.begin(), lit.end(), true)); }
};

Mask mask_of(const Image8& img) {
  Mask m{img.width, img.height, {}};
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    m.lit.push_back(std::max({img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]}) > 8);
  return m;
}

struct Box {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
  int width() const { return x1 - x0 + 1; }
  int height() const { return y1 - y0 + 1; }
};

Box box_of(const Mask& m) {
  Box b;
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.at(x, y))
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x), b.y0 = std::min(b.y0, y),
        b.y1 = std::max(b.y1, y);
  return b;
}

// An OBJ of closed boxes, each [lo, hi], faces counter-clockwise outside.
fs::path write_boxes(const std::string& name, const std::vector<std::array<Vec3, 2>>& boxes) {
  fs::path path = dir() / name;
  std::ofstream obj(path);
  int base = 1;
  for (const auto& [lo, hi] : boxes) {
    for (int i = 0; i < 8; ++i)
      obj << "v " << (i & 1 ? hi.x : lo.x) << ' ' << (i & 2 ? hi.y : lo.y) << ' '
          << (i & 4 ? hi.z : lo.z) << '\n';
    // Corner bits x = 1, y = 2, z = 4; each face's corners wind
    // counter-clockwise seen from outside.
    const int faces[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                             {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : faces)
      obj << "f " << base + f[0] << ' ' << base + f[1] << ' ' << base + f[2] << ' ' << base + f[3]
          << '\n';
    base += 8;
  }
  return path;
}

// Spec: the camera sits at the target plus d (sin az cos el, sin el, cos az
// cos el), d the default camera's.
TEST(Framing, TheCameraSitsAtTheSpecsAzimuthAndElevation) {
  fs::path model = write_boxes("lopsided.obj", {{Vec3{-1, 0, 0}, Vec3{2, 1, 0.5f}}});
  Scene scene = model_scene(model);
  Camera cam = resolve_camera(scene, 640, 480);
  Scene head_on = scene;
  head_on.framing = {0, 0};
  Camera front = resolve_camera(head_on, 640, 480);
  test::expect_near(front.position - front.target, {0, 0, length(front.position - front.target)});
  float d = length(front.position - front.target);
  const float az = radians(30.0f), el = radians(20.0f);
  test::expect_near(cam.target, front.target);
  test::expect_near(
      cam.position - cam.target,
      Vec3{std::sin(az) * std::cos(el), std::sin(el), std::cos(az) * std::cos(el)} * d, 1e-4f);
  EXPECT_FLOAT_EQ(cam.near, front.near);
  EXPECT_FLOAT_EQ(cam.far, front.far);
  // From straight above, the far side (-z, for azimuth 0) is the image's top.
  scene.framing = {0, 90};
  Camera top = resolve_camera(scene, 640, 480);
  test::expect_near(normalize(top.position - top.target), {0, 1, 0}, 1e-5f);
  test::expect_near(top.up, {0, 0, -1}, 1e-5f);
}

// A scene file without a camera keeps the spec's "Default camera", down -z.
TEST(Framing, ASceneFileWithoutACameraStillLooksDownMinusZ) {
  fs::path model = write_boxes("scene_box.obj", {{Vec3{-1, 0, 0}, Vec3{2, 1, 0.5f}}});
  fs::path scene_file = dir() / "scene_box.json";
  std::ofstream(scene_file) << R"({"objects": [{"mesh": "scene_box.obj"}]})";
  Scene scene = load_scene_or_model(scene_file);
  EXPECT_FALSE(scene.camera);
  Camera cam = resolve_camera(scene, 640, 480);
  Vec3 offset = cam.position - cam.target;
  EXPECT_EQ(offset.x, 0);
  EXPECT_EQ(offset.y, 0);
  EXPECT_GT(offset.z, 0);
  EXPECT_EQ(cam.up.y, 1);
  (void)model;
}

// TwoSidedPlane lies in the x-z plane: edge-on it was black; from 20
// degrees up it covers a good part of the frame.
TEST(Framing, AFlatModelIsSeenFromAbove) {
  REQUIRE_MODELS();
  Mask m = mask_of(render(kModels / "TwoSidedPlane/glTF/TwoSidedPlane.gltf", "twosidedplane"));
  EXPECT_GT(m.count(), m.lit.size() / 10) << m.count() << " lit pixels";
}

// BoxTextured from above and to the side: three faces, so the silhouette
// is a hexagon (a corner, not an edge, at its top, bottom, left and right)
// and the top, left and right faces are lit differently.
TEST(Framing, ABoxShowsThreeFaces) {
  REQUIRE_MODELS();
  Image8 img = render(kModels / "BoxTextured/glTF/BoxTextured.gltf", "boxtextured");
  Mask m = mask_of(img);
  Box b = box_of(m);
  ASSERT_GT(b.width(), 40);
  auto row = [&](int y) {
    int n = 0;
    for (int x = b.x0; x <= b.x1; ++x) n += m.at(x, y);
    return n;
  };
  auto column = [&](int x) {
    int n = 0;
    for (int y = b.y0; y <= b.y1; ++y) n += m.at(x, y);
    return n;
  };
  EXPECT_LT(row(b.y0 + 1), b.width() / 2);
  EXPECT_LT(row(b.y1 - 1), b.width() / 2);
  EXPECT_LT(column(b.x0 + 1), b.height() / 2);
  EXPECT_LT(column(b.x1 - 1), b.height() / 2);
  EXPECT_GT(row((b.y0 + b.y1) / 2), b.width() * 3 / 4);
  // Mean brightness of a small window: the top face (upper middle), the
  // left and right faces (lower left and right of the middle).
  auto mean = [&](int cx, int cy) {
    double sum = 0;
    for (int y = cy - 3; y <= cy + 3; ++y)
      for (int x = cx - 3; x <= cx + 3; ++x)
        for (int c = 0; c < 3; ++c) sum += img.rgb[std::size_t((y * img.width + x) * 3 + c)];
    return sum / (49 * 3);
  };
  int cx = (b.x0 + b.x1) / 2;
  double top = mean(cx, b.y0 + b.height() / 5);
  double left = mean(b.x0 + b.width() / 4, b.y0 + b.height() * 3 / 5);
  double right = mean(b.x1 - b.width() / 4, b.y0 + b.height() * 3 / 5);
  EXPECT_GT(std::abs(top - left), 4) << top << " " << left << " " << right;
  EXPECT_GT(std::abs(top - right), 4) << top << " " << left << " " << right;
  EXPECT_GT(std::abs(left - right), 4) << top << " " << left << " " << right;
}

// A tower 4 high along +z: Y-up it lies down (wider than high); `--up z`
// stands it up (higher than wide).
TEST(Framing, UpZStandsAZUpModelUpright) {
  fs::path tower = write_boxes("tower_z_up.obj", {{Vec3{-0.5f, -0.5f, 0}, Vec3{0.5f, 0.5f, 4}}});
  Box lying = box_of(mask_of(render(tower, "tower-y-up")));
  Box standing = box_of(mask_of(render(tower, "tower-z-up", "--up z")));
  EXPECT_GT(lying.width(), lying.height());
  EXPECT_GT(standing.height(), 2 * standing.width());
  // Z-up, its -y side faces the camera as a Y-up model's +z does: the view
  // equals that of the same tower built Y-up, pixel for pixel but for
  // rounding.
  fs::path upright = write_boxes("tower_y_up.obj", {{Vec3{-0.5f, 0, -0.5f}, Vec3{0.5f, 4, 0.5f}}});
  Mask a = mask_of(render(tower, "tower-z-up", "--up z")), b = mask_of(render(upright, "tower"));
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.lit.size(); ++i) differ += a.lit[i] != b.lit[i];
  EXPECT_LT(differ, a.count() / 50);
}

// An L in the x-y plane, seen head-on (elevation 0) from the front and from
// behind (azimuth 180): the silhouettes mirror each other left to right.
TEST(Framing, AzimuthAndElevationTurnTheCamera) {
  fs::path l_shape = write_boxes("l_shape.obj", {{Vec3{0, 0, -0.05f}, Vec3{3, 1, 0.05f}},
                                                 {Vec3{0, 0, -0.05f}, Vec3{1, 3, 0.05f}}});
  Mask front = mask_of(render(l_shape, "l-front", "--azimuth 0 --elevation 0"));
  Mask back = mask_of(render(l_shape, "l-back", "--azimuth 180 --elevation 0"));
  std::size_t mirrored = 0, same = 0;
  for (int y = 0; y < front.height; ++y)
    for (int x = 0; x < front.width; ++x) {
      mirrored += front.at(x, y) != back.at(front.width - 1 - x, y);
      same += front.at(x, y) != back.at(x, y);
    }
  EXPECT_LT(mirrored, front.count() / 25);
  EXPECT_GT(same, front.count() / 5);
  // Elevation 90 looks straight down: the thin L is a thin bar.
  Box top = box_of(mask_of(render(l_shape, "l-top", "--azimuth 0 --elevation 90")));
  EXPECT_GT(top.width(), 6 * top.height());
}

// Cameras.gltf holds a perspective camera (0) and an orthographic one (1):
// the render uses camera 0 only when asked for.
TEST(Framing, AGltfCameraIsUsedOnlyWithTheCameraOption) {
  REQUIRE_MODELS();
  fs::path model = kModels / "Cameras/glTF-Embedded/Cameras.gltf";
  Image8 framed = render(model, "cameras-framed");
  Image8 explicit_view = render(model, "cameras-framed-explicit", "--azimuth 30 --elevation 20");
  Image8 own = render(model, "cameras-camera0", "--camera 0");
  EXPECT_EQ(framed.rgb, explicit_view.rgb);
  EXPECT_NE(framed.rgb, own.rgb);
  // Camera 0 at (0.5, 0.5, 3) looks down -z at the unit square tilted 45
  // degrees about x, its centre in the middle of the image.
  Box b = box_of(mask_of(own));
  EXPECT_NEAR((b.x0 + b.x1) / 2.0, 80, 3);
  test::CommandResult ortho =
      run("render " + model.string() + " --camera 1 -o " + (dir() / "ortho.png").string());
  EXPECT_EQ(ortho.status, 1) << ortho.out;
  EXPECT_NE(ortho.out.find("orthographic"), std::string::npos) << ortho.out;
  test::CommandResult none =
      run("render " + write_boxes("plain.obj", {{Vec3{0, 0, 0}, Vec3{1, 1, 1}}}).string() +
          " --camera 0 -o " + (dir() / "none.png").string());
  EXPECT_EQ(none.status, 1) << none.out;
  EXPECT_NE(none.out.find("the model has no cameras"), std::string::npos) << none.out;
}

// The view options belong to a model alone: with a scene file they would do
// nothing, so they are a usage error.
TEST(Framing, ViewOptionsWithASceneFileAreRefused) {
  fs::path scene_file = dir() / "plain_scene.json";
  std::ofstream(scene_file) << R"({"objects": [{"primitive": "cube"}]})";
  for (const char* option : {"--azimuth 10", "--elevation 10", "--up z", "--camera 0"}) {
    test::CommandResult r = run("render " + scene_file.string() + " " + option + " -o " +
                                (dir() / "refused.png").string());
    EXPECT_EQ(r.status, 2) << option << ": " << r.out;
    EXPECT_NE(r.out.find("applies to a model file given alone"), std::string::npos) << r.out;
  }
  test::CommandResult steep =
      run("render " + write_boxes("steep.obj", {{Vec3{0, 0, 0}, Vec3{1, 1, 1}}}).string() +
          " --elevation 91 -o " + (dir() / "steep.png").string());
  EXPECT_EQ(steep.status, 2) << steep.out;
}

// `--stats`: triangles, textures and their memory, load and frame times
// (their values never checked: they are times).
TEST(Framing, StatsPrintTheScenesSizeAndTimes) {
  REQUIRE_MODELS();
  fs::path out = dir() / "stats.png";
  test::CommandResult r = run("render " + (kModels / "BoxTextured/glTF/BoxTextured.gltf").string() +
                              " --width 64 --height 48 --stats -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream lines(r.out);
  std::string line, label;
  std::map<std::string, std::string> values;
  while (std::getline(lines, line)) {
    std::istringstream words(line);
    words >> label;
    std::getline(words >> std::ws, values[label]);
  }
  EXPECT_EQ(values["triangles"], "12") << r.out;
  unsigned textures = 0;
  double mib = 0;
  ASSERT_EQ(std::sscanf(values["textures"].c_str(), "%u, %lf MiB", &textures, &mib), 2) << r.out;
  EXPECT_EQ(textures, 1u);
  // One 256 x 256 image of 3-byte sRGB texels and its mips: 0.25 MiB.
  EXPECT_NEAR(mib, 0.25, 0.005);
  EXPECT_NE(values["load"].find(" ms"), std::string::npos) << r.out;
  EXPECT_NE(values["frame"].find(" ms"), std::string::npos) << r.out;
  // Without --stats, nothing is printed.
  EXPECT_EQ(run("render " + (kModels / "BoxTextured/glTF/BoxTextured.gltf").string() +
                " --width 64 --height 48 -o " + out.string())
                .out,
            "");
}

}  // namespace
}  // namespace illum
