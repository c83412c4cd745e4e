// The lecture's figures as the gallery's plates: each a titled grid of
// labelled panels, every panel a render (or a depth map) that shows what the
// lecture says in words.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "illum/image.h"
#include "illum/render.h"

namespace illum::gallery {

struct Panel {
  std::string label;
  // The panel's picture at width x height.
  std::function<Image8(Renderer&, int width, int height)> draw;
};

struct Plate {
  std::string file;  // PNG name in the gallery folder, without extension
  std::string title;
  std::string explanation;  // the line index.html shows
  int columns = 1;
  std::vector<Panel> panels;
};

// The fourteen plates, in the lecture's order.
std::vector<Plate> lecture_plates();

// The spec's additions: a cut-out leaf (mask) and its shadow, crossing
// glass panes (blend), emission (surface_plates.cpp).
std::vector<Plate> surface_plates();

// The environment light: Cook-Torrance by roughness and metallic, the Phong
// family by exponent, lit by a map alone (environment_plates.cpp).
std::vector<Plate> environment_plates();

// The illumination equation term by term, and its sum (equation_plates.cpp).
std::vector<Plate> equation_plates();

// What `illum gallery` draws: the lecture's plates, then the additions'.
std::vector<Plate> gallery_plates();

}  // namespace illum::gallery
