#include "core/message_text.h"

#include <cstdio>

#include "illum/error.h"

namespace illum {

namespace {

// The length of the valid UTF-8 sequence starting at text[at] (2 to 4), or
// 0 when there is none.
std::size_t utf8_sequence(std::string_view text, std::size_t at) {
  const auto lead = static_cast<unsigned char>(text[at]);
  std::size_t length = lead >= 0xC2 && lead <= 0xDF   ? 2
                       : lead >= 0xE0 && lead <= 0xEF ? 3
                       : lead >= 0xF0 && lead <= 0xF4 ? 4
                                                      : 0;
  if (length == 0 || at + length > text.size()) return 0;
  for (std::size_t i = 1; i < length; ++i)
    if ((static_cast<unsigned char>(text[at + i]) & 0xC0) != 0x80) return 0;
  return length;
}

// The first `count` bytes of `text`, moved back so as not to split a
// UTF-8 sequence.
std::string_view prefix(std::string_view text, std::size_t count) {
  if (count >= text.size()) return text;
  while (count > 0 && (static_cast<unsigned char>(text[count]) & 0xC0) == 0x80) --count;
  return text.substr(0, count);
}

// `value` (without its quotes) cut to kMaxQuotedValue bytes, closed by
// `quote` and followed by its length.
std::string cut_value(std::string_view value, char quote) {
  std::string text(prefix(value, kMaxQuotedValue));
  if (text.size() == value.size()) return text += quote;
  text += "...";
  text += quote;
  return text += " (" + std::to_string(value.size()) + " characters)";
}

}  // namespace

std::string printable(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size();) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if (byte >= 0x20 && byte < 0x7F) {
      out += char(byte);
      ++i;
    } else if (std::size_t n = byte >= 0x80 ? utf8_sequence(text, i) : 0) {
      out.append(text.substr(i, n));
      i += n;
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02X", unsigned(byte));
      out += escaped;
      ++i;
    }
  }
  return out;
}

std::string quoted_value(std::string_view value) {
  std::string text(1, '"');
  text += cut_value(value, '"');
  return printable(text);
}

std::string safe_message(std::string_view message) {
  std::string cut;
  for (std::size_t i = 0; i < message.size(); ++i) {
    const char c = message[i];
    cut += c;
    if (c != '"' && c != '\'') continue;
    std::size_t close = message.find(c, i + 1);
    if (close == std::string_view::npos) continue;
    cut += cut_value(message.substr(i + 1, close - i - 1), c);
    i = close;
  }
  std::string out = printable(cut);
  if (out.size() <= kMaxMessage) return out;
  return std::string(prefix(out, kMaxMessage)) + "... (" + std::to_string(message.size()) +
         " characters in all)";
}

std::string InputError::format(const std::string& file, const std::string& where,
                               const std::string& message) {
  std::string s = file;
  if (!where.empty()) s += (s.empty() ? "" : ": ") + where;
  return safe_message(s + (s.empty() ? "" : ": ") + message);
}

}  // namespace illum
