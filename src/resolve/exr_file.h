// OpenEXR files (Debian libopenexr-dev): linear light as 32-bit floats, with
// nothing clamped or encoded, so that values above 1 (highlights, emission,
// a sky) and below 0 survive a round trip exactly.
//
// Writing: what `illum render -o out.exr` and illum::write_image produce.
// Reading: for images a scene names (an environment map), as linear RGB.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "illum/image.h"

namespace illum {

// A scan-line EXR file of `image`: channels R, G and B as 32-bit floats
// (FLOAT), ZIP-compressed (lossless), the data window [0, w) x [0, h), rows
// top to bottom as LinearImage has them. The same image gives the same bytes.
// Throws OutputError for an empty image (EXR cannot hold one).
std::vector<uint8_t> exr_bytes(const LinearImage& image);

// What read_exr refuses before allocating the pixels: more than this many on
// a side (the texture limit, illum/texture.h).
inline constexpr int kMaxExrSide = 16384;

// The first part of an EXR file as linear RGB floats, whatever the file holds:
// HALF, FLOAT or UINT channels, scan lines or tiles, any compression, a data
// window anywhere (its top-left pixel becomes (0, 0)). Channels R, G and B are
// read; one that is missing reads 0, and a file with a luminance channel Y but
// no R, G or B reads as grey. Any other failure (not an EXR file, truncated,
// deep data, a side above kMaxExrSide) is an InputError naming the file.
//
// read_exr reads the file itself (a regular file of at most
// kMaxImageFileBytes, src/core/read_file.h); read_exr_bytes decodes bytes
// that the caller read (through a FileAccess, say), `name` naming them in
// messages. `reserve`, when given, is told the size and the bytes the pixels
// will take (width * height * 12) from the header, before they are
// allocated, and may throw to refuse them (a MemoryLedger's charge: a small
// compressed file can claim 16384 x 16384 pixels, 3 GiB).
using ExrReserve = std::function<void(int width, int height, std::uint64_t bytes)>;
LinearImage read_exr(const std::filesystem::path& path, const ExrReserve& reserve = {});
LinearImage read_exr_bytes(std::string_view bytes, const std::string& name,
                           const ExrReserve& reserve = {});

}  // namespace illum
