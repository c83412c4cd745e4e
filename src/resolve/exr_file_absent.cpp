// exr_file.h for builds without OpenEXR (the WebAssembly build, ILLUM_WEB:
// Debian's OpenEXR has no wasm build). Writing is an OutputError, reading an
// InputError naming the file, so a scene with an EXR map says why.
#include "illum/error.h"
#include "resolve/exr_file.h"

namespace illum {

namespace {
const char* const kNoExr = "OpenEXR is not in this build (no wasm OpenEXR)";
}

std::vector<uint8_t> exr_bytes(const LinearImage& /*image*/) {
  throw OutputError(kNoExr);
}

LinearImage read_exr_bytes(std::string_view /*bytes*/, const std::string& name,
                           const ExrReserve& /*reserve*/) {
  throw InputError(name, "", kNoExr);
}

LinearImage read_exr(const std::filesystem::path& path, const ExrReserve& reserve) {
  return read_exr_bytes({}, path.string(), reserve);
}

}  // namespace illum
