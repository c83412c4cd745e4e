// Copies of floats that bypass the cache, for buffers written once and not
// read again soon: caching them would first read each line from memory and
// evict what the rest of the frame needs.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace illum {

// Copies `count` floats from `from` to `to`, the aligned part with
// non-temporal stores. Call stream_fence() before anything else reads `to`.
inline void stream_floats(const float* from, float* to, std::size_t count) {
#if defined(__SSE2__)
  std::size_t i = 0;
  for (; i < count && reinterpret_cast<std::uintptr_t>(to + i) % 16 != 0; ++i) to[i] = from[i];
  for (; i + 4 <= count; i += 4) _mm_stream_ps(to + i, _mm_loadu_ps(from + i));
  for (; i < count; ++i) to[i] = from[i];
#else
  std::copy_n(from, count, to);
#endif
}

// Orders the streamed stores before whatever reads them next (they are
// weakly ordered, even for the thread that made them).
inline void stream_fence() {
#if defined(__SSE2__)
  _mm_sfence();
#endif
}

}  // namespace illum
