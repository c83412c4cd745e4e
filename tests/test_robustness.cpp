// Hostile and broken input: real bad files others wrote (Debian's
// assimp-testmodels), a corpus made here (truncations, huge declared sizes,
// deep nesting, non-finite numbers, binary garbage), and the inputs the
// fuzzers once failed on (fuzz/regressions). Each must end in one InputError
// that names the file, or in a scene that renders to finite pixels.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>

#include "illum/error.h"
#include "illum/render.h"
#include "illum/scene_loader.h"
#include "illum/texture.h"
#include "scene/gltf_loader.h"
#include "scene/obj_loader.h"
#include "test_support.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

const fs::path kModels = ILLUM_ASSIMP_MODELS;

fs::path corpus_dir() {
  fs::path d = test::output_dir() / "robustness";
  fs::create_directories(d);
  return d;
}

fs::path write_file(const std::string& name, const std::string& bytes) {
  fs::path p = corpus_dir() / name;
  std::ofstream(p, std::ios::binary) << bytes;
  return p;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

enum class Outcome { error, rendered };

// Loads with `load` and renders a thumbnail of what loads. An error must be
// one line that starts with `name`; a render must be finite.
Outcome check(const std::string& name, const std::function<Scene()>& load) {
  Scene scene;
  try {
    scene = load();
  } catch (const InputError& e) {
    std::string what = e.what();
    EXPECT_EQ(what.rfind(name, 0), 0u) << "message does not name " << name << ": " << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return Outcome::error;
  }
  scene.image.width = 24;
  scene.image.height = 16;
  scene.image.samples = 1;
  LinearImage image = test::render(scene, 1);
  for (const Rgb& p : image.pixels) EXPECT_TRUE(is_finite(p)) << name;
  return Outcome::rendered;
}

Outcome check_model(const fs::path& path) {
  return check(path.string(), [&] { return model_scene(path); });
}

Outcome check_scene_text(const std::string& name, const std::string& text) {
  return check(name, [&] { return parse_scene(text, name, corpus_dir()); });
}

TEST(BadFiles, AssimpsBrokenModelsFailWithOneMessage) {
  struct Case {
    const char* file;
    const char* message;  // part of the expected message
  };
  const Case cases[] = {
      {"invalid/empty.obj", "has no faces"},
      {"invalid/malformed.obj", "line 28"},
      {"invalid/OutOfMemory.off", "unsupported format .off"},
      {"glTF2/IndexOutOfRange/IndexOutOfRange.gltf", "out of range"},
      {"glTF2/IndexOutOfRange/AllIndicesOutOfRange.gltf", "out of range"},
      {"glTF2/BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb", "is not finite"},
      {"glTF2/MissingBin/BoxTextured.gltf", "not found"},
      {"glTF2/SchemaFailures/sceneWrongType.gltf", "not found"},
      {"glTF2/TestNoRootNode/SceneWithoutNodes.gltf", "no triangles"},
      {"glTF2/RecursiveNodes/RecursiveNodes.gltf", "cycle"},
      {"glTF2/wrongTypes/badArray.gltf", "no triangles"},
  };
  for (const Case& c : cases) {
    fs::path path = kModels / c.file;
    ASSERT_TRUE(fs::exists(path)) << path;
    std::string message = test::input_error_of([&] { model_scene(path); });
    if (message.empty() && path.extension() == ".off")
      message = test::input_error_of([&] {
        parse_scene(R"({"objects": [{"mesh": ")" + path.string() + R"("}]})", "s.json", "/");
      });
    EXPECT_NE(message.find(c.message), std::string::npos) << c.file << ": " << message;
    if (path.extension() != ".off") {
      EXPECT_EQ(check_model(path), Outcome::error) << c.file;
    }
  }
}

TEST(BadFiles, LenientCasesRenderSensibly) {
  // Zero normals are replaced by the faces' average; tinygltf reads the
  // wrongly typed values it can; tinyobj skips what it cannot parse.
  for (const char* file :
       {"glTF2/BoxBadNormals-glTF-Binary/BoxBadNormals.glb", "glTF2/wrongTypes/badNumber.gltf",
        "glTF2/wrongTypes/badString.gltf", "invalid/malformed2.obj"})
    EXPECT_EQ(check_model(kModels / file), Outcome::rendered) << file;
}

TEST(BadFiles, TruncatedFilesOfEveryFormat) {
  const fs::path sources[] = {
      kModels / "OBJ/box.obj",
      kModels / "glTF2/BoxTextured-glTF-Binary/BoxTextured.glb",
      kModels / "glTF2/BoxTextured-glTF-Embedded/BoxTextured.gltf",
      fs::path(ILLUM_CONFORMANCE_SCENES) / "spot.json",
  };
  for (const fs::path& source : sources) {
    std::string bytes = read_file(source);
    ASSERT_FALSE(bytes.empty()) << source;
    for (double fraction : {0.0, 0.01, 0.1, 0.33, 0.5, 0.77, 0.9, 0.97}) {
      std::string name = "truncated" + source.extension().string();
      fs::path path =
          write_file(name, bytes.substr(0, std::size_t(double(bytes.size()) * fraction)));
      if (source.extension() == ".json") {
        EXPECT_EQ(check_scene_text(path.string(), read_file(path)), Outcome::error)
            << fraction << ": " << read_file(path);
      } else {
        check_model(path);  // an error or a render; the checks are inside
      }
    }
  }
  // Images, cut short: stb_image reports them.
  std::string png = read_file(fs::path(ILLUM_CONFORMANCE_SCENES) / "textures/pattern.png");
  for (std::size_t n : {std::size_t(0), std::size_t(8), std::size_t(33), png.size() / 2}) {
    std::string cut = png.substr(0, n);
    std::string message = test::input_error_of([&] {
      load_texture_from_memory(reinterpret_cast<const unsigned char*>(cut.data()), cut.size(),
                               "cut.png", true);
    });
    EXPECT_EQ(message.rfind("cut.png: ", 0), 0u) << n << ": " << message;
  }
}

// A PNG signature and an IHDR chunk declaring width x height (CRC included).
std::string png_header(uint32_t width, uint32_t height) {
  auto be32 = [](uint32_t v) {
    return std::string{char(v >> 24), char(v >> 16 & 255), char(v >> 8 & 255), char(v & 255)};
  };
  std::string chunk = "IHDR" + be32(width) + be32(height) + std::string("\x08\x02\x00\x00\x00", 5);
  uint32_t crc = 0xffffffffu;  // CRC-32 as PNG (ISO 3309) defines it
  for (unsigned char c : chunk) {
    crc ^= c;
    for (int k = 0; k < 8; ++k) crc = crc & 1 ? 0xedb88320u ^ (crc >> 1) : crc >> 1;
  }
  return std::string("\x89PNG\r\n\x1a\n", 8) + be32(13) + chunk + be32(~crc);
}

TEST(BadFiles, HugeDeclaredSizesAreRefusedBeforeAllocating) {
  // 17000 x 17000 passes stb_image's own bound and meets illum's; 100000 x
  // 100000 stb_image refuses itself.
  std::string message;
  for (uint32_t side : {17000u, 100000u}) {
    std::string png = png_header(side, side);
    message = test::input_error_of([&] {
      load_texture_from_memory(reinterpret_cast<const unsigned char*>(png.data()), png.size(),
                               "huge.png", true);
    });
    EXPECT_EQ(message.rfind("huge.png: ", 0), 0u) << message;
    if (side == 17000) {
      EXPECT_NE(message.find("16384"), std::string::npos) << message;
    }
  }

  // glTF accessors that claim far more elements than their buffer holds,
  // or than any bufferless accessor may.
  const std::string buffer =
      R"("buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)"
      R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
         "bufferViews": [{"buffer": 0, "byteLength": 36}],)";
  auto gltf = [&](const std::string& accessor) {
    return R"({"asset": {"version": "2.0"}, )" + buffer + R"( "accessors": [)" + accessor +
           R"(], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
              "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
  };
  for (const std::string& accessor :
       {std::string(R"({"bufferView": 0, "componentType": 5126, "count": 1099511627776,
                        "type": "VEC3"})"),
        std::string(R"({"bufferView": 0, "componentType": 5126, "count": 18446744073709551615,
                        "type": "VEC3"})"),
        std::string(R"({"componentType": 5126, "count": 1099511627776, "type": "VEC3"})")}) {
    fs::path path = write_file("huge.gltf", gltf(accessor));
    EXPECT_EQ(check_model(path), Outcome::error) << accessor;
  }

  // A scene whose primitives would exceed the triangle limit is refused
  // before the mesh is made (this one would take gigabytes).
  LoadLimits limits;
  limits.max_triangles = 1000000;
  message = test::input_error_of([&] {
    parse_scene(R"({"objects": [{"primitive": "sphere", "segments": 4096, "rings": 4096}]})",
                "big.json", ".", limits);
  });
  EXPECT_EQ(message,
            "big.json: objects[0]: the scene has more than 1000000 triangles "
            "(the limit; see --max-triangles)");
  // Instances of one model count each time: 2 x 12 triangles against 20.
  limits.max_triangles = 20;
  message = test::input_error_of([&] {
    parse_scene(R"({"objects": [{"primitive": "cube"}, {"primitive": "cube"}]})", "two.json", ".",
                limits);
  });
  EXPECT_NE(message.find("objects[1]: the scene has more than 20 triangles"), std::string::npos)
      << message;
}

