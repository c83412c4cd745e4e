// The yardstick's yardstick: the simplest program a user would give
// llvmpipe for a one-object Gouraud scene. One interleaved vertex buffer
// and one index buffer uploaded once, the lights written out in the vertex
// shader, an RGBA8 or SRGB8_ALPHA8 colour target with 32-bit float depth,
// glFinish after each frame. versus_llvmpipe's chosen program must stay
// within 1.3x of it (issue 17).
#pragma once

#include "../tests/gl_reference.h"
#include "illum/scene.h"

namespace illum::bench {

class MinimalGouraud {
 public:
  // In the current OpenGL context; throws unless the scene is one object
  // under Gouraud shading without shadows.
  MinimalGouraud(const Scene& scene, const std::vector<Light>& lights, const Camera& camera,
                 const Mat4& clip_from_world, int width, int height);
  ~MinimalGouraud();
  MinimalGouraud(const MinimalGouraud&) = delete;
  MinimalGouraud& operator=(const MinimalGouraud&) = delete;

  void draw();
  unsigned framebuffer() const { return target_.framebuffer; }

 private:
  const Scene& scene_;
  int width_, height_;
  int count_ = 0;
  unsigned program_ = 0, array_ = 0, buffers_[2] = {};
  test::ColourTarget target_;
};

}  // namespace illum::bench
