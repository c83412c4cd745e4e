// The command line as a user meets it: exit statuses, one clear message,
// and no output file unless the render succeeded.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>

#include "illum/image.h"
#include "test_support.h"

namespace fs = std::filesystem;

namespace {

using Result = illum::test::CommandResult;  // stdout and stderr together

// `env` goes before the command: "env -u DISPLAY", for one.
Result run(const std::string& args, const std::string& env = "", int seconds = 20) {
  return illum::test::run_command(env + " timeout " + std::to_string(seconds) + " " +
                                  std::string(ILLUM_BINARY) + " " + args + " 2>&1");
}

fs::path dir() {
  fs::path d = fs::path(ILLUM_TEST_OUTPUT) / "cli";
  fs::create_directories(d);
  return d;
}

fs::path write(const std::string& name, const std::string& text) {
  fs::path p = dir() / name;
  std::ofstream(p) << text;
  return p;
}

}  // namespace

TEST(Cli, RendersTheDemoSceneWithNoArguments) {
  fs::path out = dir() / "demo.png";
  fs::remove(out);
  Result r = run("render --width 192 --height 108 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "");
  illum::Image8 img = illum::read_png(out);
  EXPECT_EQ(img.width, 192);
  EXPECT_EQ(img.height, 108);
  // Not a blank image: the demo has lit objects of several colours.
  std::set<int> values;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    values.insert(img.rgb[i] << 16 | img.rgb[i + 1] << 8 | img.rgb[i + 2]);
  EXPECT_GT(values.size(), 500u);
}

TEST(Cli, RendersASceneFileWithOverrides) {
  fs::path scene = write("plane.json", R"({"image": {"width": 50, "height": 40},
    "objects": [{"primitive": "plane", "transform": {"rotate": [90, 0, 0]}}]})");
  fs::path out = dir() / "plane.png";
  Result r = run("render " + scene.string() + " -o " + out.string() +
                 " --width 31 --height 17 --shading flat --samples 4 --threads 1");
  ASSERT_EQ(r.status, 0) << r.out;
  illum::Image8 img = illum::read_png(out);
  EXPECT_EQ(img.width, 31);
  EXPECT_EQ(img.height, 17);
}

TEST(Cli, RendersAModelFileDirectly) {
  fs::path out = dir() / "box.png";
  Result r =
      run(std::string("render /usr/share/assimp/models/OBJ/box.obj --width 64 --height 48 -o ") +
          out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(illum::read_png(out).width, 64);
}

TEST(Cli, AnObjWhoseMaterialLibraryIsMissingRendersWithOneWarning) {
  // As Blender and three.js do: the geometry, the default material, one line.
  fs::path out = dir() / "no_mtl.png";
  fs::remove(out);
  const std::string obj = "/usr/share/assimp/models/OBJ/cube_mtllib_after_g.obj";
  Result r = run("render " + obj + " --width 64 --height 48 -o " + out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "illum: warning: " + obj +
                       ": material library 'cube_mtllib_after_g.mat' not found next to the OBJ; "
                       "drawn with the default material\n");
  EXPECT_EQ(illum::read_png(out).width, 64);
}

TEST(Cli, BadSceneGivesOneMessageExitOneAndKeepsTheOldOutput) {
  fs::path scene = write("typo.json", R"({"objects": [{"primitive": "sphere", "materail": "x"}]})");
  fs::path out = dir() / "kept.png";
  std::ofstream(out) << "old";
  Result r = run("render " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "illum: " + scene.string() + ": objects[0].materail: unknown key\n");
  std::ifstream in(out);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "old");
}

TEST(Cli, SyntaxErrorNamesTheLine) {
  fs::path scene =
      write("syntax.json", "{\n  \"objects\": [\n    { \"primitive\": \"cube\" \n  ]\n}\n");
  fs::path out = dir() / "never.png";
  fs::remove(out);
  Result r = run("render " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out.rfind("illum: " + scene.string() + ": line 4, column 3: invalid JSON", 0), 0u)
      << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1);
  EXPECT_FALSE(fs::exists(out));
}

