// The stages' AVX-512 paths (the rasterizer's walk, setup's lanes), chosen
// at run time: built with GCC on x86-64 only, and not under
// ThreadSanitizer, like the lighting's clones (core/simd_clones.h). A
// function marked ILLUM_AVX512 is compiled for AVX-512 whatever the
// baseline; it runs only where best_raster_lanes() (setup/triangle_setup.h)
// says so.
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
#define ILLUM_HAS_AVX512_PATHS 1
#define ILLUM_AVX512 __attribute__((target("avx512f,avx512dq,avx512bw,avx512vl")))
#include <immintrin.h>
// Around code with the unmasked intrinsics: GCC 12 takes their undefined
// source lanes for uninitialized reads (a false warning, gone in GCC 13).
#define ILLUM_AVX512_WARNINGS_OFF                                                            \
  _Pragma("GCC diagnostic push") _Pragma("GCC diagnostic ignored \"-Wmaybe-uninitialized\"") \
      _Pragma("GCC diagnostic ignored \"-Wuninitialized\"")
#define ILLUM_AVX512_WARNINGS_ON _Pragma("GCC diagnostic pop")
#else
#define ILLUM_HAS_AVX512_PATHS 0
#endif
