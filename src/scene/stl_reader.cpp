#include "scene/stl_reader.h"

#include <strings.h>
#include <charconv>
#include <cstring>
#include <string_view>

#include "illum/error.h"

namespace illum {

namespace {

constexpr std::size_t kBinaryHeaderBytes = 80, kBinaryFacetBytes = 50;

std::uint32_t little_endian_u32(const char* at) {
  std::uint32_t n = 0;
  for (int i = 3; i >= 0; --i) n = (n << 8) | std::uint8_t(at[i]);
  return n;
}

float little_endian_float(const char* at) {
  std::uint32_t bits = little_endian_u32(at);
  float f;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

bool starts_with_word(std::string_view line, const char* word) {
  std::size_t n = std::strlen(word);
  return line.size() >= n && strncasecmp(line.data(), word, n) == 0 &&
         (line.size() == n || std::isspace(static_cast<unsigned char>(line[n])));
}

// Each line without its leading blanks, with its number.
template <class F>
void for_each_line(const std::string& bytes, F&& f) {
  std::size_t at = 0;
  for (int number = 1; at < bytes.size(); ++number) {
    std::size_t end = std::min(bytes.find('\n', at), bytes.size());
    std::string_view line(bytes.data() + at, end - at);
    std::size_t first = line.find_first_not_of(" \t\r");
    f(number, first == line.npos ? std::string_view() : line.substr(first));
    at = end + 1;
  }
}

bool begins_solid(const std::string& bytes) {
  std::size_t start = bytes.find_first_not_of(" \t\r\n");
  return start != std::string::npos && bytes.size() - start >= 5 &&
         strncasecmp(bytes.data() + start, "solid", 5) == 0;
}

Vec3 read_vertex(std::string_view line, const std::string& name, int number) {
  const char* at = line.data() + 6;  // past "vertex"
  const char* end = line.data() + line.size();
  float xyz[3];
  for (float& v : xyz) {
    while (at != end && (*at == ' ' || *at == '\t')) ++at;
    at += at != end && *at == '+';
    auto [next, ec] = std::from_chars(at, end, v);
    if (ec != std::errc())
      throw InputError(name, "line " + std::to_string(number), "a vertex needs three numbers");
    at = next;
  }
  Vec3 p{xyz[0], xyz[1], xyz[2]};
  if (!is_finite(p))
    throw InputError(name, "line " + std::to_string(number), "coordinates must be finite");
  return p;
}

PolygonSoup read_binary(const std::string& bytes, std::uint64_t triangles,
                        const std::string& name) {
  PolygonSoup soup;
  soup.positions.reserve(3 * triangles);
  soup.corners.reserve(3 * triangles);
  soup.start.reserve(triangles + 1);
  const char* facet = bytes.data() + kBinaryHeaderBytes + 4;
  for (std::uint64_t t = 0; t < triangles; ++t, facet += kBinaryFacetBytes) {
    for (int corner = 0; corner < 3; ++corner) {
      const char* at = facet + 12 * (corner + 1);  // past the normal
      Vec3 p{little_endian_float(at), little_endian_float(at + 4), little_endian_float(at + 8)};
      if (!is_finite(p))
        throw InputError(name, "facet " + std::to_string(t), "coordinates must be finite");
      soup.corners.push_back(std::uint32_t(soup.positions.size()));
      soup.positions.push_back(p);
    }
    soup.end_polygon();
  }
  return soup;
}

PolygonSoup read_ascii(const std::string& bytes, const std::string& name) {
  PolygonSoup soup;
  for_each_line(bytes, [&](int number, std::string_view line) {
    if (starts_with_word(line, "vertex")) {
      soup.corners.push_back(std::uint32_t(soup.positions.size()));
      soup.positions.push_back(read_vertex(line, name, number));
    } else if (starts_with_word(line, "endloop") || starts_with_word(line, "facet")) {
      // A facet of fewer than three vertices is dropped.
      if (soup.corners.size() - soup.start.back() >= 3)
        soup.end_polygon();
      else
        soup.corners.resize(soup.start.back());
    }
  });
  if (soup.corners.size() - soup.start.back() >= 3) soup.end_polygon();
  soup.corners.resize(soup.start.back());
  return soup;
}

}  // namespace

std::optional<std::uint64_t> binary_stl_triangles(const std::string& bytes) {
  if (bytes.size() < kBinaryHeaderBytes + 4) return std::nullopt;
  std::uint64_t n = little_endian_u32(bytes.data() + kBinaryHeaderBytes);
  if (bytes.size() != kBinaryHeaderBytes + 4 + kBinaryFacetBytes * n) return std::nullopt;
  return n;
}

std::optional<std::uint64_t> ascii_stl_facets(const std::string& bytes) {
  if (!begins_solid(bytes)) return std::nullopt;
  std::uint64_t facets = 0;
  for_each_line(bytes,
                [&](int, std::string_view line) { facets += starts_with_word(line, "facet"); });
  return facets;
}

PolygonSoup read_stl(const std::string& bytes, const std::string& name) {
  std::optional<std::uint64_t> binary = binary_stl_triangles(bytes);
  PolygonSoup soup = binary ? read_binary(bytes, *binary, name) : read_ascii(bytes, name);
  if (soup.triangles == 0) throw InputError(name, "", "the file has no facets");
  return soup;
}

}  // namespace illum