TEST(Cli, MissingSceneAndUnwritableOutput) {
  Result missing = run("render /nonexistent/scene.json -o x.png");
  EXPECT_EQ(missing.status, 1);
  EXPECT_EQ(missing.out, "illum: /nonexistent/scene.json: cannot open file\n");
  Result unwritable = run("render --width 8 --height 8 -o /nonexistent/folder/out.png");
  EXPECT_EQ(unwritable.status, 3);
  EXPECT_EQ(unwritable.out.rfind("illum: /nonexistent/folder/out.png: ", 0), 0u) << unwritable.out;
}

TEST(Cli, UsageErrorsExitTwo) {
  EXPECT_EQ(run("").status, 2);
  EXPECT_EQ(run("paint").status, 2);
  EXPECT_EQ(run("render --samples 3").status, 2);
  EXPECT_EQ(run("render --shading smooth").status, 2);
  EXPECT_EQ(run("render --width 0").status, 2);
  EXPECT_EQ(run("render --threads -1").status, 2);
}

TEST(Cli, NoArgumentsPrintsTheUsageWithTheSubcommands) {
  Result r = run("");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out.rfind("illum: a subcommand is required\n", 0), 0u) << r.out;
  EXPECT_NE(r.out.find("Usage: "), std::string::npos) << r.out;
  for (const char* command : {"render", "bench", "view", "gallery"})
    EXPECT_NE(r.out.find("\n  " + std::string(command) + " "), std::string::npos) << command;
}

TEST(Cli, ASecondFileIsNotTheOutputAndSaysSo) {
  fs::path scene = write("second.json", R"({"objects": [{"primitive": "cube"}]})");
  fs::path out = dir() / "second.png";
  fs::remove(out);
  Result r = run("render " + scene.string() + " " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "illum: unexpected argument \"" + out.string() +
                       "\"; to write the image there, give -o " + out.string() + "\n");
  EXPECT_FALSE(fs::exists(out));
  // With -o given too, the extra file is only unexpected.
  fs::path named = dir() / "second-named.png";
  fs::remove(named);
  r = run("render " + scene.string() + " " + out.string() + " -o " + named.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "illum: unexpected argument \"" + out.string() + "\"\n");
  EXPECT_FALSE(fs::exists(named));
  EXPECT_EQ(run("render " + scene.string() + " --colour red -o " + named.string()).status, 2);
  EXPECT_FALSE(fs::exists(named));
}

TEST(Cli, AFileThatIsNoSceneSaysWhatItIs) {
  fs::path out = dir() / "not-a-scene.png";
  fs::remove(out);
  fs::path mtl = write("materials.mtl", "newmtl red\nKd 1 0 0\n");
  Result r = run("render " + mtl.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "illum: " + mtl.string() +
                       ": an OBJ material library, not a scene; give the .obj that uses it\n");
  fs::path yaml = write("scene.yaml", "objects: []\n");
  r = run("render " + yaml.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "illum: " + yaml.string() +
                       ": unsupported format .yaml; illum reads .json, .obj, .gltf, .glb, .ply, "
                       ".stl\n");
  r = run("view " + yaml.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("unsupported format .yaml"), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(out));
  // Any case of .json, and a name without an extension (/dev/stdin), is a scene.
  const std::string cube =
      R"({"image": {"width": 8, "height": 8}, "objects": [{"primitive": "cube"}]})";
  for (const char* name : {"UPPER.JSON", "no-extension"}) {
    r = run("render " + write(name, cube).string() + " -o " + out.string());
    EXPECT_EQ(r.status, 0) << name << ": " << r.out;
    EXPECT_EQ(illum::read_png(out).width, 8) << name;
  }
}

