// The PLY and STL loaders: the same bytes are given to
// each, as a .ply and as a .stl, so that one corpus reaches both.
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "illum/error.h"
#include "scene/ply_stl_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, std::size_t size) {
  using namespace illum;
  auto ply = fuzz::write_input("fuzz.ply", data, size);
  auto stl = fuzz::write_input("fuzz.stl", data, size);
  try {
    load_ply(ply, "fuzz.ply");
  } catch (const InputError&) {
  }
  try {
    load_stl(stl, "fuzz.stl");
  } catch (const InputError&) {
  }
  return 0;
}
