// Labels on the gallery's plates: text drawn with a TrueType font through
// stb_truetype (Debian libstb-dev; the font from fonts-dejavu-core).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "illum/image.h"

namespace illum::gallery {

class Font {
 public:
  // Throws InputError naming the file when it cannot be read as a font.
  explicit Font(const std::filesystem::path& file);

  // The advance width of `text` at `pixel_height`, in pixels.
  int width(const std::string& text, float pixel_height) const;

  // Draws `text` (ASCII and Latin-1 code points, given as UTF-8) with its
  // top-left corner at (x, y), blending `color` by the glyphs' coverage.
  void draw(Image8& image, int x, int y, const std::string& text, float pixel_height,
            const uint8_t color[3]) const;

 private:
  std::vector<unsigned char> data_;
  std::vector<unsigned char> info_;  // stbtt_fontinfo, kept opaque here
};

}  // namespace illum::gallery