TEST(Cli, HelpAndVersion) {
  Result help = run("render --help");
  EXPECT_EQ(help.status, 0);
  for (const char* flag : {"--width", "--height", "--shading", "--samples", "--threads", "-o"})
    EXPECT_NE(help.out.find(flag), std::string::npos) << flag;
  Result version = run("--version");
  EXPECT_EQ(version.status, 0);
  EXPECT_EQ(version.out.rfind("illum ", 0), 0u);
}

TEST(Cli, BenchTimesFramesAndCountsTheScene) {
  fs::path scene = write("bench.json", R"({"image": {"width": 64, "height": 48},
    "objects": [{"primitive": "cube", "transform": {"rotate": [30, 40, 0]}}]})");
  Result r = run("bench " + scene.string() + " --frames 3 --threads 2");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("frames      3 (after 1 warm-up)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("threads     2"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("triangles   12 submitted, 0 culled in clusters, 6 rasterized"),
            std::string::npos)
      << r.out;  // 3 faces culled
  EXPECT_NE(r.out.find("median      "), std::string::npos);
  EXPECT_NE(r.out.find("stages      shadows "), std::string::npos) << r.out;
  EXPECT_EQ(run("bench " + scene.string() + " --frames 0").status, 2);
}

TEST(Cli, AovShadowmapWritesEachLightsDepthMap) {
  fs::path scene = write("shadowed.json", R"({"image": {"width": 64, "height": 48},
    "lights": [{"type": "directional", "direction": [-1, -1, -1], "shadow": {"resolution": 128}},
               {"type": "point", "position": [0, 3, 0]},
               {"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0], "shadow": {"resolution": 64}}],
    "objects": [{"primitive": "plane", "size": 4}, {"primitive": "cube", "transform": {"translate": [0, 0.5, 0]}}]})");
  fs::path out = dir() / "shadowed.png";
  fs::remove(dir() / "shadowed.shadowmap.0.png");
  Result r = run("render " + scene.string() + " -o " + out.string() + " --aov shadowmap");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(illum::read_png(dir() / "shadowed.shadowmap.0.png").width, 128);
  EXPECT_EQ(illum::read_png(dir() / "shadowed.shadowmap.2.png").width, 64);
  EXPECT_FALSE(fs::exists(dir() / "shadowed.shadowmap.1.png"));  // the point light casts none
  EXPECT_EQ(run("render " + scene.string() + " -o " + out.string() + " --aov normals").status, 2);
}

std::string file_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(Cli, TheOutputsExtensionPicksItsFormat) {
  fs::path scene = write("formats.json", R"({"image": {"width": 64, "height": 48},
    "lights": [{"type": "directional", "direction": [-1, -1, -1], "shadow": {"resolution": 32}}],
    "objects": [{"primitive": "plane", "size": 4}, {"primitive": "sphere", "radius": 0.7}]})");
  fs::path png = dir() / "formats.png", jpg = dir() / "formats.jpg", jpeg = dir() / "formats.JPEG";
  ASSERT_EQ(run("render " + scene.string() + " -o " + png.string()).status, 0);
  for (const fs::path& out : {jpg, jpeg}) {
    fs::remove(out);
    Result r = run("render " + scene.string() + " -o " + out.string());
    ASSERT_EQ(r.status, 0) << out << ": " << r.out;
    std::string bytes = file_bytes(out);
    ASSERT_GT(bytes.size(), 100u);
    EXPECT_EQ(bytes.substr(0, 3), "\xFF\xD8\xFF") << out;  // a JPEG's start of image
    // The first luminance quantizer of stb's table scaled to quality 95 is
    // 2 (it is 3 at the default 90): FF DB, a length of 2 bytes, then Pq/Tq.
    std::size_t dqt = bytes.find("\xFF\xDB");
    ASSERT_NE(dqt, std::string::npos);
    EXPECT_EQ(int(uint8_t(bytes[dqt + 5])), 2) << out;
  }
  // The same sRGB picture as the PNG, up to JPEG's loss.
  illum::Image8 a = illum::read_png(png), b = illum::read_png(jpg);
  ASSERT_EQ(b.width, 64);
  ASSERT_EQ(b.rgb.size(), a.rgb.size());
  double error = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) error += std::abs(int(a.rgb[i]) - int(b.rgb[i]));
  EXPECT_LT(error / double(a.rgb.size()), 2.0);
  // AOVs beside OUT take its extension and format.
  fs::remove(dir() / "formats.shadowmap.0.jpg");
  ASSERT_EQ(run("render " + scene.string() + " --aov shadowmap -o " + jpg.string()).status, 0);
  EXPECT_EQ(file_bytes(dir() / "formats.shadowmap.0.jpg").substr(0, 3), "\xFF\xD8\xFF");
}

