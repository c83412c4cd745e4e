// Reading latitude-longitude maps, and the built-in sky.
#include <stb/stb_image.h>

#include <cmath>
#include <cstdlib>

#include "core/read_file.h"
#include "environment/environment_map.h"
#include "environment/lat_long.h"
#include "illum/environment.h"
#include "illum/error.h"
#include "illum/image.h"
#include "resolve/exr_file.h"
#include "texture/png_guard.h"

namespace illum {

namespace {

// 8192 x 4096 texels of float RGB are 400 MB: as large as a map may be.
constexpr std::size_t kMaxEnvironmentTexels = std::size_t(8192) * 4096;

struct StbFree {
  void operator()(void* p) const { stbi_image_free(p); }
};

[[noreturn]] void cannot_read(const std::string& name) {
  const char* reason = stbi_failure_reason();
  throw InputError(
      name, "",
      std::string("cannot read environment map: ") + (reason ? reason : "unknown format"));
}

void check_size(const std::string& name, int w, int h) {
  if (w <= 0 || h <= 0 || std::size_t(w) * std::size_t(h) > kMaxEnvironmentTexels)
    throw InputError(name, "",
                     "environment map of " + std::to_string(w) + " x " + std::to_string(h) +
                         " texels exceeds the limit of 8192 x 4096");
}

// The float texels, their pyramid (a third more) and the decoder's buffer.
std::uint64_t map_bytes(int w, int h) {
  return std::uint64_t(w) * std::uint64_t(h) * (12 * 4 / 3 + 12);
}

void check_radiance(const std::string& name, const EnvironmentMap& map) {
  for (const Rgb& r : map.radiance)
    if (!is_finite(r) || r.x < 0 || r.y < 0 || r.z < 0)
      throw InputError(name, "", "environment map holds a negative or non-finite radiance");
}

std::shared_ptr<EnvironmentMap> decode_exr(const std::string& name, const std::string& bytes,
                                           const TextureReservation& reserve) {
  LinearImage image = read_exr_bytes(bytes, name, [&](int w, int h, std::uint64_t) {
    check_size(name, w, h);
    if (reserve) reserve(w, h, map_bytes(w, h));
  });
  auto map = std::make_shared<EnvironmentMap>();
  map->width = image.width;
  map->height = image.height;
  map->radiance = std::move(image.pixels);
  check_radiance(name, *map);
  return map;
}

// OpenEXR through read_exr; Radiance .hdr (RGBE) as linear floats; 8- and
// 16-bit PNG or JPEG as sRGB-encoded values, decoded. The kinds are told
// apart by their bytes, whatever the file's name.
std::shared_ptr<EnvironmentMap> decode(const std::string& name, const std::string& bytes,
                                       const TextureReservation& reserve) {
  // OpenEXR's magic number (0x762f3101, little-endian): linear already.
  if (bytes.size() >= 4 && bytes.compare(0, 4, "\x76\x2f\x31\x01") == 0)
    return decode_exr(name, bytes, reserve);
  if (bytes.size() > std::size_t(INT32_MAX)) throw InputError(name, "", "image too large");
  const auto* data = reinterpret_cast<const stbi_uc*>(bytes.data());
  const int size = int(bytes.size());
  int w = 0, h = 0, channels = 0;
  if (!stbi_info_from_memory(data, size, &w, &h, &channels)) cannot_read(name);
  check_size(name, w, h);
  if (reserve) reserve(w, h, map_bytes(w, h));
  // The texture maps' guard: a PNG chunk longer than the file makes stb
  // allocate what it claims.
  check_png_fits_its_file(name, data, bytes.size(), w, h);
  auto map = std::make_shared<EnvironmentMap>();
  map->width = w;
  map->height = h;
  const std::size_t texels = std::size_t(w) * std::size_t(h);
  map->radiance.resize(texels);
  if (stbi_is_hdr_from_memory(data, size)) {
    std::unique_ptr<float, StbFree> f(stbi_loadf_from_memory(data, size, &w, &h, &channels, 3));
    if (!f) cannot_read(name);
    for (std::size_t i = 0; i < texels; ++i)
      map->radiance[i] = {f.get()[3 * i], f.get()[3 * i + 1], f.get()[3 * i + 2]};
  } else {
    // Through 16 bits, which keeps a 16-bit PNG's precision and widens 8-bit files.
    std::unique_ptr<stbi_us, StbFree> v(stbi_load_16_from_memory(data, size, &w, &h, &channels, 3));
    if (!v) cannot_read(name);
    std::vector<float> table(65536);
    for (std::size_t i = 0; i < table.size(); ++i) table[i] = linear_from_srgb(float(i) / 65535.0f);
    for (std::size_t i = 0; i < texels; ++i)
      map->radiance[i] = {table[v.get()[3 * i]], table[v.get()[3 * i + 1]],
                          table[v.get()[3 * i + 2]]};
  }
  check_radiance(name, *map);
  return map;
}

}  // namespace

std::shared_ptr<const EnvironmentMap> decode_environment_map(const std::string& name,
                                                             const std::string& bytes,
                                                             const TextureReservation& reserve) {
  return decode(name, bytes, reserve);
}

std::shared_ptr<const EnvironmentMap> load_environment_map(const std::filesystem::path& path) {
  const std::string name = path.string();
  return decode(name, read_regular_file(path, name, kMaxImageFileBytes), {});
}

// A clear day's sky without a sun (the scene's lights are its suns): blue
// overhead (0.25, 0.42, 0.8), white-blue at the horizon (0.9, 0.95, 1),
// the horizon's colour going to a grey-brown ground (0.25, 0.22, 0.2)
// within 10 degrees below it. Smooth, so that 128 x 64 texels hold it.
std::shared_ptr<const EnvironmentMap> sky_environment_map() {
  auto map = std::make_shared<EnvironmentMap>();
  map->width = 128;
  map->height = 64;
  map->radiance.resize(128 * 64);
  const Rgb zenith{0.25f, 0.42f, 0.8f}, horizon{0.9f, 0.95f, 1.0f}, ground{0.25f, 0.22f, 0.2f};
  for (int y = 0; y < map->height; ++y) {
    const float elevation = lat_long_direction(0.5f, (float(y) + 0.5f) / 64).y;
    const Rgb c = elevation >= 0 ? lerp(horizon, zenith, std::sqrt(elevation))
                                 : lerp(horizon, ground, std::min(-elevation / 0.17f, 1.0f));
    for (int x = 0; x < map->width; ++x) map->radiance[std::size_t(y) * 128 + std::size_t(x)] = c;
  }
  return map;
}

Environment sky_environment() {
  Environment e;
  e.map = sky_environment_map();
  e.path = "sky";
  return e;
}

}  // namespace illum
