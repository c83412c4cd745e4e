#include "setup/screen_lanes.h"

#include "core/simd_clones.h"

namespace illum {

ILLUM_LANES void screen_vertex_lanes(const Vec4* __restrict clip, std::size_t count,
                                     const ClipPlanes& planes, Viewport viewport,
                                     uint8_t* __restrict outcodes,
                                     ScreenVertex* __restrict screen) {
  // Every vertex snapped, whatever its outcode (to_screen gives some vertex
  // outside the band, never read): a branch would keep the loop scalar.
  for (std::size_t i = 0; i < count; ++i) {
    outcodes[i] = uint8_t(outcode(clip[i], planes));
    screen[i] = to_screen(clip[i], viewport);
  }
}

}  // namespace illum
