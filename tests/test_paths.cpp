// What a scene may reach and ask for, for servers that render files
// strangers upload (issue 23): --confine keeps every file a scene names
// inside one folder; NUL bytes and empty names are refused; messages cut
// and escape what they echo; a memory budget refuses, before allocating,
// what a frame could not get.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/message_text.h"
#include "illum/error.h"
#include "illum/image.h"
#include "illum/scene_loader.h"
#include "illum/texture.h"
#include "render/memory_estimate.h"
#include "test_support.h"
#include "vertex/vertex_stage.h"

namespace illum {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test: outside/ holds what a confined scene must not
// reach, inside/ the folder given to --confine.
fs::path fresh_dir(const std::string& name) {
  fs::path d = test::output_dir() / "paths" / name;
  fs::remove_all(d);
  fs::create_directories(d / "inside");
  fs::create_directories(d / "outside");
  return d;
}

void write(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// A w x h PNG of one grey, encoded by illum.
std::string png(int w, int h) {
  Image8 image;
  image.width = w;
  image.height = h;
  image.rgb.assign(std::size_t(w) * std::size_t(h) * 3, 128);
  std::vector<uint8_t> bytes = png_bytes(image);
  return {bytes.begin(), bytes.end()};
}

test::CommandResult run_cli(const std::string& args) {
  return test::run_command("timeout 20 " + std::string(ILLUM_BINARY) + " " + args + " 2>&1");
}

std::string textured_scene(const std::string& texture) {
  return R"({"materials": {"m": {"texture": ")" + texture +
         R"("}}, "objects": [{"primitive": "cube", "material": "m"}]})";
}

const std::string kSmall = " --width 16 --height 16 ";

TEST(Paths, ConfineRefusesATextureThatClimbsOutWithDotDot) {
  fs::path d = fresh_dir("dotdot");
  write(d / "outside" / "secret.png", png(4, 4));
  write(d / "inside" / "scene.json", textured_scene("../outside/secret.png"));
  const std::string render = "render " + (d / "inside" / "scene.json").string() + kSmall + "-o " +
                             (d / "out.png").string();
  // By default a scene may name files anywhere.
  EXPECT_EQ(run_cli(render).status, 0);
  test::CommandResult r = run_cli(render + " --confine " + (d / "inside").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("materials.m.texture"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("../outside/secret.png\" is outside"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(--confine)"), std::string::npos) << r.out;
}

TEST(Paths, ConfineRefusesSymlinksThatPointOutside) {
  fs::path d = fresh_dir("symlink");
  write(d / "outside" / "secret.png", png(4, 4));
  fs::create_symlink(d / "outside" / "secret.png", d / "inside" / "innocent.png");
  write(d / "inside" / "scene.json", textured_scene("innocent.png"));
  test::CommandResult r =
      run_cli("render " + (d / "inside" / "scene.json").string() + kSmall + "-o " +
              (d / "out.png").string() + " --confine " + (d / "inside").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("is outside"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("resolves to \"" + (d / "outside" / "secret.png").string()),
            std::string::npos)
      << r.out;

  // A symlinked folder, and the scene file itself through a link.
  fs::create_directory_symlink(d / "outside", d / "inside" / "assets");
  write(d / "outside" / "scene.json", textured_scene("secret.png"));
  fs::create_symlink(d / "outside" / "scene.json", d / "inside" / "linked.json");
  for (const char* scene : {"assets/scene.json", "linked.json"}) {
    r = run_cli("render " + (d / "inside" / scene).string() + kSmall + "-o " +
                (d / "out.png").string() + " --confine " + (d / "inside").string());
    EXPECT_EQ(r.status, 1) << scene << ": " << r.out;
    EXPECT_NE(r.out.find("is outside"), std::string::npos) << r.out;
  }
}

TEST(Paths, ConfineCoversModelsAndEveryFileTheyName) {
  fs::path d = fresh_dir("models");
  const fs::path in = d / "inside";
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write(d / "outside" / "lib.mtl", "newmtl m\nKd 1 0 0\n");
  write(d / "outside" / "model.obj", triangle);
  write(d / "outside" / "tex.png", png(4, 4));
  const float corners[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  write(d / "outside" / "buffer.bin", std::string(reinterpret_cast<const char*>(corners), 36));
  write(in / "mtl.obj", "mtllib ../outside/lib.mtl\nusemtl m\n" + triangle);
  write(in / "map.mtl", "newmtl m\nmap_Kd ../outside/tex.png\n");
  write(in / "map.obj", "mtllib map.mtl\nusemtl m\nvt 0 0\n" + triangle);
  write(in / "mesh.json", R"({"objects": [{"mesh": "../outside/model.obj"}]})");
  write(in / "buffer.gltf",
        R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "../outside/buffer.bin",
        "byteLength": 36}], "bufferViews": [{"buffer": 0, "byteLength": 36}],
        "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3"}],
        "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
        "nodes": [{"mesh": 0}]})");
  fs::create_symlink(d / "outside" / "model.obj", in / "linked.obj");
  for (const char* file : {"mtl.obj", "map.obj", "mesh.json", "buffer.gltf", "linked.obj"}) {
    const std::string render =
        "render " + (in / file).string() + kSmall + "-o " + (d / "out.png").string();
    EXPECT_EQ(run_cli(render).status, 0) << file;
    test::CommandResult r = run_cli(render + " --confine " + in.string());
    EXPECT_EQ(r.status, 1) << file << ": " << r.out;
    EXPECT_NE(r.out.find("is outside"), std::string::npos) << file << ": " << r.out;
  }
  // What stays inside renders.
  write(in / "tex.png", png(4, 4));
  write(in / "ok.json", textured_scene("tex.png"));
  test::CommandResult r = run_cli("render " + (in / "ok.json").string() + kSmall + "-o " +
                                  (d / "out.png").string() + " --confine " + in.string());
  EXPECT_EQ(r.status, 0) << r.out;
  // --confine needs a folder.
  EXPECT_EQ(run_cli("render " + (in / "ok.json").string() + " --confine " +
                    (in / "ok.json").string() + " -o " + (d / "out.png").string())
                .status,
            2);
}

