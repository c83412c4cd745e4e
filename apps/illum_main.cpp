// The illum command line: a thin layer over libillum (CLI11, Debian libcli11-dev).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>

#include <unistd.h>

#include "gallery/gallery.h"
#include "illum/animation.h"
#include "illum/aov.h"
#include "illum/error.h"
#include "illum/image.h"
#include "illum/output.h"
#include "illum/render.h"
#include "illum/scene_loader.h"
#include "sequence/frame_sequence.h"
#include "viewer/viewer.h"

namespace {

using namespace illum;

const std::map<std::string, ShadingModel> kShadingNames = {{"flat", ShadingModel::flat},
                                                           {"gouraud", ShadingModel::gouraud},
                                                           {"phong", ShadingModel::phong}};

// `-o -`: the image, as PNG, on standard output.
const std::string kStandardOutput = "-";

// How a model given alone is seen: `--azimuth`, `--elevation`, `--up`,
// `--camera` (spec, "Additions: framing a model"), for every command that
// loads one, so that render, bench and view frame it alike.
struct ViewArguments {
  ModelView view;
  std::string up = "y";
  std::string camera;
  std::vector<CLI::Option*> options;  // whether any was given
  CLI::Option* camera_option = nullptr;
  // `--environment FILE|sky|none`: for a model or a scene file alike.
  std::string environment;

  // The arguments as a ModelView, once parsed.
  ModelView model_view() const {
    ModelView v = view;
    v.z_up = up == "z";
    if (camera_option->count()) v.camera = camera;
    return v;
  }
};

// `illum render`'s frames of a moving scene (spec, "Additions: animation").
struct SequenceArguments {
  std::string frames;  // "A-B"
  int frame = 0;
  std::string shard;  // "K/N"
  int turntable = 0;
  float fps = 0;  // 0: the scene's
  bool skip_existing = false;
  std::vector<CLI::Option*> options;  // --frames, --shard, --turntable, --skip-existing
  CLI::Option* frame_option = nullptr;
};

struct RenderCommand {
  std::string scene;
  ViewArguments view;
  bool stats = false;
  std::string output = "illum.png";
  RenderOptions options;
  LoadLimits limits;
  int threads = 0;
  std::vector<std::string> aovs;
  int bit_depth = 8;  // PNG only
  bool no_fsync = false;
  SequenceArguments sequence;
};

// `--environment`: the built-in sky, none, or a map file, in place of the
// scene's own environment; its intensity, rotation and visibility kept.
void apply_environment_option(const std::string& option, Scene& scene) {
  if (option.empty()) return;
  if (option == "none") {
    scene.environment.reset();
    return;
  }
  Environment e = scene.environment.value_or(Environment{});
  if (option == "sky") {
    e.map = sky_environment_map();
  } else {
    e.map = load_environment_map(option);
  }
  e.path = option;
  scene.environment = e;
}

// A scene file, or a model file placed in a scene of its own, its images
// decoded on `threads` threads.
Scene load_input(const std::string& path, LoadLimits limits, const ViewArguments& view,
                 int threads) {
  if (path.empty()) {
    Scene demo = demo_scene();
    apply_environment_option(view.environment, demo);
    return demo;
  }
  limits.threads = threads;
  Scene scene = load_scene_or_model(path, limits, view.model_view());
  apply_environment_option(view.environment, scene);
  for (const std::string& w : scene.warnings)
    std::fprintf(stderr, "illum: warning: %s\n", w.c_str());
  return scene;
}

struct BenchCommand {
  std::string scene;
  ViewArguments view;
  int frames = 10;
  RenderOptions options;
  LoadLimits limits;
  int threads = 0;
};

long peak_resident_kib() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stol(line.substr(6));
  return 0;
}

