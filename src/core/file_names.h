// File names as illum tells formats apart: by extension, whatever its case.
#pragma once

#include <cctype>
#include <filesystem>
#include <string>

namespace illum {

// ".OBJ" for "Box.OBJ" is ".obj"; "" when the name has no extension. Only
// ASCII letters change: the extensions illum knows are ASCII.
inline std::string lower_case_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  for (char& ch : ext) ch = char(std::tolower(static_cast<unsigned char>(ch)));
  return ext;
}

}  // namespace illum