using CliResult = test::CommandResult;  // status -1: killed (a crash or the timeout)

// The command line under `timeout`: what could hang or crash here must not
// take the test binary with it.
CliResult run_cli(const std::string& args, int seconds = 20, const std::string& input = "") {
  return test::run_command((input.empty() ? "" : input + " | ") + "timeout " +
                           std::to_string(seconds) + " " + std::string(ILLUM_BINARY) + " " + args +
                           " 2>&1");
}

// A one-triangle glTF; `extras` is put in its asset object.
std::string triangle_gltf(const std::string& extras = "null") {
  return R"({"asset": {"version": "2.0", "extras": )" + extras +
         R"(},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)"
         R"(AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
}

// The binary container around `json` (no BIN chunk: the buffer is a data URI).
std::string glb_of(std::string json) {
  json.resize((json.size() + 3) / 4 * 4, ' ');
  auto u32 = [](std::size_t v) {
    std::string s(4, '\0');
    for (int i = 0; i < 4; ++i) s[std::size_t(i)] = char((v >> (8 * i)) & 0xff);
    return s;
  };
  return "glTF" + u32(2) + u32(20 + json.size()) + u32(json.size()) + "JSON" + json;
}

TEST(BadFiles, DeeplyNestedGltfIsRefusedBeforeParsing) {
  std::string deep = std::string(20000, '[') + std::string(20000, ']');
  fs::path gltf = write_file("deep.gltf", triangle_gltf(deep));
  fs::path glb = write_file("deep.glb", glb_of(triangle_gltf(deep)));
  fs::path scene = write_file("deep-mesh.json", R"({"objects": [{"mesh": "deep.glb"}]})");
  fs::path out = corpus_dir() / "deep.png";
  fs::remove(out);
  const std::string reason = ": line 1, column 102: nested deeper than 64 levels\n";
  const std::string to = " -o " + out.string();
  for (const std::string& command : {"render " + gltf.string() + to, "render " + glb.string() + to,
                                     "render " + scene.string() + to, "view " + gltf.string()}) {
    CliResult r = run_cli(command);
    EXPECT_EQ(r.status, 1) << command << ": " << r.out;
    EXPECT_FALSE(fs::exists(out)) << command;
  }
  EXPECT_EQ(run_cli("render " + gltf.string() + " -o " + out.string()).out,
            "illum: " + gltf.string() + reason);
  EXPECT_EQ(run_cli("render " + glb.string() + " -o " + out.string()).out,
            "illum: " + glb.string() + reason);
  // Under the limit, the same file loads.
  std::string shallow = std::string(60, '[') + std::string(60, ']');
  EXPECT_EQ(check_model(write_file("shallow.gltf", triangle_gltf(shallow))), Outcome::rendered);
  EXPECT_EQ(check_model(write_file("shallow.glb", glb_of(triangle_gltf(shallow)))),
            Outcome::rendered);
}

