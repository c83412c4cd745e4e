#include "scene/ply_reader.h"

#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

#include "illum/error.h"
#include "illum/image.h"

namespace illum {

namespace {

// A PLY header is a few lines; one that runs on is not a PLY file, and the
// search for its end must not read a whole scan.
constexpr std::size_t kMaxPlyHeaderBytes = std::size_t(1) << 16;

std::size_t size_of(PlyType type) {
  constexpr std::array<std::size_t, 8> sizes = {1, 1, 2, 2, 4, 4, 4, 8};
  return sizes[std::size_t(type)];
}

bool is_integer(PlyType type) {
  return type != PlyType::float32 && type != PlyType::float64;
}

// The largest value of an integer type: a colour of that type is divided by it.
double largest(PlyType type) {
  constexpr std::array<double, 8> largest = {127.0,        255.0,        32767.0, 65535.0,
                                             2147483647.0, 4294967295.0, 1.0,     1.0};
  return largest[std::size_t(type)];
}

// The type names of the 1994 paper and the sized ones later writers use.
std::optional<PlyType> type_named(std::string_view word) {
  struct Name {
    std::string_view name;
    PlyType type;
  };
  constexpr Name names[] = {
      {"char", PlyType::int8},      {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
      {"uint8", PlyType::uint8},    {"short", PlyType::int16},     {"int16", PlyType::int16},
      {"ushort", PlyType::uint16},  {"uint16", PlyType::uint16},   {"int", PlyType::int32},
      {"int32", PlyType::int32},    {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
      {"float", PlyType::float32},  {"float32", PlyType::float32}, {"double", PlyType::float64},
      {"float64", PlyType::float64}};
  for (const Name& n : names)
    if (n.name == word) return n.type;
  return std::nullopt;
}

std::vector<std::string_view> words_of(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t at = 0;
  while ((at = line.find_first_not_of(" \t\r", at)) != std::string_view::npos) {
    std::size_t end = std::min(line.find_first_of(" \t\r", at), line.size());
    words.push_back(line.substr(at, end - at));
    at = end;
  }
  return words;
}

// One header line's meaning, added to `header`.
class HeaderReader {
 public:
  HeaderReader(const std::string& name, PlyHeader& header) : name_(name), header_(header) {}

  void line(int number, const std::vector<std::string_view>& words) {
    where_ = "line " + std::to_string(number);
    if (words.empty()) return;
    if (words[0] == "format") return format(words);
    if (words[0] == "element") return element(words);
    if (words[0] == "property") return property(words);
    // comment, obj_info, and the free text some writers put in (Blender 2.47).
  }
  bool has_format() const { return has_format_; }

 private:
  [[noreturn]] void fail(const std::string& message) const {
    throw InputError(name_, where_, message);
  }

  void format(const std::vector<std::string_view>& words) {
    if (words.size() < 2) fail("the format line names no format");
    if (words[1] == "ascii")
      header_.encoding = PlyEncoding::ascii;
    else if (words[1] == "binary_little_endian")
      header_.encoding = PlyEncoding::binary_little_endian;
    else if (words[1] == "binary_big_endian")
      header_.encoding = PlyEncoding::binary_big_endian;
    else
      fail("unknown format \"" + std::string(words[1]) +
           "\" (ascii, binary_little_endian or binary_big_endian)");
    has_format_ = true;
  }

  void element(const std::vector<std::string_view>& words) {
    if (words.size() < 3) fail("an element line needs a name and a count");
    PlyElement e;
    e.name = words[1];
    auto [end, ec] = std::from_chars(words[2].data(), words[2].data() + words[2].size(), e.count);
    if (ec != std::errc() || end != words[2].data() + words[2].size())
      fail("element count \"" + std::string(words[2]) + "\" is not a whole number");
    header_.elements.push_back(std::move(e));
  }

  PlyType type(std::string_view word) const {
    std::optional<PlyType> t = type_named(word);
    if (!t) fail("unknown property type \"" + std::string(word) + "\"");
    return *t;
  }

  void property(const std::vector<std::string_view>& words) {
    if (header_.elements.empty()) fail("a property comes before any element");
    PlyProperty p;
    if (words.size() >= 2 && words[1] == "list") {
      if (words.size() < 5) fail("a list property needs a count type, an item type and a name");
      p.is_list = true;
      p.count_type = type(words[2]);
      if (!is_integer(p.count_type)) fail("a list's count type must be an integer type");
      p.type = type(words[3]);
      p.name = words[4];
    } else {
      if (words.size() < 3) fail("a property needs a type and a name");
      p.type = type(words[1]);
      p.name = words[2];
    }
    header_.elements.back().properties.push_back(std::move(p));
  }

  const std::string& name_;
  PlyHeader& header_;
  std::string where_;
  bool has_format_ = false;
};

bool is_vertex_index_list(const PlyProperty& p) {
  return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

const PlyProperty* vertex_index_list(const PlyElement& face) {
  for (const PlyProperty& p : face.properties)
    if (is_vertex_index_list(p)) return &p;
  return nullptr;
}

}  // namespace

PlyHeader read_ply_header(const std::string& bytes, const std::string& name) {
  if (!bytes.starts_with("ply\n") && !bytes.starts_with("ply\r\n"))
    throw InputError(name, "", "not a PLY file: it does not begin with a \"ply\" line");
  PlyHeader header;
  HeaderReader reader(name, header);
  std::string_view text(bytes.data(), std::min(bytes.size(), kMaxPlyHeaderBytes));
  std::size_t at = text.find('\n') + 1;
  for (int number = 2;; ++number) {
    std::size_t end = text.find('\n', at);
    std::vector<std::string_view> words =
        words_of(text.substr(at, end == std::string_view::npos ? text.npos : end - at));
    if (!words.empty() && words[0] == "end_header") {
      header.body_offset = end == std::string_view::npos ? bytes.size() : end + 1;
      header.body_line = number + 1;
      break;
    }
    if (end == std::string_view::npos)
      throw InputError(name, "", "the PLY header has no end_header line in its first 64 KiB");
    reader.line(number, words);
    at = end + 1;
  }
  if (!reader.has_format()) throw InputError(name, "", "the PLY header has no format line");
  for (std::size_t i = 0; i < header.elements.size(); ++i) {
    const PlyElement& e = header.elements[i];
    if (e.name == "vertex" && header.vertex_element < 0) {
      header.vertex_element = int(i);
      header.vertices = e.count;
    }
    if (e.name == "face" && header.face_element < 0 && vertex_index_list(e)) {
      header.face_element = int(i);
      header.faces = e.count;
    }
  }
  // Corners are 32-bit indices, as a Mesh's are.
  if (header.vertices > std::numeric_limits<std::uint32_t>::max())
    throw InputError(name, "", "more than 2^32 - 1 vertices");
  return header;
}

namespace {

// What both encodings' readers keep: the bytes left, and the element
// instance being read, for messages.
class BodyCursor {
 public:
  BodyCursor(const std::string& bytes, std::size_t at, const std::string& name)
      : at_(bytes.data() + at), end_(bytes.data() + bytes.size()), name_(name) {}

  void begin(const std::string& element, std::uint64_t index) {
    element_ = &element;
    index_ = index;
  }
  std::size_t remaining() const { return std::size_t(end_ - at_); }

 protected:
  std::string instance() const { return *element_ + " " + std::to_string(index_); }

  const char* at_;
  const char* end_;
  const std::string& name_;

 private:
  const std::string* element_ = nullptr;
  std::uint64_t index_ = 0;
};

// The body's values, from bytes of either byte order. Reads past the end
// throw, naming the element instance being read.
class BinarySource : public BodyCursor {
 public:
  BinarySource(const std::string& bytes, std::size_t at, bool swap, const std::string& name)
      : BodyCursor(bytes, at, name), swap_(swap) {}

  std::string where() const { return instance(); }

  double read(PlyType type) {
    std::size_t n = size_of(type);
    if (remaining() < n) throw InputError(name_, where(), "the file ends inside it");
    double value = swap_ ? decode<true>(type) : decode<false>(type);
    at_ += n;
    return value;
  }
  void skip(PlyType type, std::uint64_t count) {
    if (count > remaining() / size_of(type))
      throw InputError(name_, where(), "the file ends inside it");
    at_ += count * size_of(type);
  }

 private:
  template <class T, bool kSwap>
  T load() const {
    using Bits = std::conditional_t<
        sizeof(T) == 1, std::uint8_t,
        std::conditional_t<sizeof(T) == 2, std::uint16_t,
                           std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
    Bits bits;
    std::memcpy(&bits, at_, sizeof(T));
    if constexpr (kSwap && sizeof(T) == 2) bits = __builtin_bswap16(bits);
    if constexpr (kSwap && sizeof(T) == 4) bits = __builtin_bswap32(bits);
    if constexpr (kSwap && sizeof(T) == 8) bits = __builtin_bswap64(bits);
    return std::bit_cast<T>(bits);
  }
  template <bool kSwap>
  double decode(PlyType type) const {
    switch (type) {
      case PlyType::int8:
        return load<std::int8_t, kSwap>();
      case PlyType::uint8:
        return load<std::uint8_t, kSwap>();
      case PlyType::int16:
        return load<std::int16_t, kSwap>();
      case PlyType::uint16:
        return load<std::uint16_t, kSwap>();
      case PlyType::int32:
        return load<std::int32_t, kSwap>();
      case PlyType::uint32:
        return load<std::uint32_t, kSwap>();
      case PlyType::float32:
        return load<float, kSwap>();
      case PlyType::float64:
        return load<double, kSwap>();
    }
    return 0;
  }

  bool swap_;
};

// The body as whitespace-separated numbers, whatever the line breaks.
class AsciiSource : public BodyCursor {
 public:
  AsciiSource(const std::string& bytes, std::size_t at, int line, const std::string& name)
      : BodyCursor(bytes, at, name), line_(line) {}

  std::string where() const { return "line " + std::to_string(line_); }

  double read(PlyType) {
    while (at_ != end_ && (*at_ == ' ' || *at_ == '\t' || *at_ == '\r' || *at_ == '\n'))
      if (*at_++ == '\n') ++line_;
    if (at_ == end_) throw InputError(name_, where(), "the file ends inside " + instance());
    const char* start = at_ + (*at_ == '+');
    double value = 0;
    auto [end, ec] = std::from_chars(start, end_, value);
    if (ec == std::errc::result_out_of_range) value = std::numeric_limits<double>::infinity();
    bool separated = end == end_ || *end == ' ' || *end == '\t' || *end == '\r' || *end == '\n';
    if ((ec != std::errc() && ec != std::errc::result_out_of_range) || !separated) {
      const char* token_end = start;
      while (token_end != end_ && !std::isspace(static_cast<unsigned char>(*token_end)))
        ++token_end;
      throw InputError(name_, where(), "\"" + std::string(at_, token_end) + "\" is not a number");
    }
    at_ = end;
    return value;
  }
  void skip(PlyType type, std::uint64_t count) {
    for (std::uint64_t i = 0; i < count; ++i) read(type);
  }

 private:
  int line_;
};

// The fewest bytes an instance of `e` takes: a check of the header's count
// against the file before anything is allocated for it.
std::uint64_t smallest_instance(const PlyElement& e, PlyEncoding encoding) {
  std::uint64_t bytes = 0;
  for (const PlyProperty& p : e.properties)
    bytes += encoding == PlyEncoding::ascii ? 1 : size_of(p.is_list ? p.count_type : p.type);
  return bytes;
}

template <class Source>
void check_count_fits(const Source& source, const PlyElement& e, PlyEncoding encoding,
                      const std::string& name) {
  std::uint64_t smallest = smallest_instance(e, encoding);
  if (smallest > 0 && e.count > source.remaining() / smallest)
    throw InputError(name, "",
                     "the header declares " + std::to_string(e.count) + " " + e.name +
                         " elements, more than the file's remaining " +
                         std::to_string(source.remaining()) + " bytes can hold");
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.17g", value);
  return text;
}

template <class Source>
std::uint64_t whole_number(Source& source, PlyType type, const std::string& name,
                           const char* what) {
  double value = source.read(type);
  if (!(value >= 0) || value != std::floor(value) || value > 4294967295.0)
    throw InputError(name, source.where(), std::string(what) + " must be a whole number");
  return std::uint64_t(value);
}

template <class Source>
void skip_property(Source& source, const PlyProperty& p, const std::string& name) {
  if (p.is_list)
    source.skip(p.type, whole_number(source, p.count_type, name, "a list's length"));
  else
    source.skip(p.type, 1);
}

template <class Source>
void skip_element(Source& source, const PlyElement& e, const std::string& name) {
  if (e.properties.empty()) return;  // nothing to read, however many
  for (std::uint64_t i = 0; i < e.count; ++i) {
    source.begin(e.name, i);
    for (const PlyProperty& p : e.properties) skip_property(source, p, name);
  }
}

// Where each vertex property goes: x y z, nx ny nz, r g b, u v.
enum Slot : int { kSkip = -1, kX = 0, kNx = 3, kRed = 6, kU = 9, kSlots = 11 };

int slot_of(const std::string& property) {
  struct Name {
    std::string_view name;
    int slot;
  };
  constexpr Name names[] = {{"x", kX},
                            {"y", kX + 1},
                            {"z", kX + 2},
                            {"nx", kNx},
                            {"ny", kNx + 1},
                            {"nz", kNx + 2},
                            {"red", kRed},
                            {"green", kRed + 1},
                            {"blue", kRed + 2},
                            {"diffuse_red", kRed},
                            {"diffuse_green", kRed + 1},
                            {"diffuse_blue", kRed + 2},
                            {"u", kU},
                            {"v", kU + 1},
                            {"s", kU},
                            {"t", kU + 1},
                            {"texture_u", kU},
                            {"texture_v", kU + 1}};
  for (const Name& n : names)
    if (n.name == property) return n.slot;
  return kSkip;
}

struct VertexLayout {
  std::vector<int> slots;  // one per property
  std::array<bool, kSlots> present{};
  std::array<PlyType, 3> color_types{};
  bool has(int first, int count) const {
    for (int i = first; i < first + count; ++i)
      if (!present[std::size_t(i)]) return false;
    return true;
  }
};

VertexLayout vertex_layout(const PlyElement& e) {
  VertexLayout layout;
  for (const PlyProperty& p : e.properties) {
    int slot = p.is_list ? kSkip : slot_of(p.name);
    if (slot != kSkip && layout.present[std::size_t(slot)]) slot = kSkip;  // the first counts
    if (slot != kSkip) layout.present[std::size_t(slot)] = true;
    if (slot >= kRed && slot < kRed + 3) layout.color_types[std::size_t(slot - kRed)] = p.type;
    layout.slots.push_back(slot);
  }
  return layout;
}

// Integer colours are 8-bit sRGB as scanners write them (and three.js's
// PLYLoader reads them): normalized, then decoded. Float ones are linear.
float channel(double value, PlyType type) {
  float c = float(value);
  if (!std::isfinite(c)) return 1.0f;
  c = std::max(c, 0.0f);
  if (!is_integer(type)) return c;
  return linear_from_srgb(std::min(float(value / largest(type)), 1.0f));
}

template <class Source>
void read_vertices(Source& source, const PlyElement& e, const std::string& name,
                   PolygonSoup& soup) {
  const VertexLayout layout = vertex_layout(e);
  const bool normals = layout.has(kNx, 3), colors = layout.has(kRed, 3), uvs = layout.has(kU, 2);
  soup.positions.reserve(e.count);
  if (normals) soup.normals.reserve(e.count);
  if (colors) soup.colors.reserve(e.count);
  if (uvs) soup.uvs.reserve(e.count);
  for (std::uint64_t i = 0; i < e.count; ++i) {
    source.begin(e.name, i);
    std::array<double, kSlots> v{};
    for (std::size_t k = 0; k < e.properties.size(); ++k) {
      if (layout.slots[k] == kSkip)
        skip_property(source, e.properties[k], name);
      else
        v[std::size_t(layout.slots[k])] = source.read(e.properties[k].type);
    }
    soup.positions.push_back({float(v[kX]), float(v[kX + 1]), float(v[kX + 2])});
    if (normals) soup.normals.push_back({float(v[kNx]), float(v[kNx + 1]), float(v[kNx + 2])});
    if (uvs) soup.uvs.push_back({float(v[kU]), float(v[kU + 1])});
    if (colors)
      soup.colors.push_back({channel(v[kRed], layout.color_types[0]),
                             channel(v[kRed + 1], layout.color_types[1]),
                             channel(v[kRed + 2], layout.color_types[2])});
  }
}

template <class Source>
void read_faces(Source& source, const PlyElement& e, std::uint64_t vertices,
                const std::string& name, PolygonSoup& soup) {
  const PlyProperty* indices = vertex_index_list(e);
  soup.start.reserve(e.count + 1);
  for (std::uint64_t i = 0; i < e.count; ++i) {
    source.begin(e.name, i);
    for (const PlyProperty& p : e.properties) {
      if (&p != indices) {
        skip_property(source, p, name);
        continue;
      }
      std::uint64_t n = whole_number(source, p.count_type, name, "a list's length");
      for (std::uint64_t k = 0; k < n; ++k) {
        double index = source.read(p.type);
        if (!(index >= 0) || index >= double(vertices) || index != std::floor(index))
          throw InputError(name, source.where(),
                           "vertex index " + number_text(index) + " out of range");
        soup.corners.push_back(std::uint32_t(index));
      }
      // A point or a line is not drawn.
      if (n < 3)
        soup.corners.resize(soup.start.back());
      else
        soup.end_polygon();
    }
  }
}

template <class Source>
PolygonSoup read_elements(Source& source, const PlyHeader& header, const std::string& name) {
  PolygonSoup soup;
  int read = 0;  // of the vertex and face elements
  for (std::size_t i = 0; i < header.elements.size() && read < 2; ++i) {
    const PlyElement& e = header.elements[i];
    check_count_fits(source, e, header.encoding, name);
    if (int(i) == header.vertex_element) {
      read_vertices(source, e, name, soup);
      ++read;
    } else if (int(i) == header.face_element) {
      read_faces(source, e, header.vertices, name, soup);
      ++read;
    } else {
      skip_element(source, e, name);
    }
  }
  return soup;
}

}  // namespace

PolygonSoup read_ply_body(const std::string& bytes, const PlyHeader& header,
                          const std::string& name) {
  // Points-only files (a scan's point cloud) and a face list misplaced under
  // the vertex element (assimp's issue 623) have nothing to draw.
  if (header.faces == 0) throw InputError(name, "", "the file has no faces");
  PolygonSoup soup;
  if (header.encoding == PlyEncoding::ascii) {
    AsciiSource source(bytes, header.body_offset, header.body_line, name);
    soup = read_elements(source, header, name);
  } else {
    const bool little = header.encoding == PlyEncoding::binary_little_endian;
    BinarySource source(bytes, header.body_offset,
                        little != (std::endian::native == std::endian::little), name);
    soup = read_elements(source, header, name);
  }
  if (soup.triangles == 0) throw InputError(name, "", "the file has no faces");
  for (std::size_t i = 0; i < soup.positions.size(); ++i)
    if (!is_finite(soup.positions[i]))
      throw InputError(name, "vertex " + std::to_string(i), "coordinates must be finite");
  return soup;
}

}  // namespace illum
