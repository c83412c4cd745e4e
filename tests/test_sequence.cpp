// Frame sequences through the command line (spec, "Additions: animation"):
// every frame the same bytes alone, in a sequence, in any shard, at any
// thread count; resumed runs, failures that leave no partial file, the
// turntable, the errors, and `illum encode` through ffmpeg.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "test_support.h"

namespace fs = std::filesystem;

namespace {

using Result = illum::test::CommandResult;  // stdout and stderr together

Result run(const std::string& args, const std::string& env = "", int seconds = 60) {
  return illum::test::run_command(env + " timeout " + std::to_string(seconds) + " " +
                                  std::string(ILLUM_BINARY) + " " + args + " 2>&1");
}

// A fresh folder of the test's own.
fs::path fresh_dir(const std::string& name) {
  fs::path d = fs::path(ILLUM_TEST_OUTPUT) / "sequence" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

fs::path write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
  return p;
}

// Six frames at 10 per second: the camera, a shadowed spot light, an
// object and a material move; 64 x 48, 4 samples.
const char* kMovingScene = R"({
  "image": {"width": 64, "height": 48, "samples": 4},
  "camera": {"position": [0, 2, 6], "target": [0, 0, 0]},
  "lights": [{"type": "spot", "position": [2, 4, 2], "direction": [-0.4, -1, -0.4],
              "cutoff": 40, "shadow": {"resolution": 256}}],
  "materials": {"red": {"kd": [0.9, 0.1, 0.1], "ks": [0.5, 0.5, 0.5]}},
  "objects": [
    {"primitive": "sphere", "radius": 0.8, "material": "red", "transform": {"translate": [0, 0.8, 0]}},
    {"primitive": "plane", "size": 8}],
  "animation": {"frames": 6, "fps": 10, "tracks": [
    {"target": "camera.position", "interpolation": "smooth",
     "keys": [[0, [0, 2, 6]], [0.25, [3, 2, 5]], [0.5, [5, 3, 2]]]},
    {"target": "lights[0].position", "keys": [[0, [2, 4, 2]], [0.5, [-2, 4, 2]]]},
    {"target": "objects[0].transform.rotate", "keys": [[0, [0, 0, 0]], [0.5, [0, 90, 0]]]},
    {"target": "materials.red.kd", "interpolation": "step", "keys": [[0, [0.9, 0.1, 0.1]], [0.3, [0.1, 0.1, 0.9]]]}]}
})";

std::string frame_name(int f) {
  char name[32];
  std::snprintf(name, sizeof name, "f_%04d.png", f);
  return name;
}

}  // namespace

TEST(Sequence, EveryFrameIsTheSameBytesAloneInASequenceInAnyShardAtAnyThreads) {
  fs::path d = fresh_dir("determinism");
  fs::path scene = write(d / "moving.json", kMovingScene);
  Result all = run("render " + scene.string() + " -o " + (d / "all" / "f_%04d.png").string() +
                   " --threads 2");
  // The folder does not exist: the frames cannot be written.
  EXPECT_EQ(all.status, 3) << all.out;
  fs::create_directories(d / "all");
  all = run("render " + scene.string() + " -o " + (d / "all" / "f_%04d.png").string() +
            " --threads 2");
  ASSERT_EQ(all.status, 0) << all.out;
  EXPECT_NE(all.out.find("illum: frame 5 written: "), std::string::npos) << all.out;
  fs::create_directories(d / "shards");
  for (int k = 0; k < 4; ++k) {
    Result shard = run("render " + scene.string() + " --shard " + std::to_string(k) + "/4 -o " +
                       (d / "shards" / "f_%04d.png").string() + " --threads 1");
    ASSERT_EQ(shard.status, 0) << shard.out;
  }
  for (int f = 0; f < 6; ++f) {
    fs::path alone = d / ("alone_" + std::to_string(f) + ".png");
    Result r = run("render " + scene.string() + " --frame " + std::to_string(f) + " -o " +
                   alone.string() + " --threads " + (f % 2 ? "1" : "2"));
    ASSERT_EQ(r.status, 0) << r.out;
    std::string reference = bytes_of(d / "all" / frame_name(f));
    ASSERT_FALSE(reference.empty()) << f;
    EXPECT_EQ(bytes_of(alone), reference) << "frame " << f << " alone";
    EXPECT_EQ(bytes_of(d / "shards" / frame_name(f)), reference) << "frame " << f << " in a shard";
  }
  // The scene does move: no two frames are alike.
  for (int f = 1; f < 6; ++f)
    EXPECT_NE(bytes_of(d / "all" / frame_name(f)), bytes_of(d / "all" / frame_name(f - 1))) << f;
  // Without an option, -o's pattern renders every frame; a range some.
  fs::create_directories(d / "range");
  Result range =
      run("render " + scene.string() + " --frames 2-3 -o " + (d / "range" / "f_%04d.png").string());
  ASSERT_EQ(range.status, 0) << range.out;
  EXPECT_FALSE(fs::exists(d / "range" / frame_name(1)));
  EXPECT_EQ(bytes_of(d / "range" / frame_name(3)), bytes_of(d / "all" / frame_name(3)));
  EXPECT_FALSE(fs::exists(d / "range" / frame_name(4)));
}