// `levels` nodes, each drawing the triangle and naming the next twice as its
// children: 2^levels - 1 instances from a file of a kilobyte.
std::string doubling_gltf(int levels) {
  std::string nodes;
  for (int i = 0; i < levels; ++i) {
    nodes += (i ? ", " : "") + std::string(R"({"mesh": 0)");
    if (i + 1 < levels)
      nodes += R"(, "children": [)" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]";
    nodes += "}";
  }
  std::string text = triangle_gltf();
  std::size_t at = text.find(R"("nodes": [{"mesh": 0}])");
  return text.replace(at, std::string(R"("nodes": [{"mesh": 0}])").size(),
                      R"("nodes": [)" + nodes + "]");
}

TEST(BadFiles, InstancingExplosionIsRefusedBeforeInstantiating) {
  fs::path out = corpus_dir() / "explosion.png";
  fs::remove(out);
  fs::path gltf = write_file("explosion.gltf", doubling_gltf(24));
  // Instantiated, the 2^23 instances ran past 200 s and 18 GB: run_cli's
  // 20 s watchdog would kill it (status -1). No test here times anything.
  CliResult r = run_cli("render " + gltf.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.out, "illum: " + gltf.string() +
                       ": nodes[3]: the node hierarchy makes more than 1048576 instances\n");
  EXPECT_FALSE(fs::exists(out));
  // Instances count their triangles against the limit: 1023 of them here.
  fs::path small = write_file("doubling.gltf", doubling_gltf(10));
  r = run_cli("render " + small.string() + " --max-triangles 1000 -o " + out.string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.out, "illum: " + small.string() +
                       ": nodes[0]: the model has more than 1000 triangles over its instances "
                       "(the limit; see --max-triangles)\n");
  EXPECT_FALSE(fs::exists(out));
  r = run_cli("render " + small.string() + " --max-triangles 1023 -o " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  // In a scene, the model gets what the scene's other objects leave.
  fs::path scene = write_file("doubling.json", R"({"objects": [{"primitive": "cube"},
                                                              {"mesh": "doubling.gltf"}]})");
  r = run_cli("render " + scene.string() + " --max-triangles 1030 -o " + out.string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("doubling.gltf: nodes[0]: the model has more than 1018 triangles"),
            std::string::npos)
      << r.out;
}

