// Shared by the libFuzzer targets: a private folder for inputs that the
// loaders read from files, and the one outcome a bad input may have.
#pragma once

#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace illum::fuzz {

inline const std::filesystem::path& work_dir() {
  static const std::filesystem::path dir = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "illum-fuzz-XXXXXX").string();
    if (!mkdtemp(pattern.data())) std::abort();
    return std::filesystem::path(pattern);
  }();
  return dir;
}

inline std::filesystem::path write_input(const std::string& name, const uint8_t* data,
                                         std::size_t size) {
  std::filesystem::path path = work_dir() / name;
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data), long(size));
  return path;
}

}  // namespace illum::fuzz