TEST(Sequence, SkipExistingRendersOnlyTheMissingFrames) {
  fs::path d = fresh_dir("resume");
  fs::path scene = write(d / "moving.json", kMovingScene);
  std::string out = (d / "f_%04d.png").string();
  ASSERT_EQ(run("render " + scene.string() + " -o " + out).status, 0);
  std::string frame2 = bytes_of(d / frame_name(2));
  fs::remove(d / frame_name(2));
  write(d / frame_name(4), "not a frame, but present");
  Result r = run("render " + scene.string() + " --skip-existing -o " + out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("illum: frame 2 written: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("illum: frame 4 exists, skipped: "), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("frame 3 written"), std::string::npos) << r.out;
  EXPECT_EQ(bytes_of(d / frame_name(2)), frame2);
  EXPECT_EQ(bytes_of(d / frame_name(4)), "not a frame, but present");
}

TEST(Sequence, AFailedFrameLeavesNoPartialFileAndTheFramesBeforeIt) {
  fs::path d = fresh_dir("failure");
  // At t = 0.3 (frame 3) the camera sits on its target.
  fs::path scene = write(d / "bad.json", R"({
    "image": {"width": 32, "height": 24},
    "camera": {"position": [0, 0, 3], "target": [0, 0, 0]},
    "objects": [{"primitive": "sphere"}],
    "animation": {"frames": 6, "fps": 10, "tracks": [
      {"target": "camera.position", "keys": [[0, [0, 0, 3]], [0.6, [0, 0, -3]]]}]}})");
  Result r = run("render " + scene.string() + " -o " + (d / "f_%04d.png").string());
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("bad.json: animation: at frame 3 (t = 0.3 s): camera.target: must "
                       "differ from position"),
            std::string::npos)
      << r.out;
  for (int f = 0; f < 3; ++f) EXPECT_TRUE(fs::exists(d / frame_name(f))) << f;
  for (int f = 3; f < 6; ++f) EXPECT_FALSE(fs::exists(d / frame_name(f))) << f;
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_NE(entry.path().filename().string().rfind(".illum-", 0), 0u) << entry.path();
}

TEST(Sequence, ArgumentsThatCannotBeRenderedAreRefused) {
  fs::path d = fresh_dir("arguments");
  std::string scene = write(d / "moving.json", kMovingScene).string();
  std::string pattern = (d / "f_%04d.png").string();
  auto expect = [&](const std::string& args, int status, const std::string& message) {
    Result r = run(args);
    EXPECT_EQ(r.status, status) << args << "\n" << r.out;
    EXPECT_NE(r.out.find(message), std::string::npos) << args << "\n" << r.out;
  };
  expect("render " + scene + " --frames 0-9 -o " + pattern, 1,
         "frame 9 asked for; the scene has 6 frames, 0 to 5");
  expect("render " + scene + " --frame 6 -o " + (d / "one.png").string(), 1,
         "--frame 6: the scene has 6 frames, 0 to 5");
  expect("render " + scene + " --frames 3-1 -o " + pattern, 2, "--frames takes A-B");
  expect("render " + scene + " --shard 4/4 -o " + pattern, 2, "--shard takes K/N");
  expect("render " + scene + " --frames 0-5 -o " + (d / "one.png").string(), 2,
         "names one file; frames need a number in the name");
  expect("render " + scene + " -o " + (d / "f_%4d.png").string(), 2, "is %d or %0Nd");
  expect("render " + scene + " -o " + (d / "f_%d_%d.png").string(), 2, "has two frame numbers");
  expect("render " + scene + " --turntable 8 -o " + pattern, 2,
         "--turntable applies to a model file given alone, not to a scene file");
  expect("render " + scene + " --frame 1 --shard 0/2 -o " + pattern, 2,
         "--frame renders one frame");
  expect("render " + scene + " --frames 0-1 --aov shadowmap -o " + pattern, 2,
         "--aov is for a single frame");
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_EQ(entry.path().extension(), ".json") << entry.path();
}

