#include "scene/json_object.h"

#include <cmath>
#include <functional>
#include <vector>

#include "illum/error.h"

namespace illum {

namespace {
std::string type_name(const nlohmann::json& v) {
  return v.type_name();
}
// Follows the parser through the document, keeping for each open object
// the keys seen so far and the current one, for each open array the index
// of the element being read: together they are the JSON path.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const std::string& file) : file_(file) {}

  bool operator()(int /*depth*/, nlohmann::json::parse_event_t event, nlohmann::json& parsed) {
    using Event = nlohmann::json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        open_.push_back({event == Event::object_start, {}, {}, 0});
        break;
      case Event::key: {
        Open& object = open_.back();
        object.key = parsed.get<std::string>();
        if (!object.keys.insert(object.key).second)
          throw InputError(file_, path(), "duplicate key");
        break;
      }
      case Event::object_end:
      case Event::array_end:
        open_.pop_back();
        element_done();
        break;
      case Event::value:
        element_done();
        break;
    }
    return true;
  }

 private:
  struct Open {
    bool is_object;
    std::set<std::string> keys;
    std::string key;
    std::size_t index;
  };

  void element_done() {
    if (!open_.empty() && !open_.back().is_object) ++open_.back().index;
  }

  std::string path() const {
    std::string p;
    for (const Open& o : open_) {
      if (!o.is_object)
        p += "[" + std::to_string(o.index) + "]";
      else
        p += (p.empty() ? "" : ".") + o.key;
    }
    return p;
  }

  const std::string& file_;
  std::vector<Open> open_;
};

}  // namespace

void check_json_nesting(std::string_view text, const std::string& file) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (in_string) {
      if (c == '\\')
        ++i;
      else if (c == '"')
        in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxJsonDepth)
        throw InputError(file, json_line_and_column(text, i),
                         "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

std::string json_line_and_column(std::string_view text, std::size_t byte) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

nlohmann::json parse_without_duplicate_keys(std::string_view text, const std::string& file) {
  DuplicateKeyCheck check(file);
  return nlohmann::json::parse(text.begin(), text.end(), std::ref(check));
}

float finite_number(const nlohmann::json& v, const std::string& path, const std::string& file) {
  if (!v.is_number()) throw InputError(file, path, "expected a number, got " + type_name(v));
  double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > 3.0e38)
    throw InputError(file, path, "number out of range");
  return static_cast<float>(d);
}

Vec3 vec3_value(const nlohmann::json& v, const std::string& path, const std::string& file) {
  if (!v.is_array() || v.size() != 3)
    throw InputError(file, path, "expected an array of 3 numbers");
  return {finite_number(v[0], path + "[0]", file), finite_number(v[1], path + "[1]", file),
          finite_number(v[2], path + "[2]", file)};
}

JsonObject::JsonObject(const nlohmann::json& value, std::string path, const std::string& file)
    : value_(&value), path_(std::move(path)), file_(&file) {
  if (!value.is_object())
    throw InputError(file, path_.empty() ? "(top level)" : path_,
                     "expected an object, got " + type_name(value));
}

std::string JsonObject::path_of(const std::string& key) const {
  return path_.empty() ? key : path_ + "." + key;
}

const nlohmann::json* JsonObject::find(const std::string& key) {
  auto it = value_->find(key);
  if (it == value_->end()) return nullptr;
  read_.insert(key);
  return &*it;
}

float JsonObject::number(const std::string& key, float fallback, float lo, float hi) {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  float x = finite_number(*v, path_of(key), *file_);
  if (x < lo || x > hi) {
    char buf[128];
    if (hi >= 1e30f)  // bounded below only
      std::snprintf(buf, sizeof buf, "must be >= %g, got %g", lo, x);
    else
      std::snprintf(buf, sizeof buf, "must be in [%g, %g], got %g", lo, hi, x);
    fail(key, buf);
  }
  return x;
}

int JsonObject::integer(const std::string& key, int fallback, int lo, int hi) {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_number_integer() &&
      !(v->is_number_float() && std::floor(v->get<double>()) == v->get<double>()))
    fail(key, "expected an integer");
  double d = v->get<double>();
  if (d < lo || d > hi)
    fail(key, "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return static_cast<int>(d);
}

bool JsonObject::boolean(const std::string& key, bool fallback) {
  const nlohmann::json* v = find(key);
  if (!v) return fallback;
  if (!v->is_boolean()) fail(key, "expected true or false");
  return v->get<bool>();
}

std::string JsonObject::string(const std::string& key, const std::string& fallback) {
  return optional_string(key).value_or(fallback);
}

std::optional<std::string> JsonObject::optional_string(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  if (!v->is_string()) fail(key, "expected a string, got " + type_name(*v));
  return v->get<std::string>();
}

Vec3 JsonObject::vec3(const std::string& key, Vec3 fallback) {
  return optional_vec3(key).value_or(fallback);
}

std::optional<Vec3> JsonObject::optional_vec3(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  return vec3_value(*v, path_of(key), *file_);
}

Vec3 JsonObject::color(const std::string& key, Vec3 fallback) {
  Vec3 c = vec3(key, fallback);
  if (c.x < 0 || c.y < 0 || c.z < 0) fail(key, "colour components must be >= 0");
  return c;
}

std::optional<JsonObject> JsonObject::optional_object(const std::string& key) {
  const nlohmann::json* v = find(key);
  if (!v) return std::nullopt;
  return JsonObject(*v, path_of(key), *file_);
}

void JsonObject::fail(const std::string& key, const std::string& message) const {
  throw InputError(*file_, path_of(key), message);
}

void JsonObject::fail_here(const std::string& message) const {
  throw InputError(*file_, path_.empty() ? "(top level)" : path_, message);
}

void JsonObject::finish() const {
  for (auto it = value_->begin(); it != value_->end(); ++it)
    if (!read_.count(it.key())) fail(it.key(), "unknown key");
}

}  // namespace illum
