#include "core/memory_budget.h"

#include <cstdio>

#include "illum/error.h"
#include "illum/scene.h"

namespace illum {

std::string bytes_text(std::uint64_t bytes) {
  constexpr const char* kUnits[] = {"KiB", "MiB", "GiB", "TiB", "PiB", "EiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double value = double(bytes) / 1024;
  std::size_t unit = 0;
  while (value >= 1024 && unit + 1 < std::size(kUnits)) value /= 1024, ++unit;
  char text[32];
  std::snprintf(text, sizeof text, "%.1f %s", value, kUnits[unit]);
  return text;
}

std::uint64_t saturating_product(std::uint64_t a, std::uint64_t b) {
  return a != 0 && b > kNoMemoryLimit / a ? kNoMemoryLimit : a * b;
}

std::string over_budget(const std::string& what, std::uint64_t bytes, std::uint64_t before,
                        std::uint64_t budget) {
  std::string text = what + " needs " + bytes_text(bytes);
  if (before > 0) text += " beyond the " + bytes_text(before) + " needed before it";
  return text + ", over the memory budget of " + bytes_text(budget) + " (see --max-memory)";
}

std::uint64_t mesh_bytes(const Mesh& m) {
  return m.positions.size() * sizeof(Vec3) + m.normals.size() * sizeof(Vec3) +
         (m.uvs.size() + m.uvs1.size()) * sizeof(Vec2) + m.tangents.size() * sizeof(Vec4) +
         m.colors.size() * sizeof(Rgb) + m.indices.size() * sizeof(uint32_t);
}

std::uint64_t mesh_bytes_estimate(std::uint64_t vertices, std::uint64_t triangles) {
  const std::uint64_t a = saturating_product(vertices, 2 * sizeof(Vec3) + sizeof(Vec2));
  const std::uint64_t b = saturating_product(triangles, 3 * sizeof(uint32_t));
  return a > kNoMemoryLimit - b ? kNoMemoryLimit : a + b;
}

void MemoryLedger::charge(std::uint64_t bytes, const std::string& what, const std::string& file,
                          const std::string& where) {
  if (bytes > budget_ || used_ > budget_ - bytes)
    throw InputError(file, where, over_budget(what, bytes, used_, budget_));
  used_ += bytes;
}

}  // namespace illum