TEST(Sequence, TheTurntableGoesOnceAroundTheFramedModel) {
  fs::path d = fresh_dir("turntable");
  fs::path model = write(d / "wedge.obj",
                         "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                         "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  std::string size = " --width 48 --height 36";
  Result r =
      run("render " + model.string() + size + " --turntable 4 -o " + (d / "t_%d.png").string());
  ASSERT_EQ(r.status, 0) << r.out;
  // Frame f at azimuth 30 + 360 f / 4: frame 0 is the model's own view,
  // frame 1 the view from 120 degrees.
  ASSERT_EQ(run("render " + model.string() + size + " -o " + (d / "a30.png").string()).status, 0);
  ASSERT_EQ(
      run("render " + model.string() + size + " --azimuth 120 -o " + (d / "a120.png").string())
          .status,
      0);
  EXPECT_EQ(bytes_of(d / "t_0.png"), bytes_of(d / "a30.png"));
  EXPECT_EQ(bytes_of(d / "t_1.png"), bytes_of(d / "a120.png"));
  EXPECT_NE(bytes_of(d / "t_1.png"), bytes_of(d / "t_0.png"));
  EXPECT_TRUE(fs::exists(d / "t_3.png"));
  EXPECT_FALSE(fs::exists(d / "t_4.png"));
}

TEST(Sequence, EncodeMakesAMovieOfEveryFrameThroughFfmpeg) {
  if (illum::test::run_command("command -v ffmpeg ffprobe >/dev/null").status != 0)
    GTEST_SKIP() << "ffmpeg and ffprobe (Debian ffmpeg) are not on PATH";
  fs::path d = fresh_dir("encode");
  fs::path scene = write(d / "moving.json", kMovingScene);
  ASSERT_EQ(run("render " + scene.string() + " -o " + (d / "f_%04d.png").string()).status, 0);
  fs::path movie = d / "movie.mp4";
  Result r = run("encode " + (d / "f_%04d.png").string() + " -o " + movie.string() + " --fps 10");
  ASSERT_EQ(r.status, 0) << r.out;
  Result probe = illum::test::run_command(
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames,width,height,r_frame_rate -of csv=p=0 " +
      movie.string());
  EXPECT_EQ(probe.out, "64,48,10/1,6\n");
  for (const auto& entry : fs::directory_iterator(d))
    EXPECT_NE(entry.path().filename().string().rfind(".illum-", 0), 0u) << entry.path();
  // Without ffmpeg: one clear message, no movie.
  Result none = illum::test::run_command(
      "timeout 60 env PATH=/nonexistent " + std::string(ILLUM_BINARY) + " encode " +
      (d / "f_%04d.png").string() + " -o " + (d / "none.mp4").string() + " 2>&1");
  EXPECT_EQ(none.status, 3) << none.out;
  EXPECT_NE(none.out.find("encoding needs ffmpeg on PATH"), std::string::npos) << none.out;
  EXPECT_FALSE(fs::exists(d / "none.mp4"));
  // A gap: refused before ffmpeg would stop there quietly.
  fs::remove(d / frame_name(3));
  Result gap = run("encode " + (d / "f_%04d.png").string() + " -o " + (d / "gap.mp4").string());
  EXPECT_EQ(gap.status, 1) << gap.out;
  EXPECT_NE(gap.out.find("frame 3 is missing (frames 0 to 5 are asked for)"), std::string::npos)
      << gap.out;
  EXPECT_FALSE(fs::exists(d / "gap.mp4"));
}

TEST(Sequence, ASkinnedGltfModelsFramesAreTheSameBytesAloneAndInShards) {
  const std::string model =
      std::string(ILLUM_REALWORLD_MODELS) + "/CesiumMan/glTF-Binary/CesiumMan.glb";
  if (!fs::exists(model)) GTEST_SKIP() << model << " is not here";
  fs::path d = fresh_dir("skinned");
  std::string size = " --width 80 --height 96";
  ASSERT_EQ(
      run("render " + model + size + " --frames 0-5 --threads 2 -o " + (d / "f_%04d.png").string())
          .status,
      0);
  fs::create_directories(d / "shards");
  for (int k = 0; k < 2; ++k)
    ASSERT_EQ(run("render " + model + size + " --frames 0-5 --threads 1 --shard " +
                  std::to_string(k) + "/2 -o " + (d / "shards" / "f_%04d.png").string())
                  .status,
              0);
  for (int f = 0; f < 6; ++f) {
    fs::path alone = d / ("alone_" + std::to_string(f) + ".png");
    ASSERT_EQ(
        run("render " + model + size + " --frame " + std::to_string(f) + " -o " + alone.string())
            .status,
        0);
    EXPECT_EQ(bytes_of(alone), bytes_of(d / frame_name(f))) << f;
    EXPECT_EQ(bytes_of(d / "shards" / frame_name(f)), bytes_of(d / frame_name(f))) << f;
  }
  EXPECT_NE(bytes_of(d / frame_name(0)), bytes_of(d / frame_name(5)));
}

TEST(Sequence, ATerminalGetsAProgressBar) {
  if (illum::test::run_command("command -v script >/dev/null").status != 0)
    GTEST_SKIP() << "script (util-linux) is not on PATH";
  fs::path d = fresh_dir("progress");
  fs::path scene = write(d / "moving.json", kMovingScene);
  // script(1) gives the command a terminal for its stderr.
  Result r = illum::test::run_command("timeout 60 script -qec '" + std::string(ILLUM_BINARY) +
                                      " render " + scene.string() + " -o " +
                                      (d / "f_%04d.png").string() + "' /dev/null");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\rframes [###############...............] 3/6, "), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("] 6/6, "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(" frames/s, 0:00 left"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("illum: frame"), std::string::npos) << r.out;
}
