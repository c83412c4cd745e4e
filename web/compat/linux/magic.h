// Emscripten has no Linux headers: the one constant src/core/read_file.cpp
// reads (a pipe's file system, whose files are not sized), as Linux has it.
// No Emscripten file system reports it, so no file is taken for a pipe.
#pragma once
#define PIPEFS_MAGIC 0x50495045
