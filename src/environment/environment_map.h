// Decoding an environment map's bytes, for loaders that read files
// themselves (the scene parser, through its FileAccess and memory budget).
#pragma once

#include <memory>
#include <string>

#include "illum/environment.h"
#include "illum/texture.h"

namespace illum {

// The map in `bytes`, from the file `name`; `reserve`, when given, is told
// the size and the bytes the map and its prefiltered levels will take
// before anything is decoded. Throws InputError naming `name`.
std::shared_ptr<const EnvironmentMap> decode_environment_map(
    const std::string& name, const std::string& bytes, const TextureReservation& reserve = {});

}  // namespace illum
