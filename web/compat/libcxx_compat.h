// What the library uses of C++20's standard library and Emscripten 3.1.6's
// libc++ (LLVM 13) lacks, given to every file of the WebAssembly build
// (-include, cmake/web_dependencies.cmake): std::bit_cast, and std::from_chars
// for float and double (the PLY and STL readers'). Each is defined only when
// the library does not have it, so a newer Emscripten uses its own.
#pragma once

#include <cerrno>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <type_traits>
#include <version>

#if !defined(__cpp_lib_bit_cast)
namespace std {
template <class To, class From>
requires(sizeof(To) == sizeof(From) && is_trivially_copyable_v<To> &&
         is_trivially_copyable_v<From>) constexpr To bit_cast(const From& from) noexcept {
  return __builtin_bit_cast(To, from);
}
}  // namespace std
#endif

#if defined(_LIBCPP_VERSION) && _LIBCPP_VERSION < 14000
namespace illum_compat {
// from_chars's grammar through strtod: no leading space or '+', and
// no hexadecimal (from_chars reads "0x1p3" as 0 followed by "x1p3"). The
// number is copied out first: strtod needs a terminated string.
template <class T>
std::from_chars_result parse_floating(const char* first, const char* last, T& value) {
  char buffer[128];
  std::size_t n =
      std::size_t(last - first) < sizeof buffer - 1 ? std::size_t(last - first) : sizeof buffer - 1;
  std::memcpy(buffer, first, n);
  buffer[n] = '\0';
  const char* digits = buffer + (buffer[0] == '-' ? 1 : 0);
  if (*digits == '+' || *digits == ' ' || (*digits >= '\t' && *digits <= '\r'))
    return {first, std::errc::invalid_argument};
  if (digits[0] == '0' && (digits[1] == 'x' || digits[1] == 'X'))
    n = std::size_t(digits - buffer) + 1;
  buffer[n] = '\0';
  char* end = nullptr;
  errno = 0;
  T parsed = std::is_same_v<T, float> ? T(std::strtof(buffer, &end)) : T(std::strtod(buffer, &end));
  if (end == buffer) return {first, std::errc::invalid_argument};
  const char* stop = first + (end - buffer);
  if (errno == ERANGE) return {stop, std::errc::result_out_of_range};
  value = parsed;
  return {stop, std::errc()};
}
}  // namespace illum_compat

namespace std {
inline from_chars_result from_chars(const char* first, const char* last, float& value) {
  return illum_compat::parse_floating(first, last, value);
}
inline from_chars_result from_chars(const char* first, const char* last, double& value) {
  return illum_compat::parse_floating(first, last, value);
}
}  // namespace std
#endif