TEST(Cli, AnUnknownOutputFormatIsRefusedBeforeAnythingElse) {
  fs::path scene = write("bmp.json", R"({"objects": [{"primitive": "cube"}]})");
  fs::path bmp = dir() / "out.bmp";
  std::ofstream(bmp) << "old";
  Result r = run("render " + scene.string() + " --aov shadowmap -o " + bmp.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "illum: " + bmp.string() +
                       ": unknown image format \".bmp\" (.png, .jpg, .jpeg, .exr)\n");
  EXPECT_TRUE(file_bytes(bmp) == "old");  // not replaced
  // Checked before the scene is read: a missing scene is not what it says.
  r = run("render /nonexistent.json -o " + (dir() / "out").string());
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(r.out, "illum: " + (dir() / "out").string() +
                       ": no extension to tell the image format by (.png, .jpg, .jpeg, .exr)\n");
  EXPECT_FALSE(fs::exists(dir() / "out"));
}

TEST(Cli, EveryGltfTestModelRendersOrFailsWithOneMessage) {
  // Every .gltf and .glb of Debian's assimp-testmodels: a picture, or one
  // line and exit status 1; never a crash or a hang (the timeout kills at 20 s).
  std::vector<fs::path> files;
  for (const char* folder : {"/usr/share/assimp/models/glTF2", "/usr/share/assimp/models/glTF"})
    for (const auto& e : fs::recursive_directory_iterator(folder))
      if (e.path().extension() == ".gltf" || e.path().extension() == ".glb")
        files.push_back(e.path());
  std::sort(files.begin(), files.end());
  ASSERT_GT(files.size(), 40u);
  int rendered = 0;
  for (const fs::path& f : files) {
    fs::path out = dir() / "gltf.png";
    fs::remove(out);
    Result r = run("render '" + f.string() + "' --width 64 --height 48 -o " + out.string());
    if (r.status == 0) {
      ++rendered;
      EXPECT_EQ(illum::read_png(out).width, 64) << f;
    } else {
      EXPECT_EQ(r.status, 1) << f << ": " << r.out;
      EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << f << ": " << r.out;
      EXPECT_EQ(r.out.rfind("illum: " + f.string() + ": ", 0), 0u) << r.out;
      EXPECT_FALSE(fs::exists(out)) << f;
    }
  }
  EXPECT_GE(rendered, 20);  // the well-formed models draw
}

