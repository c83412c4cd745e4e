// ILLUM_ASSERT(condition, message): an invariant the code relies on, checked
// in builds without NDEBUG (the debug preset). A failure prints file:line,
// the condition and the message to stderr and aborts, so that a test or a
// debugger stops where the invariant broke rather than at a wrong pixel or a
// corrupted buffer later. With NDEBUG the condition is neither evaluated nor
// compiled to anything, but it is still type-checked, so that a release build
// cannot break the debug one and the names it uses do not become unused.
#pragma once

#include <cstdio>
#include <cstdlib>

namespace illum::detail {

// Cold and out of line: an assertion costs its hot loop one compare.
[[noreturn, gnu::cold, gnu::noinline]] inline void assertion_failed(const char* file, int line,
                                                                    const char* condition,
                                                                    const char* message) {
  std::fprintf(stderr, "%s:%d: assertion failed: %s: %s\n", file, line, condition, message);
  std::abort();
}

}  // namespace illum::detail

#ifndef NDEBUG
#define ILLUM_ASSERT(condition, message)                                                          \
  do {                                                                                            \
    if (!(condition)) ::illum::detail::assertion_failed(__FILE__, __LINE__, #condition, message); \
  } while (false)
#else
#define ILLUM_ASSERT(condition, message)                                          \
  do {                                                                            \
    if (false && !(condition))                                                    \
      ::illum::detail::assertion_failed(__FILE__, __LINE__, #condition, message); \
  } while (false)
#endif
