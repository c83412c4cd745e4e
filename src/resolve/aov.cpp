#include "illum/aov.h"

#include <algorithm>
#include <cmath>

namespace illum {

std::string_view aov_name(Aov aov) {
  switch (aov) {
    case Aov::ambient:
      return "ambient";
    case Aov::diffuse:
      return "diffuse";
    case Aov::specular:
      return "specular";
    case Aov::emission:
      return "emission";
    case Aov::environment:
      return "environment";
    case Aov::albedo:
      return "albedo";
    case Aov::normal:
      return "normal";
    case Aov::depth:
      return "depth";
    case Aov::visibility:
      return "visibility";
  }
  return "?";
}

std::optional<Aov> aov_from_name(std::string_view name) {
  for (Aov aov : kEveryAov)
    if (aov_name(aov) == name) return aov;
  return std::nullopt;
}

std::string AovImage::name() const {
  std::string n(aov_name(aov));
  return light < 0 ? n : n + "." + std::to_string(light);
}

std::string shadow_map_aov_name(std::string_view name) {
  std::string_view rest = name.substr(std::string_view("light").size());
  const std::size_t face = rest.find('_');
  if (face == std::string_view::npos) return "shadowmap." + std::string(rest);
  const std::string_view f = rest.substr(face + 1);  // px, nx, ...
  return "shadowmap." + std::string(rest.substr(0, face)) + "." + (f[0] == 'p' ? "+" : "-") +
         std::string(f.substr(1));
}

bool aov_is_light(Aov aov) {
  return aov != Aov::normal && aov != Aov::depth && aov != Aov::visibility;
}

LinearImage aov_for_display(const AovImage& aov, const AovImages& frame) {
  LinearImage out = aov.image;
  if (aov.aov == Aov::normal) {
    // Per sample (n + 1) / 2 where a surface is, 0 where none is: the
    // pixel's mean normal plus its coverage, halved.
    for (std::size_t i = 0; i < out.pixels.size(); ++i)
      out.pixels[i] = (out.pixels[i] + frame.coverage.pixels[i]) * 0.5f;
  } else if (aov.aov == Aov::depth) {
    const float range = frame.far - frame.near;
    for (Rgb& p : out.pixels) {
      const float d = std::isfinite(p.x) ? std::clamp((p.x - frame.near) / range, 0.0f, 1.0f) : 1;
      p = {d, d, d};
    }
  }
  return out;
}

}  // namespace illum