TEST(Paths, EmptyFileNamesAreRefused) {
  for (const char* key : {"texture", "bump", "normal_map", "specular_map"}) {
    std::string scene = std::string(R"({"materials": {"m": {")") + key +
                        R"(": ""}}, "objects": [{"primitive": "cube", "material": "m"}]})";
    EXPECT_EQ(test::input_error_of([&] { test::scene_from(scene); }),
              std::string("test.json: materials.m.") + key + ": must name a file, not be empty");
  }
  EXPECT_EQ(test::input_error_of([] { test::scene_from(R"({"objects": [{"mesh": ""}]})"); }),
            "test.json: objects[0].mesh: must name a file, not be empty");
}

TEST(Paths, NulBytesInFileNamesAreRefused) {
  // JSON's \u0000: the system would open "a.png" and ignore the rest.
  EXPECT_EQ(test::input_error_of(
                [] { test::scene_from(textured_scene(R"(a.png\u0000../../etc/passwd)")); }),
            "test.json: materials.m.texture: holds a NUL byte (\\u0000)");
  EXPECT_EQ(test::input_error_of(
                [] { test::scene_from(R"({"objects": [{"mesh": "a.obj\u0000.png"}]})"); }),
            "test.json: objects[0].mesh: holds a NUL byte (\\u0000)");

  fs::path d = fresh_dir("nul");
  const std::string triangle = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  write(d / "lib.mtl", std::string("newmtl m\nmap_Kd a.png\0../../etc/passwd\n", 39));
  write(d / "mtl.obj", "mtllib lib.mtl\nusemtl m\n" + triangle);
  write(d / "obj.obj", std::string("mtllib a.mtl\0../b.mtl\n", 22) + triangle);
  EXPECT_EQ(test::input_error_of([&] { model_scene(d / "obj.obj"); }),
            (d / "obj.obj").string() + ": line 1: holds a NUL byte");
  EXPECT_EQ(test::input_error_of([&] { model_scene(d / "mtl.obj"); }),
            (d / "mtl.obj").string() + ": material library 'lib.mtl': line 2: holds a NUL byte");

  write(d / "nul.gltf", R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "b.bin\u0000x",
        "byteLength": 36}]})");
  write(d / "b.bin", std::string(36, '\0'));
  std::string message = test::input_error_of([&] { model_scene(d / "nul.gltf"); });
  EXPECT_EQ(message.rfind((d / "nul.gltf").string(), 0), 0u) << message;
  EXPECT_NE(message.find("holds a NUL byte"), std::string::npos) << message;
}

