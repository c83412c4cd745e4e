// A checked view of one JSON object of the scene file: every read names its
// JSON path in errors, and finish() rejects the keys nobody read, so that a
// misspelt key is an error ("objects[2].materail: unknown key").
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "illum/math.h"

namespace illum {

class JsonObject {
 public:
  // Throws InputError unless `value` is an object.
  JsonObject(const nlohmann::json& value, std::string path, const std::string& file);

  const std::string& path() const { return path_; }
  const std::string& file() const { return *file_; }
  std::string path_of(const std::string& key) const;

  bool has(const std::string& key) const { return value_->contains(key); }
  // The raw value of a key (marked as read), or nullptr when absent.
  const nlohmann::json* find(const std::string& key);

  float number(const std::string& key, float fallback, float lo = -1e30f, float hi = 1e30f);
  int integer(const std::string& key, int fallback, int lo, int hi);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key, const std::string& fallback);
  std::optional<std::string> optional_string(const std::string& key);
  Vec3 vec3(const std::string& key, Vec3 fallback);
  std::optional<Vec3> optional_vec3(const std::string& key);
  // Colours: three finite components, each >= 0.
  Vec3 color(const std::string& key, Vec3 fallback);
  std::optional<JsonObject> optional_object(const std::string& key);

  [[noreturn]] void fail(const std::string& key, const std::string& message) const;
  [[noreturn]] void fail_here(const std::string& message) const;

  // Rejects the first key that was never read.
  void finish() const;

 private:
  const nlohmann::json* value_;
  std::string path_;
  const std::string* file_;
  std::set<std::string> read_;
};

// Parses a scene file's text as json::parse does (throwing its parse_error
// and out_of_range), and throws InputError at the JSON path of a key that an
// object holds twice ("objects[2].material: duplicate key"): json::parse
// would keep the last one, silently dropping what the user wrote first.
nlohmann::json parse_without_duplicate_keys(std::string_view text, const std::string& file);

// JSON (a scene file, a glTF file or a .glb's JSON chunk) whose arrays and
// objects nest deeper than 64 levels is refused with an InputError at the
// first bracket too deep, before any parser sees it: parsers recurse per
// level, and a few kilobytes of brackets overflow the stack.
constexpr int kMaxJsonDepth = 64;
void check_json_nesting(std::string_view text, const std::string& file);

// "line 3, column 7" of a byte offset in `text`, for messages.
std::string json_line_and_column(std::string_view text, std::size_t byte);

// Numbers as the scene file uses them: finite, or an error at `path`.
float finite_number(const nlohmann::json& v, const std::string& path, const std::string& file);
Vec3 vec3_value(const nlohmann::json& v, const std::string& path, const std::string& file);

}  // namespace illum
