// Which files a load may read: anywhere (the default: users keep textures
// in sibling folders), or only inside one folder (`illum render --confine
// DIR`, for servers that render what strangers upload). An explicit value
// that loaders carry, never global state.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "core/read_file.h"

namespace illum {

class FileAccess {
 public:
  FileAccess() = default;  // anywhere
  // Only inside `folder` (resolved once, symlinks followed). Throws
  // InputError when it is not a folder.
  explicit FileAccess(const std::optional<std::filesystem::path>& folder);

  // `path` as it is to be opened: with symlinks and ".." resolved when
  // confined. Throws InputError naming `name` for a path with a NUL byte
  // (the system would read only what comes before it) and, when confined,
  // for a path that resolves outside the folder.
  std::filesystem::path check(const std::filesystem::path& path, const std::string& name) const;

  // read_regular_file of the checked path.
  std::string read(const std::filesystem::path& path, const std::string& name,
                   std::uintmax_t max_bytes, Pipes pipes = Pipes::refuse) const;

  const std::optional<std::filesystem::path>& folder() const { return folder_; }

 private:
  std::optional<std::filesystem::path> folder_;
};

}  // namespace illum
