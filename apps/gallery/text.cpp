#include "gallery/text.h"

#define STB_TRUETYPE_IMPLEMENTATION
#include <stb_truetype.h>

#include <algorithm>
#include <fstream>

#include "illum/error.h"

namespace illum::gallery {

namespace {

// UTF-8 to code points; bytes that are not valid UTF-8 stand for themselves.
std::vector<int> code_points(const std::string& text) {
  std::vector<int> out;
  for (std::size_t i = 0; i < text.size();) {
    auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0xc0 && c < 0xe0 && i + 1 < text.size()) {
      out.push_back((c & 0x1f) << 6 | (static_cast<unsigned char>(text[i + 1]) & 0x3f));
      i += 2;
    } else if (c >= 0xe0 && c < 0xf0 && i + 2 < text.size()) {
      out.push_back((c & 0x0f) << 12 | (static_cast<unsigned char>(text[i + 1]) & 0x3f) << 6 |
                    (static_cast<unsigned char>(text[i + 2]) & 0x3f));
      i += 3;
    } else {
      out.push_back(c);
      i += 1;
    }
  }
  return out;
}

}  // namespace

Font::Font(const std::filesystem::path& file) : info_(sizeof(stbtt_fontinfo)) {
  std::ifstream in(file, std::ios::binary);
  data_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  auto* info = reinterpret_cast<stbtt_fontinfo*>(info_.data());
  if (data_.empty() ||
      !stbtt_InitFont(info, data_.data(), stbtt_GetFontOffsetForIndex(data_.data(), 0)))
    throw InputError(file.string(), "", "cannot read the font (Debian fonts-dejavu-core)");
}

int Font::width(const std::string& text, float pixel_height) const {
  const auto* info = reinterpret_cast<const stbtt_fontinfo*>(info_.data());
  float scale = stbtt_ScaleForPixelHeight(info, pixel_height);
  float x = 0;
  std::vector<int> cps = code_points(text);
  for (std::size_t i = 0; i < cps.size(); ++i) {
    int advance, bearing;
    stbtt_GetCodepointHMetrics(info, cps[i], &advance, &bearing);
    x += float(advance) * scale;
    if (i + 1 < cps.size())
      x += scale * float(stbtt_GetCodepointKernAdvance(info, cps[i], cps[i + 1]));
  }
  return int(std::ceil(x));
}

void Font::draw(Image8& image, int x, int y, const std::string& text, float pixel_height,
                const uint8_t color[3]) const {
  const auto* info = reinterpret_cast<const stbtt_fontinfo*>(info_.data());
  float scale = stbtt_ScaleForPixelHeight(info, pixel_height);
  int ascent, descent, gap;
  stbtt_GetFontVMetrics(info, &ascent, &descent, &gap);
  int baseline = y + int(std::lround(float(ascent) * scale));
  float pen = float(x);
  std::vector<int> cps = code_points(text);
  for (std::size_t i = 0; i < cps.size(); ++i) {
    int w, h, xoff, yoff;
    unsigned char* glyph = stbtt_GetCodepointBitmapSubpixel(
        info, scale, scale, pen - std::floor(pen), 0, cps[i], &w, &h, &xoff, &yoff);
    for (int gy = 0; gy < h; ++gy)
      for (int gx = 0; gx < w; ++gx) {
        int px = int(std::floor(pen)) + xoff + gx, py = baseline + yoff + gy;
        if (px < 0 || py < 0 || px >= image.width || py >= image.height) continue;
        float a = float(glyph[gy * w + gx]) / 255.0f;
        uint8_t* p = &image.rgb[(std::size_t(py) * std::size_t(image.width) + std::size_t(px)) * 3];
        for (int c = 0; c < 3; ++c)
          p[c] = uint8_t(std::lround(float(p[c]) * (1 - a) + float(color[c]) * a));
      }
    stbtt_FreeBitmap(glyph, nullptr);
    int advance, bearing;
    stbtt_GetCodepointHMetrics(info, cps[i], &advance, &bearing);
    pen += float(advance) * scale;
    if (i + 1 < cps.size())
      pen += scale * float(stbtt_GetCodepointKernAdvance(info, cps[i], cps[i + 1]));
  }
}

}  // namespace illum::gallery