TEST(BadFiles, PrimitivesAreCountedBeforeAnyIsGenerated) {
  // Three spheres of 8.4 million triangles against a limit two of them meet:
  // the third must be refused before the first two are made.
  LoadLimits limits;
  limits.max_triangles = 2 * 2 * 2048 * 2048;
  std::string sphere = R"({"primitive": "sphere", "segments": 2048, "rings": 2048})";
  std::string text = R"({"objects": [)" + sphere + ", " + sphere + ", " + sphere + "]}";
  EXPECT_EQ(test::input_error_of([&] { parse_scene(text, "s.json", ".", limits); }),
            "s.json: objects[2]: the scene has more than 16777216 triangles "
            "(the limit; see --max-triangles)");
  // Five 4096 x 4096 spheres over the default limit: generated one by one
  // before the count, they took 3.7 GB and 31 s, past run_cli's 20 s
  // watchdog; counted first, they are refused at once.
  const std::string big = R"({"primitive": "sphere", "segments": 4096, "rings": 4096})";
  fs::path scene = write_file("five-spheres.json", R"({"objects": [)" + big + ", " + big + ", " +
                                                       big + ", " + big + ", " + big + "]}");
  fs::path out = corpus_dir() / "five-spheres.png";
  CliResult r = run_cli("render " + scene.string() + " -o " + out.string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("objects[4]: the scene has more than 134217728 triangles"),
            std::string::npos)
      << r.out;
}