TEST(Paths, MessagesCutLongValuesAndEscapeBinaryBytes) {
  const std::string huge(1 << 20, 'x');
  std::string message = test::input_error_of([&] {
    test::scene_from(R"({"objects": [{"primitive": "cube", "material": ")" + huge + R"("}]})");
  });
  EXPECT_EQ(message, "test.json: objects[0].material: no material named \"" +
                         std::string(kMaxQuotedValue, 'x') + "...\" (1048576 characters)");

  // nlohmann echoes the bytes it read; here not UTF-8.
  message = test::input_error_of([] { test::scene_from("{\"a\": \"\xff\xfe\x01\"}"); });
  EXPECT_NE(message.find("\\xFF"), std::string::npos) << message;
  for (char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << message;

  // A file name with control bytes, an image that stb cannot read.
  fs::path d = fresh_dir("binary");
  const std::string name = "\x1b[31mred\x07.png";
  write(d / name, "\x89PNG\r\n\x1a\n\xff\xfe\x00garbage");
  message = test::input_error_of(
      [&] { parse_scene(textured_scene("\\u001b[31mred\\u0007.png"), "scene.json", d); });
  EXPECT_NE(message.find("\\x1B[31mred\\x07.png: cannot read image"), std::string::npos) << message;
  for (char c : message) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << message;

  // UTF-8 names stay readable.
  EXPECT_EQ(safe_message("caf\xc3\xa9.png: x"), "caf\xc3\xa9.png: x");
  EXPECT_EQ(safe_message(std::string("a\0b", 3)), "a\\x00b");
  EXPECT_EQ(quoted_value(std::string(101, 'y')),
            "\"" + std::string(100, 'y') + "...\" (101 characters)");
}

// A PNG of 1 x 1 whose header says 16384 x 16384: stb reads the size from
// the header; decoding would need gigabytes.
std::string huge_png_header() {
  std::string bytes = png(1, 1);
  const unsigned char side[4] = {0, 0, 0x40, 0};  // 16384, big-endian
  bytes.replace(16, 4, reinterpret_cast<const char*>(side), 4);
  bytes.replace(20, 4, reinterpret_cast<const char*>(side), 4);
  return bytes;
}

TEST(Paths, AnImageIsChargedToTheBudgetFromItsHeader) {
  fs::path d = fresh_dir("budget_image");
  write(d / "inside" / "huge.png", huge_png_header());
  write(d / "inside" / "scene.json", textured_scene("huge.png"));
  const std::string render = "render " + (d / "inside" / "scene.json").string() + kSmall + "-o " +
                             (d / "out.png").string();
  test::CommandResult r = run_cli(render + " --max-memory 1G");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("materials.m.texture: "), std::string::npos) << r.out;
  // stb's buffers (12 bytes a texel at most) and the pyramid of 3-byte
  // texels: 16384^2 * (12 + 3 * 4/3) bytes.
  EXPECT_NE(r.out.find("huge.png: a 16384 x 16384 texture needs 4.0 GiB"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("over the memory budget of 1.0 GiB (see --max-memory)"), std::string::npos)
      << r.out;
  // The default budget is 80% of the address-space limit, where that is the
  // smaller: 2 GiB here.
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizers reserve more address space than ulimit -v allows here";
#endif
  r = test::run_command("ulimit -v 2621440 && " + std::string(ILLUM_BINARY) + " " + render +
                        " 2>&1");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("over the memory budget of 2.0 GiB"), std::string::npos) << r.out;
}

