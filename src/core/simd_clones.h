// Function multi-versioning (GCC, x86-64): a function marked ILLUM_LANES is
// built three times, for the baseline's SSE2, for AVX2 and for AVX-512 (16
// lanes), and the processor's clone is chosen when the program starts. What
// runs inside it must be inlined into it (ILLUM_INLINE) to be built for each
// target. No clone fuses a multiply-add (AVX-512 has FMA, but the project
// builds with -ffp-contract=off): each lane computes the same operations
// either way, so images do not depend on the processor. Not under ThreadSanitizer, whose runtime is
// not up yet when the clones' resolver runs (the program faults before main).
#pragma once

#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && !defined(__SANITIZE_THREAD__)
#define ILLUM_SIMD_CLONES 1
#define ILLUM_INLINE __attribute__((always_inline))
#define ILLUM_LANES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ILLUM_SIMD_CLONES 0
#define ILLUM_INLINE
#define ILLUM_LANES
#endif
