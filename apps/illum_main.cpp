// The illum command line: a thin layer over libillum (CLI11, Debian libcli11-dev).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>

#include "illum/error.h"
#include "illum/render.h"
#include "illum/scene_loader.h"

namespace {

using namespace illum;

const std::map<std::string, ShadingModel> kShadingNames = {{"flat", ShadingModel::flat},
                                                           {"gouraud", ShadingModel::gouraud},
                                                           {"phong", ShadingModel::phong}};

struct RenderCommand {
  std::string scene;
  std::string output = "illum.png";
  std::optional<int> width, height, samples;
  std::optional<ShadingModel> shading;
  int threads = 0;
};

// A scene file, or a model file placed in a scene of its own.
Scene load_input(const std::string& path) {
  if (path.empty()) return demo_scene();
  if (is_model_file(path)) return model_scene(path);
  return load_scene_file(path);
}

int run_render(const RenderCommand& cmd) {
  Scene scene = load_input(cmd.scene);
  RenderOptions options;
  options.width = cmd.width;
  options.height = cmd.height;
  options.samples = cmd.samples;
  options.shading = cmd.shading;
  Renderer renderer(cmd.threads);
  LinearImage image = renderer.render(scene, options);
  write_png(cmd.output, encode(image, scene.image.encoding));
  return kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"illum: a CPU renderer of the classical illumination and shading pipeline"};
  app.set_version_flag("--version", std::string("illum ") + ILLUM_VERSION);
  app.require_subcommand(1);

  RenderCommand render;
  CLI::App* render_cmd =
      app.add_subcommand("render", "Render a scene file (or the built-in demo) to PNG");
  render_cmd->add_option("scene", render.scene,
                         "Scene file (.json), or a model (.obj); none: the demo scene");
  render_cmd->add_option("-o,--output", render.output, "Output PNG file")->capture_default_str();
  render_cmd->add_option("--width", render.width, "Image width in pixels")
      ->check(CLI::Range(1, 16384));
  render_cmd->add_option("--height", render.height, "Image height in pixels")
      ->check(CLI::Range(1, 16384));
  render_cmd->add_option("--shading", render.shading, "flat, gouraud or phong")
      ->transform(CLI::CheckedTransformer(kShadingNames, CLI::ignore_case));
  render_cmd->add_option("--samples", render.samples, "Samples per pixel: 1, 4 or 16")
      ->check(CLI::IsMember({1, 4, 16}));
  render_cmd->add_option("--threads", render.threads, "Worker threads (0: one per core)")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }

  try {
    if (render_cmd->parsed()) return run_render(render);
  } catch (const InputError& e) {
    std::fprintf(stderr, "illum: %s\n", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "illum: %s\n", e.what());
    return kExitFailure;
  }
  return kExitOk;
}