TEST(Paths, ShadowMapsOfManyLightsAreRefusedByTheFrameEstimate) {
  fs::path d = fresh_dir("budget_lights");
  std::string lights;
  for (int i = 0; i < 10000; ++i)
    lights += std::string(i ? "," : "") +
              R"({"type": "spot", "position": [0, 3, 0], "direction": [0, -1, 0],
                  "cutoff": 30, "shadow": {}})";
  write(d / "scene.json",
        R"({"lights": [)" + lights + R"(], "objects": [{"primitive": "plane", "size": 4}]})");
  test::CommandResult r = run_cli("render " + (d / "scene.json").string() + kSmall +
                                  "--max-memory 16G -o " + (d / "out.png").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("the frame (meshes "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("shadow maps 312.5 GiB for 10000 lights"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("over the memory budget of 16.0 GiB"), std::string::npos) << r.out;
}

// Each map a material may hold adds its image's pyramid to the frame's
// estimate once, however many maps share it; vertex colours, like a second
// uv set, keep an extra stream of varyings per vertex.
TEST(Paths, TheFrameEstimateCountsEveryMapAndVertexStream) {
  Scene scene = test::scene_from(R"({"materials": {"m": {}},
    "objects": [{"primitive": "plane", "material": "m"}]})");
  Material& m = scene.materials.back();
  auto estimate = [&] { return estimate_frame_memory(scene, 64, 48, 1, ShadingModel::phong); };
  auto texture = [](int side) {
    return std::make_shared<Texture>(side, side, std::vector<Rgb>(std::size_t(side * side)));
  };
  std::uint64_t before = estimate().textures;
  int side = 4;
  for (TextureMap* map :
       {&m.texture, &m.bump, &m.normal_map, &m.specular_map, &m.metallic_roughness, &m.emission_map,
        &m.occlusion_map, &m.opacity_map}) {
    map->image = texture(side);
    const std::uint64_t bytes = map->image->byte_size();
    EXPECT_EQ(estimate().textures, before + bytes) << "map of side " << side;
    before += bytes;
    side *= 2;
  }
  m.occlusion_map.image = m.emission_map.image;  // shared: once
  EXPECT_LT(estimate().textures, before);

  const FrameMemoryEstimate plain = estimate();
  auto mesh = std::make_shared<Mesh>(*scene.instances[0].mesh);
  mesh->colors.assign(mesh->positions.size(), Rgb{1, 0, 0});
  scene.instances[0].mesh = mesh;
  const FrameMemoryEstimate coloured = estimate();
  EXPECT_EQ(coloured.meshes - plain.meshes, mesh->positions.size() * sizeof(Rgb));
  EXPECT_EQ(coloured.geometry - plain.geometry, mesh->positions.size() * sizeof(ExtraVaryings));
}

TEST(Paths, MaxMemoryTakesBytesWithSuffixes) {
  fs::path d = fresh_dir("budget_flag");
  write(d / "scene.json", R"({"objects": [{"primitive": "sphere", "segments": 4096,
                              "rings": 4096}]})");
  const std::string render =
      "render " + (d / "scene.json").string() + kSmall + "-o " + (d / "out.png").string();
  // 2^25 triangles: refused before any is generated.
  test::CommandResult r = run_cli(render + " --max-memory 512M");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("objects[0]: the sphere's mesh needs"), std::string::npos) << r.out;
  for (const char* bad : {"12Q", "-1", "0", "G", "99999999999999999999"}) {
    r = run_cli(render + " --max-memory " + bad);
    EXPECT_EQ(r.status, 2) << bad << ": " << r.out;
    EXPECT_NE(r.out.find("--max-memory"), std::string::npos) << r.out;
  }
  write(d / "small.json", R"({"objects": [{"primitive": "cube"}]})");
  for (const char* good : {"4G", "512m", "100000000", "1T"})
    EXPECT_EQ(run_cli("render " + (d / "small.json").string() + kSmall + "-o " +
                      (d / "out.png").string() + " --max-memory " + good)
                  .status,
              0)
        << good;
}