// A folder of its own for the FIFOs: nothing else there may be a FIFO by
// mistake, and no writer ever opens them (opening one to read would wait).
fs::path fifo_dir() {
  fs::path d = corpus_dir() / "fifo";
  fs::remove_all(d);
  fs::create_directories(d);
  for (const char* name : {"scene.json", "texture.png", "library.mtl", "buffer.bin", "image.png"})
    EXPECT_EQ(mkfifo((d / name).c_str(), 0600), 0) << name;
  return d;
}

TEST(BadFiles, FifosAndDevicesAreRefusedWithoutReading) {
  fs::path d = fifo_dir();
  fs::path out = d / "out.png";
  auto write_in = [&](const std::string& name, const std::string& text) {
    std::ofstream(d / name, std::ios::binary) << text;
    return d / name;
  };
  fs::path textured = write_in("textured.json", R"({"materials": {"m": {"texture": "texture.png"}},
    "objects": [{"primitive": "cube", "material": "m"}]})");
  fs::path obj =
      write_in("fifo-mtl.obj", "mtllib library.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  fs::path zero_mtl =
      write_in("zero-mtl.obj", "mtllib /dev/zero\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  std::string gltf = triangle_gltf();
  std::size_t uri = gltf.find("data:");
  fs::path buffer = write_in("fifo-buffer.gltf",
                             gltf.substr(0, uri) + "buffer.bin" + gltf.substr(gltf.find('"', uri)));
  std::string with_image = triangle_gltf();
  with_image.replace(with_image.find(R"("meshes")"), 0,
                     R"("images": [{"uri": "image.png"}], "textures": [{"source": 0}],
                        "materials": [{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}],)");
  with_image.replace(with_image.find(R"("attributes")"), 0, R"("material": 0, )");
  fs::path image = write_in("fifo-image.gltf", with_image);
  const std::string fifo = ": not a regular file (a FIFO)";
  const std::string device = ": not a regular file (a device)";
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {d / "scene.json", (d / "scene.json").string() + fifo},
      {textured,
       textured.string() + ": materials.m.texture: " + (d / "texture.png").string() + fifo},
      {obj, obj.string() + ": material library 'library.mtl'" + fifo},
      {zero_mtl, zero_mtl.string() + ": material library '/dev/zero'" + device},
      {buffer, (d / "buffer.bin").string() + " :" + fifo.substr(1)},
      {image, image.string() +
                  ": materials[0].baseColorTexture: image 0 has no data: File read "
                  "error : " +
                  (d / "image.png").string() + " :" + fifo.substr(1)},
      {"/dev/zero", "/dev/zero" + device},
  };
  for (const auto& [input, message] : cases) {
    // A read that waited would be killed by the watchdog (status -1).
    CliResult r = run_cli("render " + input.string() + " -o " + out.string(), 20);
    EXPECT_EQ(r.status, 1) << input << ": " << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << input << ": " << r.out;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
    EXPECT_FALSE(fs::exists(out)) << input;
  }
}

TEST(BadFiles, EndlessInputIsCutAtItsLimitWhileReading) {
  // A pipe as the scene is allowed (/dev/stdin, <(...)), but read only up to
  // the 64 MiB a scene may have.
  CliResult r = run_cli("render /dev/stdin -o " + (corpus_dir() / "endless.png").string(), 20,
                        "cat /dev/zero");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_EQ(r.out, "illum: /dev/stdin: larger than 64 MiB\n");
  // A pipe that ends is read as the scene it holds.
  r = run_cli("render /dev/stdin -o " + (corpus_dir() / "piped.png").string(), 10,
              R"(echo '{"image": {"width": 8, "height": 8}, "objects": [{"primitive": "cube"}]}')");
  EXPECT_EQ(r.status, 0) << r.out;
  // The device itself is refused before anything is read.
  r = run_cli("render /dev/stdin -o " + (corpus_dir() / "endless.png").string() + " < /dev/zero",
              10);
  EXPECT_EQ(r.out, "illum: /dev/stdin: not a regular file (a device)\n");
}

