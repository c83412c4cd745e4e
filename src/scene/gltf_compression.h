// Compressed glTF geometry, decoded by Debian's libraries before the loader
// reads the model: KHR_draco_mesh_compression primitives (libdraco) and
// EXT_meshopt_compression buffer views (meshoptimizer). What they decode to
// is put back into the model as plain buffers, views and accessors, so that
// the loader's checked accessor reads see nothing compressed.
#pragma once

#include <tiny_gltf.h>

#include <string>

#include "core/memory_budget.h"

namespace illum {

// The file's bytes (a .glb when `binary`) made readable by tinygltf 2.7,
// which refuses a buffer without data and a primitive's indices without a
// buffer view: each EXT_meshopt_compression fallback buffer without data
// gets a 4-byte placeholder (its views are decoded from their compressed
// buffers instead), and each Draco primitive's "indices" is kept in its
// extension's object until decode_compressed puts it back. Unchanged when
// the file names neither extension.
std::string prepared_for_tinygltf(std::string bytes, bool binary);

// Decodes every EXT_meshopt_compression buffer view and every
// KHR_draco_mesh_compression primitive of `model` in place. The decoded
// sizes, as declared by the JSON, are charged to `memory` (when there is a
// budget) before anything is allocated for them. Throws InputError naming
// `name` and the JSON path of what is corrupt.
void decode_compressed(tinygltf::Model& model, const std::string& name, MemoryLedger* memory);

}  // namespace illum
