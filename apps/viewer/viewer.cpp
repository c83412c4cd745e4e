#include "viewer/viewer.h"

#include <SDL.h>

#include <chrono>
#include <cstdlib>
#include <memory>

#include "gallery/text.h"
#include "illum/error.h"
#include "illum/image.h"
#include "illum/render.h"
#include "viewer/view_state.h"

namespace illum::viewer {

namespace {

template <class T, void (*Destroy)(T*)>
struct SdlDeleter {
  void operator()(T* p) const { Destroy(p); }
};
using WindowPtr = std::unique_ptr<SDL_Window, SdlDeleter<SDL_Window, SDL_DestroyWindow>>;
using RendererPtr = std::unique_ptr<SDL_Renderer, SdlDeleter<SDL_Renderer, SDL_DestroyRenderer>>;
using TexturePtr = std::unique_ptr<SDL_Texture, SdlDeleter<SDL_Texture, SDL_DestroyTexture>>;

int key_of(SDL_Keycode k) {
  switch (k) {
    case SDLK_LEFT:
      return kLeft;
    case SDLK_RIGHT:
      return kRight;
    case SDLK_UP:
      return kUp;
    case SDLK_DOWN:
      return kDown;
    default:
      return k >= 32 && k < 127 ? int(k) : 0;
  }
}

// Text on a dark band, so that it reads over any picture.
void overlay(Image8& image, const gallery::Font& font, int y, const std::string& text) {
  constexpr uint8_t kWhite[3] = {235, 235, 235};
  int w = std::min(image.width, font.width(text, 14) + 12);
  for (int row = y; row < std::min(image.height, y + 19); ++row)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &image.rgb[(std::size_t(row) * std::size_t(image.width) + std::size_t(x)) * 3];
      for (int c = 0; c < 3; ++c) p[c] = uint8_t(p[c] / 4);
    }
  font.draw(image, 6, y + 1, text, 14, kWhite);
}

bool is_set(const char* variable) {
  const char* value = std::getenv(variable);
  return value && *value;
}

// SDL without a display falls back to its offscreen or dummy driver, where
// the window exists for no one and the viewer would wait forever for input.
// Without DISPLAY or WAYLAND_DISPLAY it is not even started, unless
// SDL_VIDEODRIVER names a driver (KMSDRM draws on the console).
void require_a_display() {
  if (!is_set("DISPLAY") && !is_set("WAYLAND_DISPLAY") && !is_set("SDL_VIDEODRIVER"))
    throw OutputError("cannot open a window: no display (DISPLAY and WAYLAND_DISPLAY are not set)");
}

void require_a_real_driver() {
  const char* driver = SDL_GetCurrentVideoDriver();
  std::string name = driver ? driver : "";
  if (name.empty() || name == "offscreen" || name == "dummy")
    throw OutputError("cannot open a window: no display (SDL's video driver \"" + name +
                      "\" draws nowhere)");
}

// The frame, or the AOV `shown` as an image file shows it: a term or the
// albedo encoded as the image, a normal or depth as data.
Image8 render_shown(Renderer& renderer, const Scene& scene, RenderOptions options,
                    std::optional<Aov> shown) {
  if (shown) options.aovs = {*shown};
  const LinearImage image = renderer.render(scene, options);
  if (!shown) return encode(image, scene.image.encoding);
  const AovImages& aovs = renderer.aov_images();
  return encode(aov_for_display(aovs.images.at(0), aovs),
                aov_is_light(*shown) ? scene.image.encoding : Encoding::linear);
}

}  // namespace

void run(const Scene& scene, const std::string& name, const ViewerOptions& options) {
  require_a_display();
  gallery::Font font(ILLUM_GALLERY_FONT);
  if (SDL_Init(SDL_INIT_VIDEO) != 0)
    throw OutputError(std::string("cannot open a window: ") + SDL_GetError());
  struct Quit {
    ~Quit() { SDL_Quit(); }
  } quit;
  require_a_real_driver();
  const int w = options.width, h = options.height;
  WindowPtr window(SDL_CreateWindow(("illum view: " + name).c_str(), SDL_WINDOWPOS_CENTERED,
                                    SDL_WINDOWPOS_CENTERED, w, h, 0));
  if (!window) throw OutputError(std::string("cannot open a window: ") + SDL_GetError());
  RendererPtr screen(SDL_CreateRenderer(window.get(), -1, SDL_RENDERER_SOFTWARE));
  if (!screen) throw OutputError(std::string("cannot draw in the window: ") + SDL_GetError());
  TexturePtr frame(
      SDL_CreateTexture(screen.get(), SDL_PIXELFORMAT_RGB24, SDL_TEXTUREACCESS_STREAMING, w, h));
  if (!frame) throw OutputError(std::string("cannot draw in the window: ") + SDL_GetError());

  Renderer renderer(options.threads);
  ViewState state = initial_state(scene, w, h);
  std::size_t triangles = 0;
  for (const Instance& i : scene.instances) triangles += i.mesh->triangle_count();
  RenderOptions size;
  size.width = w;
  size.height = h;
  size.samples = 1;
  bool dirty = true, running = true;
  double frame_ms = 0;
  long frames = 0;
  int drag = 0;  // the mouse button held: SDL_BUTTON_LEFT orbits, others pan
  while (running) {
    SDL_Event e;
    // Wait for input while the picture is current; then take every event
    // that is queued before drawing once.
    bool have = dirty ? SDL_PollEvent(&e) : SDL_WaitEvent(&e);
    for (; have; have = SDL_PollEvent(&e)) {
      switch (e.type) {
        case SDL_QUIT:
          running = false;
          break;
        case SDL_KEYDOWN:
          if (e.key.keysym.sym == SDLK_q || e.key.keysym.sym == SDLK_ESCAPE)
            running = false;
          else
            dirty |= press(state, key_of(e.key.keysym.sym));
          break;
        case SDL_MOUSEBUTTONDOWN:
          drag = e.button.button;
          break;
        case SDL_MOUSEBUTTONUP:
          drag = 0;
          break;
        case SDL_MOUSEMOTION:
          if (drag == SDL_BUTTON_LEFT)
            state.camera.orbit(float(e.motion.xrel), float(e.motion.yrel));
          else if (drag)
            state.camera.pan(float(e.motion.xrel), float(e.motion.yrel), h);
          dirty |= drag != 0;
          break;
        case SDL_MOUSEWHEEL:
          state.camera.zoom(float(e.wheel.y));
          dirty = true;
          break;
        case SDL_WINDOWEVENT:
          dirty |= e.window.event == SDL_WINDOWEVENT_EXPOSED;
          break;
        default:
          break;
      }
    }
    if (!running || !dirty) continue;
    auto start = std::chrono::steady_clock::now();
    Image8 image = render_shown(renderer, view_scene(scene, state), size, shown_aov(state));
    frame_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    overlay(image, font, 0, status_line(state, frame_ms, triangles) + "   h: help");
    if (state.help) {
      std::vector<std::string> lines = help_lines();
      for (std::size_t i = 0; i < lines.size(); ++i)
        overlay(image, font, 24 + int(i) * 19, lines[i]);
    }
    SDL_UpdateTexture(frame.get(), nullptr, image.rgb.data(), w * 3);
    SDL_RenderCopy(screen.get(), frame.get(), nullptr, nullptr);
    SDL_RenderPresent(screen.get());
    // The frame count in the title lets a test wait for a key's frame.
    SDL_SetWindowTitle(
        window.get(),
        ("illum view: " + name + " (frame " + std::to_string(++frames) + ")").c_str());
    dirty = false;
  }
}

}  // namespace illum::viewer
