// The check every PNG that stb_image decodes goes through first (texture
// maps, environment maps): see check_png_fits_its_file in texture.cpp.
#pragma once

#include <cstddef>
#include <string>

namespace illum {

// Throws InputError naming `name` when the bytes are a PNG whose chunks
// claim more bytes than the file has, or whose w x h rows its compressed
// data cannot hold; returns for anything else (another format included).
void check_png_fits_its_file(const std::string& name, const unsigned char* bytes, std::size_t size,
                             int w, int h);

}  // namespace illum
