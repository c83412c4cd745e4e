// The WebAssembly module's interface (web/worker.js calls it): a scene as
// JSON text in, an RGBA8 image out. The scene goes through the library's
// own parser and renderer, so the page shows what `illum render` writes,
// and a bad scene's message is the command line's, with its JSON path.
//
// Plain extern "C" functions (no embind): the worker passes the text as a
// UTF-8 C string and reads the pixels straight out of the module's memory.
#include <emscripten/emscripten.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "illum/aov.h"
#include "illum/error.h"
#include "illum/image.h"
#include "illum/render.h"
#include "illum/scene_loader.h"

namespace {

// One renderer for the module's life: its frame memory is kept from frame
// to frame, so moving a slider allocates nothing.
struct WebState {
  std::unique_ptr<illum::Renderer> renderer;
  illum::LinearImage linear;
  std::vector<uint8_t> rgba;
  int width = 0, height = 0;
  double frame_ms = 0;   // parse + render + encode
  double render_ms = 0;  // Renderer::render alone, as `illum bench` times it
  std::string error;
  std::string camera_json;  // the camera the last frame used, framed or the scene's
  // The last shadow_map request's faces, side by side.
  std::vector<uint8_t> shadow_rgba;
  int shadow_width = 0, shadow_height = 0;
};

// The module's memory ends at 2 GiB (web/CMakeLists.txt): a scene asking
// for more than this is refused by the library's budget, with a message,
// before the module runs out of memory.
constexpr std::uint64_t kMemoryBudget = std::uint64_t(1536) << 20;

WebState& state() {
  static WebState s;
  return s;
}

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}

// The encoded image (the spec's image.encoding, as the PNG has it) with an
// opaque alpha, the layout of a canvas's ImageData.
void store_rgba(WebState& s, const illum::Image8& image) {
  s.width = image.width;
  s.height = image.height;
  s.rgba.resize(std::size_t(image.width) * std::size_t(image.height) * 4);
  for (std::size_t i = 0, n = image.rgb.size() / 3; i < n; ++i) {
    s.rgba[4 * i] = image.rgb[3 * i];
    s.rgba[4 * i + 1] = image.rgb[3 * i + 1];
    s.rgba[4 * i + 2] = image.rgb[3 * i + 2];
    s.rgba[4 * i + 3] = 255;
  }
}

// Nine significant digits: a float read back from it is the same float.
std::string number_json(float v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", double(v));
  return text;
}

std::string vec3_json(const illum::Vec3& v) {
  return "[" + number_json(v.x) + "," + number_json(v.y) + "," + number_json(v.z) + "]";
}

// The spec's camera block of `camera`: the page orbits a framed camera
// (a scene or a model without one) by adopting it.
std::string camera_json(const illum::Camera& camera) {
  return "{\"position\":" + vec3_json(camera.position) + ",\"target\":" + vec3_json(camera.target) +
         ",\"up\":" + vec3_json(camera.up) + ",\"fov_y\":" + number_json(camera.fov_y) +
         ",\"near\":" + number_json(camera.near) + ",\"far\":" + number_json(camera.far) + "}";
}

// Shadow map faces are shown at most this many texels on a side.
constexpr int kShadowThumbnail = 256;

// `faces` (one, or a cube map's six) side by side in s.shadow_rgba, each
// sampled down to kShadowThumbnail texels on a side (nearest texel).
void store_shadow_faces(WebState& s, const std::vector<const illum::Image8*>& faces) {
  int side = std::min(faces[0]->width, kShadowThumbnail);
  s.shadow_width = side * int(faces.size());
  s.shadow_height = side;
  s.shadow_rgba.assign(std::size_t(s.shadow_width) * std::size_t(side) * 4, 255);
  for (std::size_t f = 0; f < faces.size(); ++f)
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x) {
        const uint8_t* texel =
            faces[f]->at(x * faces[f]->width / side, y * faces[f]->height / side);
        uint8_t* out = &s.shadow_rgba[(std::size_t(y) * std::size_t(s.shadow_width) +
                                       f * std::size_t(side) + std::size_t(x)) *
                                      4];
        out[0] = out[1] = out[2] = texel[0];
      }
}

}  // namespace

