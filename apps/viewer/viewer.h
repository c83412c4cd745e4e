// `illum view`: a desktop window (SDL2) showing the software-rendered frame,
// with an orbiting camera and the keys of view_state.h.
#pragma once

#include "illum/scene.h"

namespace illum::viewer {

struct ViewerOptions {
  int width = 640, height = 480;
  int threads = 0;
};

// Runs until the window is closed or q / Esc is pressed. Throws OutputError
// when no window can be opened: no display, or only SDL's offscreen or dummy
// video driver, which show nothing.
void run(const Scene& scene, const std::string& name, const ViewerOptions& options);

}  // namespace illum::viewer