// Whole frames, file writing excluded: one warm-up frame, then `frames`
// timed ones. Prints the median and minimum, and the rates they imply; the
// counts are the last frame's (the first timed frame builds the meshes'
// clusters, which the warm-up frame does not cull with).
int run_bench(const BenchCommand& cmd) {
  Scene scene = load_input(cmd.scene, cmd.limits, cmd.view, cmd.threads);
  const RenderOptions& options = cmd.options;
  Renderer renderer(cmd.threads);
  RenderStats stats;
  LinearImage image;  // one image for every frame, as an interactive program keeps it
  renderer.render(scene, options, image, &stats);
  std::vector<double> ms, shadow_ms, vertex_ms, setup_ms, tiles_ms;
  for (int i = 0; i < cmd.frames; ++i) {
    auto start = std::chrono::steady_clock::now();
    RenderStats frame;
    renderer.render(scene, options, image, &frame);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    stats = frame;
    shadow_ms.push_back(frame.shadow_pass_ms);
    vertex_ms.push_back(frame.vertex_ms);
    setup_ms.push_back(frame.setup_ms);
    tiles_ms.push_back(frame.tiles_ms);
  }
  auto median_of = [](std::vector<double>& v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  double median = median_of(ms), fastest = ms.front();
  std::printf("scene       %s\n", cmd.scene.empty() ? "(demo)" : cmd.scene.c_str());
  std::printf("threads     %d\n", renderer.threads());
  std::printf("frames      %d (after 1 warm-up)\n", cmd.frames);
  std::printf("median      %.2f ms\n", median);
  std::printf("minimum     %.2f ms\n", fastest);
  std::printf("triangles   %zu submitted, %zu culled in clusters, %zu rasterized, %.1f M/s\n",
              stats.triangles_submitted, stats.triangles_culled_in_clusters,
              stats.triangles_rasterized, double(stats.triangles_submitted) / median / 1e3);
  std::printf("samples     %zu shaded, %.1f M/s\n", stats.samples_shaded,
              double(stats.samples_shaded) / median / 1e3);
  // Each stage's own median: they need not add up to the frame's.
  std::printf("stages      shadows %.2f, vertex %.2f, setup %.2f, tiles %.2f ms (medians)\n",
              median_of(shadow_ms), median_of(vertex_ms), median_of(setup_ms), median_of(tiles_ms));
  if (stats.shadow_views)
    std::printf("shadow maps %zu, %zu triangles culled in clusters\n", stats.shadow_views,
                stats.shadow_triangles_culled_in_clusters);
  if (stats.blended_fragments)
    std::printf("blended     %zu layers composited, %zu beyond the budget dropped\n",
                stats.blended_fragments, stats.blended_fragments_dropped);
  std::printf("peak RSS    %.1f MiB\n", double(peak_resident_kib()) / 1024);
  return kExitOk;
}

// `--stats`: what the scene holds and what it took, on standard output, or
// on standard error when the image goes to standard output.
void print_stats(const RenderCommand& cmd, const Scene& scene, double load_ms, double frame_ms) {
  std::FILE* out = cmd.output == kStandardOutput ? stderr : stdout;
  SceneSize size = scene_size(scene);
  std::fprintf(out, "triangles   %zu\n", size.triangles);
  std::fprintf(out, "textures    %zu, %.2f MiB with their mip levels\n", size.textures,
               double(size.texture_bytes) / (1 << 20));
  std::fprintf(out, "load        %.1f ms\n", load_ms);
  std::fprintf(out, "frame       %.1f ms\n", frame_ms);
  std::fflush(out);
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// `--aov`'s names as the renderer takes them (all but shadowmap, which
// every render keeps).
std::vector<Aov> render_aovs(const std::vector<std::string>& names) {
  std::vector<Aov> out;
  for (const std::string& n : names)
    if (std::optional<Aov> aov = aov_from_name(n)) out.push_back(*aov);
  return out;
}

// Each AOV beside the image, in its format (spec): OUT.png -> OUT.diffuse.png,
// OUT.visibility.0.png, OUT.shadowmap.1.+x.png. In an 8- or 16-bit file
// the terms and the albedo are encoded as the image is; normals, depths,
// lit fractions and the shadow maps' normalized depths are data, written
// as they are (aov_for_display); EXR keeps every value.
void add_aov_files(const RenderCommand& cmd, const Renderer& renderer, Encoding encoding,
                   OutputSet& files) {
  const std::filesystem::path out(cmd.output);
  std::string extension = out.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  const bool exr = extension == ".exr";
  WriteOptions write;
  write.bit_depth = cmd.bit_depth;
  auto add = [&](const std::string& name, const LinearImage& image, Encoding e) {
    std::filesystem::path file = out;
    file.replace_filename(out.stem().string() + "." + name + out.extension().string());
    files.add(file, image_file_bytes(file, image, e, write));
  };
  const AovImages& aovs = renderer.aov_images();
  for (const AovImage& a : aovs.images)
    add(a.name(), exr ? a.image : aov_for_display(a, aovs),
        aov_is_light(a.aov) ? encoding : Encoding::linear);
  if (std::find(cmd.aovs.begin(), cmd.aovs.end(), "shadowmap") != cmd.aovs.end())
    for (const NamedLinearImage& map : renderer.shadow_map_depth_images())
      add(shadow_map_aov_name(map.name), map.image, Encoding::linear);
}

int run_render(const RenderCommand& cmd) {
  auto load_start = std::chrono::steady_clock::now();
  Scene scene = load_input(cmd.scene, cmd.limits, cmd.view, cmd.threads);
  double load_ms = ms_since(load_start);
  if (cmd.sequence.fps > 0) scene = with_frame_rate(scene, cmd.sequence.fps);
  if (cmd.sequence.frame >= frame_count(scene))
    throw InputError(cmd.scene, "",
                     "--frame " + std::to_string(cmd.sequence.frame) + ": the scene has " +
                         std::to_string(frame_count(scene)) + " frames, 0 to " +
                         std::to_string(frame_count(scene) - 1));
  scene = scene_at_frame(scene, cmd.sequence.frame);
  RenderOptions options = cmd.options;
  options.aovs = render_aovs(cmd.aovs);
  Renderer renderer(cmd.threads);
  auto frame_start = std::chrono::steady_clock::now();
  LinearImage image = renderer.render(scene, options);
  double frame_ms = ms_since(frame_start);
  if (cmd.stats) print_stats(cmd, scene, load_ms, frame_ms);
  WriteOptions write;
  write.bit_depth = cmd.bit_depth;
  if (cmd.output == kStandardOutput) {
    write_to_standard_output(cmd.bit_depth == 16 ? png16_bytes(image, scene.image.encoding)
                                                 : png_bytes(encode(image, scene.image.encoding)));
    return kExitOk;
  }
  // The image and its AOVs are replaced together, or none of them.
  OutputSet files({.sync = !cmd.no_fsync});
  files.add(cmd.output, image_file_bytes(cmd.output, image, scene.image.encoding, write));
  add_aov_files(cmd, renderer, scene.image.encoding, files);
  files.commit();
  return kExitOk;
}

// Whether `illum render` writes frames to numbered files rather than one
// image: a sequence option, or -o with a frame number in it.
bool is_sequence(const RenderCommand& cmd) {
  for (const CLI::Option* o : cmd.sequence.options)
    if (o->count()) return true;
  std::string problem;
  return sequence::parse_frame_pattern(cmd.output, problem).has_value();
}

// What CLI11 cannot check of the sequence options; "" when all is well.
std::string sequence_argument_error(const RenderCommand& cmd) {
  const SequenceArguments& s = cmd.sequence;
  std::string problem;
  std::optional<sequence::FramePattern> pattern =
      sequence::parse_frame_pattern(cmd.output, problem);
  if (!problem.empty()) return "-o " + problem;
  if (!is_sequence(cmd)) return "";
  if (!pattern)
    return "-o " + cmd.output + " names one file; frames need a number in the name, as " +
           "out_%04d.png";
  int a = 0, b = 0;
  if (!s.frames.empty() && !sequence::parse_frame_range(s.frames, a, b))
    return "--frames takes A-B with A <= B, as 0-119, or one frame F";
  if (!s.shard.empty() && !sequence::parse_shard(s.shard, a, b))
    return "--shard takes K/N with 0 <= K < N, as 2/8";
  if (s.frame_option->count() && (!s.frames.empty() || !s.shard.empty()))
    return "--frame renders one frame: give it without --frames and --shard";
  if (s.turntable > 0 && (cmd.scene.empty() || !is_model_file(cmd.scene)))
    return "--turntable applies to a model file given alone, not to " +
           std::string(cmd.scene.empty() ? "the demo" : "a scene file");
  if (s.turntable > 0 && cmd.view.camera_option->count())
    return "--turntable moves the framed camera: give it without --camera";
  if (!cmd.aovs.empty()) return "--aov is for a single frame (--frame F -o FILE), not a sequence";
  if (cmd.stats) return "--stats is for a single frame (--frame F -o FILE), not a sequence";
  return "";
}

// `illum render` over frames: each to its numbered file (-o's pattern).
int run_sequence(const RenderCommand& cmd) {
  const SequenceArguments& s = cmd.sequence;
  sequence::SequenceJob job;
  job.scene = load_input(cmd.scene, cmd.limits, cmd.view, cmd.threads);
  if (s.fps > 0) job.scene = with_frame_rate(job.scene, s.fps);
  job.turntable_frames = s.turntable;
  const int count = s.turntable > 0 ? s.turntable : frame_count(job.scene);
  int first = 0, last = count - 1, shard = 0, shards = 1;
  if (!s.frames.empty()) sequence::parse_frame_range(s.frames, first, last);
  if (s.frame_option->count()) first = last = s.frame;
  if (last >= count)
    throw InputError(cmd.scene.empty() ? "(demo)" : cmd.scene, "",
                     "frame " + std::to_string(last) + " asked for; the scene has " +
                         std::to_string(count) + " frames, 0 to " + std::to_string(count - 1));
  if (!s.shard.empty()) sequence::parse_shard(s.shard, shard, shards);
  job.frames = sequence::frames_of_shard(first, last, shard, shards);
  std::string problem;
  job.output = *sequence::parse_frame_pattern(cmd.output, problem);
  job.options = cmd.options;
  job.write.bit_depth = cmd.bit_depth;
  job.write.output.sync = !cmd.no_fsync;
  job.threads = cmd.threads;
  job.skip_existing = s.skip_existing;
  sequence::render_sequence(job);
  return kExitOk;
}

void add_sequence_options(CLI::App* cmd, SequenceArguments& s) {
  s.options = {
      cmd->add_option("--frames", s.frames,
                      "Render frames A-B (inclusive; default: all) to -o's numbered files, as "
                      "out_%04d.png"),
      cmd->add_option("--shard", s.shard,
                      "Render only the frames f with f mod N = K (K/N, for job arrays)"),
      cmd->add_option("--turntable", s.turntable,
                      "A model given alone: the framed camera once around it in N frames")
          ->check(CLI::Range(1, 10000000)),
      cmd->add_flag("--skip-existing", s.skip_existing,
                    "Render only the frames whose file is missing (resuming a sequence)")};
  cmd->add_option("--fps", s.fps,
                  "Play the scene at R frames a second (default: its own; a glTF model's "
                  "animations 30)")
      ->check(CLI::Range(0.001f, 1000.0f));
  s.frame_option = cmd->add_option("--frame", s.frame,
                                   "Render frame F alone (time F / fps): to -o, or its "
                                   "numbered file when -o has a frame number")
                       ->check(CLI::NonNegativeNumber);
}

struct EncodeCommand {
  std::string frames;
  std::string output;
  double fps = 30;
};

// `illum encode out_%04d.png -o movie.mp4 --fps 30`, through ffmpeg.
int run_encode(const EncodeCommand& cmd) {
  std::string problem;
  std::optional<sequence::FramePattern> pattern =
      sequence::parse_frame_pattern(cmd.frames, problem);
  if (!pattern) {
    std::fprintf(
        stderr, "illum: %s\n",
        (problem.empty() ? "\"" + cmd.frames + "\" has no frame number, as out_%04d.png" : problem)
            .c_str());
    return kExitUsage;
  }
  sequence::encode_movie(*pattern, cmd.output, cmd.fps);
  return kExitOk;
}

// `illum frames SCENE`: "24 frames 30 fps", for scripts (scripts/slurm/).
int run_frames(const std::string& scene_path, const LoadLimits& limits) {
  Scene scene = load_scene_or_model(scene_path, limits);
  std::printf("%d frames %.9g fps\n", frame_count(scene), double(frames_per_second(scene)));
  return kExitOk;
}

struct ViewCommand {
  std::string scene;
  ViewArguments view;
  int width = 640, height = 480, threads = 0;
  LoadLimits limits;
};

int run_view(const ViewCommand& cmd) {
  Scene scene = load_input(cmd.scene, cmd.limits, cmd.view, cmd.threads);
  viewer::ViewerOptions options;
  options.width = cmd.width;
  options.height = cmd.height;
  options.threads = cmd.threads;
  viewer::run(scene, cmd.scene.empty() ? "demo" : cmd.scene, options);
  return kExitOk;
}

struct GalleryCommand {
  std::string output;
  int threads = 0;
  bool no_fsync = false;
};

// A progress bar on stderr, redrawn in place; only when stderr is a terminal.
void show_progress(int done, int total) {
  constexpr int kWidth = 30;
  int filled = total ? done * kWidth / total : kWidth;
  std::fprintf(stderr, "\rgallery [%s%s] %d/%d panels",
               std::string(std::size_t(filled), '#').c_str(),
               std::string(std::size_t(kWidth - filled), '.').c_str(), done, total);
  if (done == total) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

int run_gallery(const GalleryCommand& cmd) {
  gallery::GalleryOptions options;
  options.threads = cmd.threads;
  options.output.sync = !cmd.no_fsync;
  if (isatty(STDERR_FILENO)) options.progress = show_progress;
  gallery::write_gallery(cmd.output, options);
  return kExitOk;
}

// "4G", "512M", "64k", "1000000": bytes, with a binary suffix (K, M, G, T,
// as KiB...), or nothing when the text is not such a count.
std::optional<std::uint64_t> parse_byte_count(const std::string& text) {
  std::size_t digits = 0;
  while (digits < text.size() && std::isdigit(static_cast<unsigned char>(text[digits]))) ++digits;
  if (digits == 0 || digits > 19) return std::nullopt;
  std::string suffix = text.substr(digits);
  for (char& c : suffix) c = char(std::toupper(static_cast<unsigned char>(c)));
  static const std::map<std::string, int> kShifts = {
      {"", 0},     {"B", 0},  {"K", 10},  {"KB", 10},  {"KIB", 10}, {"M", 20},  {"MB", 20},
      {"MIB", 20}, {"G", 30}, {"GB", 30}, {"GIB", 30}, {"T", 40},   {"TB", 40}, {"TIB", 40}};
  auto shift = kShifts.find(suffix);
  if (shift == kShifts.end()) return std::nullopt;
  std::uint64_t count = std::stoull(text.substr(0, digits));
  if (count == 0 || count > (std::uint64_t(-1) >> shift->second)) return std::nullopt;
  return count << shift->second;
}

// What every command that loads a scene takes besides it: the memory
// budget (for loading and, with `options`, for each frame) and the folder
// the scene's files must be in.
void add_load_options(CLI::App* cmd, LoadLimits& limits, RenderOptions* options) {
  limits.max_memory = default_memory_budget();
  if (options) options->max_memory = limits.max_memory;
  cmd->add_option_function<std::string>(
      "--max-memory",
      [&limits, options](const std::string& text) {
        std::optional<std::uint64_t> bytes = parse_byte_count(text);
        if (!bytes)
          throw CLI::ValidationError(
              "--max-memory",
              "expected a number of bytes such as 512M or 4G, got \"" + text + "\"");
        limits.max_memory = *bytes;
        if (options) options->max_memory = *bytes;
      },
      "Refuse scenes whose meshes, textures, shadow maps and image need more memory (bytes; "
      "K, M, G, T suffixes); default: 80% of the smaller of the physical memory and ulimit -v");
  cmd->add_option_function<std::string>(
         "--confine", [&limits](const std::string& dir) { limits.confine_to = dir; },
         "Read only files inside DIR (after symlinks): the scene or model and every file it "
         "names")
      ->check(CLI::ExistingDirectory);
}

void add_view_options(CLI::App* cmd, ViewArguments& v) {
  v.camera_option =
      cmd->add_option("--camera", v.camera,
                      "A glTF model's own camera, by index or name (default: the framed camera)");
  v.options = {
      cmd->add_option("--azimuth", v.view.framing.azimuth,
                      "A model's framed camera: degrees about the up axis, from the front "
                      "toward the right")
          ->capture_default_str(),
      cmd->add_option("--elevation", v.view.framing.elevation,
                      "A model's framed camera: degrees above the horizon, -90 to 90")
          ->check(CLI::Range(-90.0f, 90.0f))
          ->capture_default_str(),
      cmd->add_option("--up", v.up, "A model's up axis: y (glTF, most OBJ) or z (CAD, scans)")
          ->check(CLI::IsMember({"y", "z"}))
          ->capture_default_str(),
      v.camera_option};
  cmd->add_option("--environment", v.environment,
                  "Light from all around: an equirectangular map (.hdr, .exr, .png, .jpg), "
                  "'sky' (the built-in sky gradient) or 'none'; replaces the scene's");
}

// The view options apply to a model given alone (spec, "Additions: framing
// a model"): given with a scene file or the demo they would be ignored, so
// they are refused. Returns the message, or "".
std::string view_argument_error(const std::string& scene, const ViewArguments& v) {
  if (!std::isfinite(v.view.framing.azimuth) || !std::isfinite(v.view.framing.elevation))
    return "--azimuth and --elevation take finite degrees";
  for (const CLI::Option* o : v.options)
    if (o->count() && (scene.empty() || !is_model_file(scene)))
      return o->get_name() + " applies to a model file given alone, not to " +
             (scene.empty() ? "the demo" : "a scene file");
  return "";
}

// What both commands take: the scene, the spec's overrides, the threads.
void add_scene_options(CLI::App* cmd, std::string& scene, RenderOptions& o, LoadLimits& limits,
                       int& threads) {
  cmd->add_option("scene", scene,
                  "Scene file (.json), or a model (.obj, .gltf, .glb, .ply, .stl); none: the demo");
  cmd->add_option("--width", o.width, "Image width in pixels")->check(CLI::Range(1, 16384));
  cmd->add_option("--height", o.height, "Image height in pixels")->check(CLI::Range(1, 16384));
  cmd->add_option("--shading", o.shading, "flat, gouraud or phong")
      ->transform(CLI::CheckedTransformer(kShadingNames, CLI::ignore_case));
  cmd->add_option("--samples", o.samples, "Samples per pixel: 1, 4 or 16")
      ->check(CLI::IsMember({1, 4, 16}));
  cmd->add_option("--max-triangles", limits.max_triangles,
                  "Refuse scenes with more triangles, over all objects")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--threads", threads, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  add_load_options(cmd, limits, &o);
}

// What CLI11 cannot check in `illum render`'s arguments, before anything is
// read or rendered: the output's format (its extension, and 16 bits for PNG
// only; `-o -` is a PNG of either depth), and extra
// arguments, as in `illum render scene.json out.png`, which reads as if
// out.png were the output (CLI11 would only call it unexpected). Returns the
// message, or "" when all is well.
std::string render_argument_error(const CLI::App& render, const RenderCommand& cmd,
                                  bool output_given) {
  const std::string& output = cmd.output;
  std::vector<std::string> extras = render.remaining();
  if (extras.empty()) {
    if (output == kStandardOutput)
      return cmd.aovs.empty() ? "" : "--aov writes files beside -o's: give -o a file name, not -";
    WriteOptions write;
    write.bit_depth = cmd.bit_depth;
    return image_output_problem(output, write);
  }
  if (extras.size() == 1) {
    std::string message = "unexpected argument \"" + extras[0] + "\"";
    if (!output_given && extras[0].rfind('-', 0) != 0)
      message += "; to write the image there, give -o " + extras[0];
    return message;
  }
  std::string list;
  for (const std::string& e : extras) list += " " + e;
  return "unexpected arguments:" + list;
}

const char* const kNoFsyncHelp =
    "Skip the fsync of each output and its folder: faster, and still never a partial file, "
    "but a crash of the machine may lose what was written";

// What `illum render` writes besides the image, and how.
void add_render_output_options(CLI::App* cmd, RenderCommand& render) {
  std::vector<std::string> names;
  for (Aov aov : kEveryAov) names.emplace_back(aov_name(aov));
  names.emplace_back("shadowmap");
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ",") + n;
  cmd->add_option("--aov", render.aovs,
                  "Extra images beside OUT, in its format, comma-separated: OUT_STEM.TERM.EXT "
                  "for each of " +
                      list +
                      " (visibility and shadowmap per light: .visibility.<light>, "
                      ".shadowmap.<light>[.<face>])")
      ->delimiter(',')
      ->check(CLI::IsMember(names));
  cmd->add_option("--bit-depth", render.bit_depth,
                  "Bits per channel of a PNG output: 8 or 16 (16: round(v * 65535) of the "
                  "encoded value)")
      ->check(CLI::IsMember({8, 16}))
      ->capture_default_str();
  cmd->add_flag("--no-fsync", render.no_fsync, kNoFsyncHelp);
  cmd->add_flag("--stats", render.stats,
                "Print the triangles, the textures and their memory, the load time and "
                "the frame time");
}

// `illum encode` and `illum frames`, the sequences' own commands.
struct SequenceCommands {
  EncodeCommand encode;
  CLI::App* encode_cmd = nullptr;
  std::string frames_scene;
  LoadLimits frames_limits;
  CLI::App* frames_cmd = nullptr;
};

void add_sequence_commands(CLI::App& app, SequenceCommands& c) {
  c.frames_cmd =
      app.add_subcommand("frames", "Print a scene's frame count and rate: \"24 frames 30 fps\"");
  c.frames_cmd->add_option("scene", c.frames_scene, "Scene file (.json) or model")->required();
  add_load_options(c.frames_cmd, c.frames_limits, nullptr);
  c.encode_cmd = app.add_subcommand(
      "encode", "Encode numbered frames (out_%04d.png) into a movie with ffmpeg (on PATH)");
  c.encode_cmd->add_option("frames", c.encode.frames, "The frames' names, as out_%04d.png")
      ->required();
  c.encode_cmd->add_option("-o,--output", c.encode.output, "The movie: .mp4, .mkv, .mov (H.264)")
      ->required();
  c.encode_cmd->add_option("--fps", c.encode.fps, "Frames per second")
      ->check(CLI::Range(0.001, 1000.0))
      ->capture_default_str();
}

// CLI11's own message for a parse error, except that no subcommand at all
// gets the usage, which lists the subcommands.
int report_parse_error(CLI::App& app, const CLI::ParseError& e) {
  if (app.get_subcommands().empty() && dynamic_cast<const CLI::RequiredError*>(&e)) {
    std::fprintf(stderr, "illum: a subcommand is required\n%s", app.help().c_str());
    return kExitUsage;
  }
  return app.exit(e) == 0 ? kExitOk : kExitUsage;
}

// `illum bench` and its options.
CLI::App* add_bench_command(CLI::App& app, BenchCommand& bench) {
  CLI::App* cmd = app.add_subcommand("bench", "Time whole frames of a scene (no file is written)");
  add_scene_options(cmd, bench.scene, bench.options, bench.limits, bench.threads);
  cmd->add_option("--frames", bench.frames, "Timed frames")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  bench.options.reuse_unchanged = false;
  cmd->add_flag("--reuse-unchanged", bench.options.reuse_unchanged,
                "Keep what did not change from frame to frame (static lights' shadow maps, "
                "unmoved objects' world-space vertices), as render's sequences and the viewer "
                "do (default: every frame does all its work, as another renderer's does)");
  add_view_options(cmd, bench.view);
  return cmd;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"illum: a CPU renderer of the classical illumination and shading pipeline"};
  app.set_version_flag("--version", std::string("illum ") + ILLUM_VERSION);
  app.require_subcommand(1);

  RenderCommand render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Render a scene file (or the built-in demo) to an image");
  add_scene_options(render_cmd, render.scene, render.options, render.limits, render.threads);
  CLI::Option* output =
      render_cmd
          ->add_option("-o,--output", render.output,
                       "Output image: .png, .jpg or .jpeg (sRGB or as the scene's encoding says), "
                       ".exr (32-bit float linear, unclamped); '-' writes a PNG to standard output")
          ->capture_default_str();
  render_cmd->allow_extras();  // for render_argument_error's message
  add_render_output_options(render_cmd, render);
  add_view_options(render_cmd, render.view);
  add_sequence_options(render_cmd, render.sequence);

  SequenceCommands sequence_commands;
  add_sequence_commands(app, sequence_commands);

  BenchCommand bench;
  CLI::App* bench_cmd = add_bench_command(app, bench);

  ViewCommand view;
  CLI::App* view_cmd = app.add_subcommand("view", "Show a scene or model in a window (SDL2)");
  view_cmd->add_option(
      "scene", view.scene,
      "Scene file (.json), or a model (.obj, .gltf, .glb, .ply, .stl); none: the demo");
  view_cmd->add_option("--width", view.width, "Window width")->check(CLI::Range(64, 4096));
  view_cmd->add_option("--height", view.height, "Window height")->check(CLI::Range(64, 4096));
  view_cmd->add_option("--threads", view.threads, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 256));
  view_cmd
      ->add_option("--max-triangles", view.limits.max_triangles,
                   "Refuse scenes with more triangles, over all objects")
      ->check(CLI::PositiveNumber);
  add_load_options(view_cmd, view.limits, nullptr);
  add_view_options(view_cmd, view.view);

  GalleryCommand gallery_args;
  CLI::App* gallery_cmd = app.add_subcommand(
      "gallery", "Render the lecture's figures as labelled PNG plates, with an index.html");
  gallery_cmd->add_option("-o,--output", gallery_args.output, "Folder for the plates")->required();
  gallery_cmd->add_option("--threads", gallery_args.threads, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  gallery_cmd->add_flag("--no-fsync", gallery_args.no_fsync, kNoFsyncHelp);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return report_parse_error(app, e);
  }
  std::string error;
  if (render_cmd->parsed()) {
    error = render_argument_error(*render_cmd, render, output->count() > 0);
    if (error.empty()) error = view_argument_error(render.scene, render.view);
    if (error.empty()) error = sequence_argument_error(render);
  }
  if (bench_cmd->parsed()) error = view_argument_error(bench.scene, bench.view);
  if (view_cmd->parsed()) error = view_argument_error(view.scene, view.view);
  if (!error.empty()) {
    std::fprintf(stderr, "illum: %s\n", error.c_str());
    return kExitUsage;
  }

  try {
    if (render_cmd->parsed() && is_sequence(render)) return run_sequence(render);
    if (render_cmd->parsed()) return run_render(render);
    if (sequence_commands.encode_cmd->parsed()) return run_encode(sequence_commands.encode);
    if (sequence_commands.frames_cmd->parsed())
      return run_frames(sequence_commands.frames_scene, sequence_commands.frames_limits);
    if (bench_cmd->parsed()) return run_bench(bench);
    if (gallery_cmd->parsed()) return run_gallery(gallery_args);
    if (view_cmd->parsed()) return run_view(view);
  } catch (const InputError& e) {
    std::fprintf(stderr, "illum: %s\n", e.what());
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::fprintf(stderr, "illum: %s\n", e.what());
    return kExitOutput;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "illum: out of memory\n");
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "illum: internal error: %s\n", e.what());
    return kExitInternal;
  }
  return kExitOk;
}