TEST(Cli, GltfTexturedBoxShowsItsTexture) {
  fs::path out = dir() / "box_textured.png";
  Result r =
      run("render /usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb --width "
          "96 --height 72 -o " +
          out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  illum::Image8 img = illum::read_png(out);
  // The Cesium logo is green and blue on white: a textured face has both.
  int green = 0, blue = 0;
  for (std::size_t i = 0; i < img.rgb.size(); i += 3) {
    green += img.rgb[i + 1] > img.rgb[i] + 30 && img.rgb[i + 1] > img.rgb[i + 2];
    blue += img.rgb[i + 2] > img.rgb[i] + 30 && img.rgb[i + 2] > img.rgb[i + 1];
  }
  EXPECT_GT(green, 50);
  EXPECT_GT(blue, 50);
}

// `--stats` counts the scene: triangles, textures, and their memory as
// stored, 3 bytes a texel for 8-bit maps (colour as sRGB, bump as linear),
// mips included (a 512^2 map has 349,525 texels in 10 levels, 256^2
// 87,381), with 8 bytes of padding each. Times are printed, never checked.
TEST(Cli, StatsCountTrianglesTexturesAndTheirBytes) {
  illum::Image8 colour{512, 512, std::vector<uint8_t>(512 * 512 * 3)};
  for (std::size_t i = 0; i < colour.rgb.size(); ++i) colour.rgb[i] = uint8_t(i * 7 % 251);
  illum::Image8 bump{256, 256, std::vector<uint8_t>(256 * 256 * 3, 128)};
  illum::write_png(dir() / "stats_colour.png", colour);
  illum::write_png(dir() / "stats_bump.png", bump);
  write("stats.mtl", "newmtl m\nKd 1 1 1\nmap_Kd stats_colour.png\nmap_bump stats_bump.png\n");
  fs::path obj = write("stats.obj",
                       "mtllib stats.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\n"
                       "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\nusemtl m\n"
                       "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n");
  fs::path out = dir() / "stats.png";
  Result r = run("render " + obj.string() + " --width 64 --height 48 --threads 2 --stats -o " +
                 out.string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("triangles   2\n"), std::string::npos) << r.out;
  const double mib = double(3 * 349525 + 8 + 3 * 87381 + 8) / (1 << 20);  // 1.25
  char textures[64];
  std::snprintf(textures, sizeof textures, "textures    2, %.2f MiB", mib);
  EXPECT_NE(r.out.find(textures), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nload        "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nframe       "), std::string::npos) << r.out;
}

TEST(Cli, AStoppedRenderLeavesTheOldOutputOrTheWholeNewOne) {
  // A render stopped by a signal at any moment, before, while or after it
  // writes: the output is the old file or the complete new image, never a
  // part, and SIGTERM leaves no temporary behind (SIGKILL may leave the
  // hidden temporary, never a partial image).
  fs::path folder = dir() / "stopped";
  fs::remove_all(folder);
  fs::create_directories(folder);
  fs::path out = folder / "out.png";
  const std::string old_bytes = "the previous output";
  for (int signal : {SIGTERM, SIGKILL})
    for (int delay_ms : {0, 2, 5, 10, 20, 40, 80, 160, 320, 640, 1280, 4000}) {
      std::ofstream(out, std::ios::binary) << old_bytes;
      pid_t pid = fork();
      ASSERT_GE(pid, 0);
      if (pid == 0) {
        execl(ILLUM_BINARY, ILLUM_BINARY, "render", "--width", "1600", "--height", "1200",
              "--samples", "4", "-o", out.c_str(), static_cast<char*>(nullptr));
        _exit(127);
      }
      usleep(useconds_t(delay_ms) * 1000);
      kill(pid, signal);
      int status = 0;
      waitpid(pid, &status, 0);
      std::ifstream in(out, std::ios::binary);
      std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      if (bytes != old_bytes) {
        illum::Image8 image = illum::read_png(out);  // throws on a partial file
        EXPECT_EQ(image.width, 1600);
        EXPECT_EQ(image.height, 1200);
        EXPECT_EQ(image.rgb.size(), std::size_t(1600) * 1200 * 3);
      }
      for (const auto& e : fs::directory_iterator(folder)) {
        if (e.path() == out) continue;
        if (signal == SIGTERM)
          ADD_FAILURE() << "left behind: " << e.path() << " after " << delay_ms << " ms";
        fs::remove(e.path());
      }
    }
}

