// The OBJ and MTL loader: the input is an OBJ, and after a line "#MTL" the
// MTL file that its `mtllib fuzz.mtl` names.
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "illum/error.h"
#include "scene/obj_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  std::string text(reinterpret_cast<const char*>(data), size);
  std::size_t split = text.find("\n#MTL\n");
  std::string obj = text.substr(0, split);
  std::string mtl = split == std::string::npos ? std::string() : text.substr(split + 6);
  fuzz::write_input("fuzz.mtl", reinterpret_cast<const uint8_t*>(mtl.data()), mtl.size());
  auto path =
      fuzz::write_input("fuzz.obj", reinterpret_cast<const uint8_t*>(obj.data()), obj.size());
  try {
    load_obj(path, "fuzz.obj");
  } catch (const InputError&) {
  }
  return 0;
}