TEST(Paths, ModelMeshesAreChargedBeforeTheyAreMade) {
  fs::path d = fresh_dir("budget_models");
  // 16 levels of nodes naming their child twice: 2^16 instances of a mesh
  // of 1000 triangles (zeros: an accessor without a buffer), 2^26 in all,
  // under the triangle limit; baked, they would take gigabytes.
  std::string nodes;
  for (int i = 0; i < 16; ++i)
    nodes += "{\"children\": [" + std::to_string(i + 1) + ", " + std::to_string(i + 1) + "]},";
  nodes += R"({"mesh": 0})";
  write(d / "doubling.gltf",
        R"({"asset": {"version": "2.0"}, "accessors": [{"componentType": 5126,
        "count": 3000, "type": "VEC3"}], "meshes": [{"primitives": [{"attributes":
        {"POSITION": 0}}]}], "nodes": [)" +
            nodes + R"(], "scenes": [{"nodes": [0]}]})");
  test::CommandResult r = run_cli("render " + (d / "doubling.gltf").string() + kSmall +
                                  "--max-memory 1G -o " + (d / "out.png").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("doubling.gltf: the meshes of the model's 131071 instances needs 5.1 GiB"),
            std::string::npos)
      << r.out;

  std::string obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  for (int i = 0; i < 10000; ++i) obj += "f 1 2 3\n";
  write(d / "faces.obj", obj);
  r = run_cli("render " + (d / "faces.obj").string() + kSmall + "--max-memory 100K -o " +
              (d / "out.png").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("faces.obj: the model's meshes needs 429.7 KiB"), std::string::npos)
      << r.out;
}

// The exit status of `body` run in a child whose address space leaves
// `headroom` bytes beyond what it has mapped: 4 for std::bad_alloc, 1 for
// an InputError (its message on stderr), 0 for neither. (Unused where the
// sanitizers' reservations leave no address space to limit.)
[[maybe_unused]] int status_with_headroom(std::uint64_t headroom,
                                          const std::function<void()>& body) {
  pid_t child = fork();
  if (child == 0) {
    std::ifstream status("/proc/self/status");
    std::string line;
    std::uint64_t used = 0;
    while (std::getline(status, line))
      if (line.rfind("VmSize:", 0) == 0) used = std::stoull(line.substr(7)) * 1024;
    struct rlimit limit = {used + headroom, used + headroom};
    setrlimit(RLIMIT_AS, &limit);
    try {
      body();
      _exit(0);
    } catch (const std::bad_alloc&) {
      _exit(4);
    } catch (const InputError& e) {
      std::fprintf(stderr, "%s\n", e.what());
      _exit(1);
    }
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// tinygltf catches what its JSON parser throws, std::bad_alloc too, and
// reports it as an error in the file: 2^21 numbers take some 32 MiB as
// nlohmann values, given 24 MiB beyond the file's text.
TEST(Paths, RunningOutOfMemoryInsideTinygltfIsBadAlloc) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizers reserve more address space than any limit here allows";
#else
  fs::path d = fresh_dir("tinygltf_oom");
  std::string numbers;
  for (int i = 0; i < (1 << 21); ++i) numbers += i ? ",0" : "0";
  write(d / "big.gltf", R"({"asset": {"version": "2.0", "extras": [)" + numbers + "]}}");
  EXPECT_EQ(status_with_headroom(std::uint64_t(24) << 20, [&] { model_scene(d / "big.gltf"); }), 4);
#endif
}

// Memory running out inside stb is not the file's fault: std::bad_alloc
// (the command line's exit 4), never an InputError (exit 1). Run in a child
// whose address space leaves room for illum's pyramid (3-byte texels and
// their mips, 4 bytes a texel) but not for stb's inflated rows and output
// (3 bytes a texel each) besides.
TEST(Paths, RunningOutOfMemoryInsideStbIsBadAlloc) {
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
  GTEST_SKIP() << "sanitizers reserve more address space than any limit here allows";
#else
  const int side = 2048;
  const std::string bytes = png(side, side);
  const std::uint64_t texels = std::uint64_t(side) * side;
  EXPECT_EQ(status_with_headroom(4 * texels,
                                 [&] {
                                   load_texture_from_memory(
                                       reinterpret_cast<const unsigned char*>(bytes.data()),
                                       bytes.size(), "big.png", true);
                                 }),
            4);
#endif
}

}  // namespace
}  // namespace illum