TEST(Cli, ViewWithoutADisplayRefusesInsteadOfDrawingNowhere) {
  // Without a display SDL falls back to its offscreen driver (or the dummy
  // one, when asked), where the viewer would wait forever for a window no one
  // sees: the timeout's 124 is that failure.
  const std::string no_display = "env -u DISPLAY -u WAYLAND_DISPLAY -u SDL_VIDEODRIVER";
  Result r = run("view --threads 1", no_display, 10);
  EXPECT_EQ(r.status, 3);
  EXPECT_EQ(r.out,
            "illum: cannot open a window: no display (DISPLAY and WAYLAND_DISPLAY are not set)\n");
  for (const char* driver : {"dummy", "offscreen"}) {
    r = run("view --threads 1", no_display + " SDL_VIDEODRIVER=" + driver, 10);
    EXPECT_EQ(r.status, 3) << driver;
    EXPECT_EQ(r.out, "illum: cannot open a window: no display (SDL's video driver \"" +
                         std::string(driver) + "\" draws nowhere)\n");
  }
}

TEST(Cli, GalleryWritesEveryPlateAndAnIndex) {
  fs::path folder = dir() / "gallery";
  fs::remove_all(folder);
  // Nineteen plates take over 20 s under ThreadSanitizer on two cores: the
  // watchdog guards against a hang, so it gets room.
  Result r = run("gallery -o " + folder.string(), "", 240);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out, "");  // no progress bar when stderr is not a terminal
  std::ifstream in(folder / "index.html");
  std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  int plates = 0;
  for (const auto& e : fs::directory_iterator(folder)) {
    if (e.path().extension() != ".png") continue;
    ++plates;
    EXPECT_NE(html.find("src=\"" + e.path().filename().string() + "\""), std::string::npos)
        << e.path();
    illum::Image8 image = illum::read_png(e.path());
    // The title is dark ink on the light paper of the top strip.
    int ink = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < image.width; ++x) ink += image.at(x, y)[0] < 100;
    EXPECT_GT(ink, 100) << e.path();
  }
  EXPECT_EQ(plates, 20);  // the lecture's 14 and the additions' 6
  EXPECT_NE(html.find("T-vertices"), std::string::npos);
  EXPECT_NE(html.find("alpha_mode blend"), std::string::npos);
  EXPECT_NE(html.find("term by term"), std::string::npos);
}

TEST(Cli, EnvironmentLightsAModelAndAMissingMapIsNamed) {
  const fs::path plain = dir() / "env_plain.png", sky = dir() / "env_sky.png";
  const std::string model = "render /usr/share/assimp/models/OBJ/box.obj --width 64 --height 48 ";
  ASSERT_EQ(run(model + "-o " + plain.string()).status, 0);
  Result r = run(model + "--environment sky -o " + sky.string());
  ASSERT_EQ(r.status, 0) << r.out;
  // The sky is the background, and it lights the box: every pixel changes.
  const illum::Image8 a = illum::read_png(plain), b = illum::read_png(sky);
  int changed = 0;
  for (std::size_t i = 0; i < a.rgb.size(); i += 3) changed += a.rgb[i + 2] != b.rgb[i + 2];
  EXPECT_GT(changed, int(a.rgb.size() / 3) * 9 / 10);
  // `none` takes a scene's own environment away.
  const fs::path scene = write("env_scene.json", R"({"image": {"width": 40, "height": 30},
    "environment": {"color": [0.5, 0.5, 0.5]},
    "objects": [{"primitive": "sphere"}]})");
  const fs::path none = dir() / "env_none.png", own = dir() / "env_own.png";
  ASSERT_EQ(run("render " + scene.string() + " -o " + own.string()).status, 0);
  ASSERT_EQ(run("render " + scene.string() + " --environment none -o " + none.string()).status, 0);
  EXPECT_EQ(illum::read_png(none).at(0, 0)[0], 0);  // the black background again
  EXPECT_GT(illum::read_png(own).at(0, 0)[0], 100);
  // A map that is not there: one line naming it, exit 1, no output.
  const fs::path out = dir() / "env_missing.png";
  fs::remove(out);
  r = run(model + "--environment no_such_map.hdr -o " + out.string());
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("no_such_map.hdr"), std::string::npos) << r.out;
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_FALSE(fs::exists(out));
}
