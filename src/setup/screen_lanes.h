// The viewport pass in vector lanes (AVX2 and AVX-512 clones,
// core/simd_clones.h): each vertex's outcode (clip/clip.h) and, where it
// is 0, its snapped screen position, the same bits as outcode() and
// to_screen() give one vertex at a time.
#pragma once

#include <cstddef>
#include <cstdint>

#include "clip/clip.h"
#include "setup/triangle_setup.h"

namespace illum {

// outcodes[i] = outcode(clip[i]) and, where that is 0, screen[i] =
// to_screen(clip[i]), for i < count; screen[i] is left unspecified (but
// written) elsewhere.
void screen_vertex_lanes(const Vec4* clip, std::size_t count, const ClipPlanes& planes,
                         Viewport viewport, uint8_t* outcodes, ScreenVertex* screen);

}  // namespace illum