TEST(BadFiles, DeepNestingIsRefusedWithItsPosition) {
  std::string deep(100000, '[');
  EXPECT_EQ(test::input_error_of([&] { parse_scene(deep, "deep.json", "."); }),
            "deep.json: line 1, column 65: nested deeper than 64 levels");
  // Brackets inside strings do not count.
  std::string quoted = R"({"objects": [], "format": "illum/1", "x": ")" + deep + R"("})";
  EXPECT_EQ(test::input_error_of([&] { parse_scene(quoted, "q.json", "."); }),
            "q.json: x: unknown key");
}

TEST(BadFiles, NonFiniteNumbersAreRefused) {
  EXPECT_EQ(check_scene_text("nan.json", R"({"objects": [{"primitive": "cube",
              "transform": {"scale": NaN}}]})"),
            Outcome::error);
  EXPECT_NE(test::input_error_of([] {
              parse_scene(R"({"ambient": [1e999, 0, 0], "objects": []})", "inf.json", ".");
            }).find("inf.json: line 1"),
            std::string::npos);
  // A glTF buffer with a NaN position (0x7fc00000).
  const std::string gltf = R"({"asset": {"version": "2.0"},
    "buffers": [{"byteLength": 36, "uri": "data:application/octet-stream;base64,)"
                           R"(AADAfwAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}],
    "bufferViews": [{"buffer": 0, "byteLength": 36}],
    "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
    "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    "nodes": [{"mesh": 0}], "scenes": [{"nodes": [0]}]})";
  fs::path path = write_file("nan.gltf", gltf);
  std::string message = test::input_error_of([&] { model_scene(path); });
  EXPECT_NE(message.find("POSITION: element 0 is not finite"), std::string::npos) << message;
  // OBJ: non-finite vertices are refused with their number.
  fs::path obj = write_file("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n");
  EXPECT_EQ(check_model(obj), Outcome::error);
}

TEST(BadFiles, BinaryGarbageInEveryLoader) {
  uint64_t state = 0x9e3779b97f4a7c15ull;
  auto garbage = [&](std::size_t n) {
    std::string s(n, '\0');
    for (char& c : s) {
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      c = char(state >> 56);
    }
    return s;
  };
  for (int i = 0; i < 16; ++i) {
    std::string bytes = garbage(std::size_t(1) << (i % 12 + 2));
    EXPECT_EQ(check_scene_text("garbage.json", bytes), Outcome::error) << i;
    check_model(write_file("garbage.obj", bytes));
    EXPECT_EQ(check_model(write_file("garbage.gltf", bytes)), Outcome::error) << i;
    EXPECT_EQ(check_model(write_file("garbage.glb", "glTF" + bytes)), Outcome::error) << i;
    std::string message = test::input_error_of([&] {
      load_texture_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(),
                               "garbage.png", true);
    });
    EXPECT_EQ(message.rfind("garbage.png: ", 0), 0u) << message;
  }
}

TEST(BadFiles, FuzzerRegressionInputs) {
  // Every input in fuzz/regressions/<target>/ runs through its loader as
  // the fuzz target does, here under the test build's sanitizers.
  const fs::path root = ILLUM_FUZZ_REGRESSIONS;
  std::size_t count = 0;
  for (const char* target : {"scene", "obj", "gltf", "image"}) {
    if (!fs::exists(root / target)) continue;
    for (const auto& entry : fs::directory_iterator(root / target)) {
      if (entry.path().filename() == ".gitkeep") continue;
      std::string bytes = read_file(entry.path());
      ++count;
      if (target == std::string("scene")) {
        check_scene_text("regression.json", bytes);
      } else if (target == std::string("obj")) {
        std::size_t split = bytes.find("\n#MTL\n");
        write_file("fuzz.mtl", split == std::string::npos ? "" : bytes.substr(split + 6));
        check_model(write_file("regression.obj", bytes.substr(0, split)));
      } else if (target == std::string("gltf")) {
        bool binary = bytes.rfind("glTF", 0) == 0;
        check_model(write_file(binary ? "regression.glb" : "regression.gltf", bytes));
      } else {
        test::input_error_of([&] {
          load_texture_from_memory(reinterpret_cast<const unsigned char*>(bytes.data()),
                                   bytes.size(), "regression.png", true);
        });
      }
    }
  }
  RecordProperty("inputs", int(count));
}

}  // namespace
}  // namespace illum
