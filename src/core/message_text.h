// Text that goes into error messages comes from the input: a JSON string
// may hold a megabyte or control bytes, a parser may echo binary bytes. What
// reaches the terminal is one short printable line: values cut, bytes escaped.
#pragma once

#include <string>
#include <string_view>

namespace illum {

// Values longer than this are cut in messages.
constexpr std::size_t kMaxQuotedValue = 100;
// A whole message is cut beyond this (an unquoted echo of an input).
constexpr std::size_t kMaxMessage = 2000;

// `text` with control bytes, DEL and bytes that are not UTF-8 as \xNN;
// valid UTF-8 (a file name in any language) is kept.
std::string printable(std::string_view text);

// "value" in double quotes, printable, cut at kMaxQuotedValue characters as
// "abc..." (1048576 characters).
std::string quoted_value(std::string_view value);

// A whole message made safe: every quoted span ('...' or "...") longer than
// kMaxQuotedValue cut as quoted_value() cuts, the rest printable, all of it cut at
// kMaxMessage. InputError passes every message through it, so values that
// parsers (nlohmann, tinygltf, stb) echo are cut too.
std::string safe_message(std::string_view message);

}  // namespace illum
