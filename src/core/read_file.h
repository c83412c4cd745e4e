// Every file illum reads (scenes, models, MTL libraries, glTF buffers and
// images, textures) comes through here: only regular files, and never more
// than the caller's limit, counted while reading. A FIFO would block the
// open or the read forever, and a device such as /dev/zero never ends.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace illum {

// Limits of what a file may hold (docs/spec-notes.md, "Limits").
constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t(64) << 20;
constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t(2) << 30;
// stb_image takes an int for the size of what it decodes.
constexpr std::uintmax_t kMaxImageFileBytes = std::uintmax_t(1) << 30;

enum class Pipes { refuse, allow };

// The bytes of the file at `path`, or an InputError naming `name`: "cannot
// open file", "not a regular file (a FIFO)", "larger than 64 MiB". With
// Pipes::allow, a pipe that is already open (/dev/stdin, a shell's <(...))
// is read too; a named FIFO never is.
std::string read_regular_file(const std::filesystem::path& path, const std::string& name,
                              std::uintmax_t max_bytes, Pipes pipes = Pipes::refuse);

// Whether `path` names anything at all, without opening it (opening a FIFO
// would block).
bool path_exists(const std::filesystem::path& path);

}  // namespace illum
