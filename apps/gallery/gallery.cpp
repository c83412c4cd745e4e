#include "gallery/gallery.h"

#include <fstream>
#include <sstream>

#include "gallery/plates.h"
#include "gallery/text.h"
#include "illum/error.h"
#include "illum/image.h"
#include "illum/render.h"

namespace illum::gallery {

namespace {

constexpr int kMargin = 12, kTitleHeight = 44, kLabelHeight = 26;
constexpr uint8_t kPaper[3] = {250, 250, 247}, kInk[3] = {25, 25, 30}, kGreyInk[3] = {80, 80, 90};

void blit(Image8& dst, const Image8& src, int x0, int y0) {
  for (int y = 0; y < src.height; ++y)
    for (int x = 0; x < src.width; ++x) {
      const uint8_t* s = src.at(x, y);
      uint8_t* d =
          &dst.rgb[(std::size_t(y0 + y) * std::size_t(dst.width) + std::size_t(x0 + x)) * 3];
      d[0] = s[0], d[1] = s[1], d[2] = s[2];
    }
}

std::string html_escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '&')
      out += "&amp;";
    else
      out += c;
  }
  return out;
}

}  // namespace

void write_gallery(const std::filesystem::path& dir, const GalleryOptions& options) {
  Font font(options.font);
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir.string() + ": cannot make the folder: " + ec.message());
  Renderer renderer(options.threads);
  OutputSet files(options.output);
  std::vector<Plate> plates = gallery_plates();
  int total = 0, done = 0;
  for (const Plate& p : plates) total += int(p.panels.size());
  const int pw = options.panel_width, ph = options.panel_height;
  std::ostringstream html;
  html << "<!DOCTYPE html>\n<html lang=\"en\">\n<head><meta charset=\"utf-8\">"
          "<title>illum: the lecture's gallery</title>\n"
          "<style>body{font-family:sans-serif;max-width:1400px;margin:2em auto;background:#fafaf7}"
          "img{max-width:100%;border:1px solid #ccc}figure{margin:2em 0}</style></head>\n<body>\n"
          "<h1>The lecture's gallery</h1>\n"
          "<p>Each plate is rendered by illum from the scene it describes.</p>\n";
  for (const Plate& plate : plates) {
    const int columns = plate.columns;
    const int rows = (int(plate.panels.size()) + columns - 1) / columns;
    Image8 sheet;
    sheet.width = kMargin + columns * (pw + kMargin);
    sheet.height = kTitleHeight + rows * (ph + kLabelHeight + kMargin) + kMargin / 2;
    sheet.rgb.resize(std::size_t(sheet.width) * std::size_t(sheet.height) * 3);
    for (std::size_t i = 0; i < sheet.rgb.size(); i += 3)
      sheet.rgb[i] = kPaper[0], sheet.rgb[i + 1] = kPaper[1], sheet.rgb[i + 2] = kPaper[2];
    font.draw(sheet, kMargin, 10, plate.title, 24, kInk);
    for (std::size_t k = 0; k < plate.panels.size(); ++k) {
      const Panel& panel = plate.panels[k];
      int x = kMargin + int(k % std::size_t(columns)) * (pw + kMargin);
      int y = kTitleHeight + int(k / std::size_t(columns)) * (ph + kLabelHeight + kMargin);
      blit(sheet, panel.draw(renderer, pw, ph), x, y);
      float size = 15;
      while (size > 9 && font.width(panel.label, size) > pw) size -= 1;
      font.draw(sheet, x + (pw - font.width(panel.label, size)) / 2, y + ph + 5, panel.label, size,
                kGreyInk);
      if (options.progress) options.progress(++done, total);
    }
    files.add(dir / (plate.file + ".png"), png_bytes(sheet));
    html << "<figure><img src=\"" << plate.file << ".png\" alt=\"" << html_escaped(plate.title)
         << "\"><figcaption><b>" << html_escaped(plate.title) << ".</b> "
         << html_escaped(plate.explanation) << "</figcaption></figure>\n";
  }
  html << "</body>\n</html>\n";
  std::string text = html.str();
  files.add(dir / "index.html", std::vector<uint8_t>(text.begin(), text.end()));
  files.commit();
}

}  // namespace illum::gallery
