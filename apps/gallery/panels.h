// What every plate's file builds its panels from: a scene from JSON text,
// and a panel that renders a scene at the panel's size.
#pragma once

#include <memory>
#include <string>

#include "gallery/plates.h"
#include "illum/scene_loader.h"

namespace illum::gallery {

inline Scene scene_from(const std::string& json) {
  return parse_scene(json, "gallery", ".");
}

// A panel that renders `scene` (its own camera, lights and settings).
inline Panel rendered(std::string label, Scene scene) {
  auto shared = std::make_shared<const Scene>(std::move(scene));
  return {std::move(label), [shared](Renderer& renderer, int width, int height) {
            RenderOptions options;
            options.width = width;
            options.height = height;
            return encode(renderer.render(*shared, options), shared->image.encoding);
          }};
}

inline Panel rendered(std::string label, const std::string& json) {
  return rendered(std::move(label), scene_from(json));
}

}  // namespace illum::gallery