extern "C" {

// Creates the renderer with `threads` workers (<= 0: one per core, which
// in a threaded module are the pool's pre-started Web Workers).
EMSCRIPTEN_KEEPALIVE int illum_web_init(int threads) {
  state().renderer = std::make_unique<illum::Renderer>(threads);
  return state().renderer->threads();
}

// Parses and renders the scene `json_text`; `file` names it in messages.
// `term`: "" for the image, or an AOV's name (illum/aov.h: "ambient",
// "diffuse", ...) for that term alone, shown as its PNG would show it.
// Returns 1 with the image stored, or 0 with illum_web_error() saying why
// (an InputError's message names the file and the JSON path).
EMSCRIPTEN_KEEPALIVE int illum_web_render(const char* json_text, const char* file,
                                          const char* term) {
  WebState& s = state();
  s.error.clear();
  try {
    if (!s.renderer) illum_web_init(0);
    auto start = std::chrono::steady_clock::now();
    illum::LoadLimits limits;
    limits.max_memory = kMemoryBudget;
    illum::Scene scene = illum::parse_scene(json_text, file, ".", limits);
    illum::RenderOptions options;
    options.max_memory = kMemoryBudget;
    const std::optional<illum::Aov> aov = illum::aov_from_name(term);
    if (*term && !aov) throw illum::InputError(file, "", std::string("no term named ") + term);
    if (aov) options.aovs = {*aov};
    auto render_start = std::chrono::steady_clock::now();
    s.renderer->render(scene, options, s.linear);
    s.render_ms = ms_since(render_start);
    s.camera_json =
        camera_json(illum::resolve_camera(scene, scene.image.width, scene.image.height));
    if (aov) {
      // Its image, or black where the scene has no such image (visibility
      // without a shadowed light).
      const illum::AovImages& aovs = s.renderer->aov_images();
      illum::LinearImage shown =
          aovs.images.empty() ? illum::LinearImage{s.linear.width, s.linear.height,
                                                   std::vector<illum::Rgb>(s.linear.pixels.size())}
                              : illum::aov_for_display(aovs.images[0], aovs);
      store_rgba(s, illum::encode(shown, illum::aov_is_light(*aov) ? scene.image.encoding
                                                                   : illum::Encoding::linear));
    } else {
      store_rgba(s, illum::encode(s.linear, scene.image.encoding));
    }
    s.frame_ms = ms_since(start);
    return 1;
  } catch (const std::exception& e) {
    s.error = e.what();
  } catch (...) {
    s.error = "unknown failure";
  }
  return 0;
}

// The last frame's shadow map of light `light` (the lecture's scene as seen
// from the light; near black, far white) into illum_web_shadow_pixels():
// returns its faces (1, or 6 for a point light's cube map), 0 when the
// light casts no shadow.
EMSCRIPTEN_KEEPALIVE int illum_web_shadow_map(int light) {
  WebState& s = state();
  if (!s.renderer) return 0;
  const std::vector<illum::NamedImage> images = s.renderer->shadow_map_images();
  const std::string name = "light" + std::to_string(light);
  std::vector<const illum::Image8*> faces;
  for (const illum::NamedImage& image : images)
    if (image.name == name || image.name.rfind(name + "_", 0) == 0) faces.push_back(&image.image);
  if (faces.empty()) return 0;
  store_shadow_faces(s, faces);
  return int(faces.size());
}
EMSCRIPTEN_KEEPALIVE const uint8_t* illum_web_shadow_pixels() {
  return state().shadow_rgba.data();
}
EMSCRIPTEN_KEEPALIVE int illum_web_shadow_width() {
  return state().shadow_width;
}
EMSCRIPTEN_KEEPALIVE int illum_web_shadow_height() {
  return state().shadow_height;
}

EMSCRIPTEN_KEEPALIVE const char* illum_web_error() {
  return state().error.c_str();
}
EMSCRIPTEN_KEEPALIVE const uint8_t* illum_web_pixels() {
  return state().rgba.data();
}
EMSCRIPTEN_KEEPALIVE int illum_web_width() {
  return state().width;
}
EMSCRIPTEN_KEEPALIVE int illum_web_height() {
  return state().height;
}
// The last frame's parse + render + encode, in milliseconds.
EMSCRIPTEN_KEEPALIVE double illum_web_frame_ms() {
  return state().frame_ms;
}
EMSCRIPTEN_KEEPALIVE const char* illum_web_camera() {
  return state().camera_json.c_str();
}
EMSCRIPTEN_KEEPALIVE double illum_web_render_ms() {
  return state().render_ms;
}
EMSCRIPTEN_KEEPALIVE const char* illum_web_demo_scene() {
  static const std::string text(illum::demo_scene_json());
  return text.c_str();
}

}  // extern "C"
