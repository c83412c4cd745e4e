// `illum gallery -o DIR`: the lecture's plates as labelled PNGs and an
// index.html that shows them with a line of explanation each.
#pragma once

#include <filesystem>
#include <functional>

#include "illum/output.h"

namespace illum::gallery {

struct GalleryOptions {
  int panel_width = 320, panel_height = 240;
  int threads = 0;
  std::filesystem::path font = ILLUM_GALLERY_FONT;
  // Called after each panel with (panels done, panels in all).
  std::function<void(int, int)> progress;
  OutputOptions output;
};

// Writes DIR/<plate>.png for every plate and DIR/index.html, all of them
// replaced together once every plate is rendered, or none; the folder is
// made if missing. Throws InputError for a missing font, OutputError when a
// file cannot be written.
void write_gallery(const std::filesystem::path& dir, const GalleryOptions& options);

}  // namespace illum::gallery
