// Stage 7, encoding: linear light to bytes, as the spec's image.encoding says.
#include <cmath>

#include "illum/image.h"

namespace illum {

float srgb_from_linear(float v) {
  // IEC 61966-2-1: a linear toe below 0.0031308, a 1/2.4 power above.
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.0031308f ? 12.92f * v : 1.055f * std::pow(v, 1.0f / 2.4f) - 0.055f;
}

float linear_from_srgb(float e) {
  e = std::clamp(e, 0.0f, 1.0f);
  return e <= 0.04045f ? e / 12.92f : std::pow((e + 0.055f) / 1.055f, 2.4f);
}

uint8_t quantize(float v) {
  // NaN cannot reach here from a valid scene, but must not become UB either.
  if (!(v > 0)) return 0;
  return uint8_t(std::floor(std::min(v, 1.0f) * 255.0f + 0.5f));
}

Image8 encode(const LinearImage& image, Encoding encoding) {
  Image8 out;
  out.width = image.width;
  out.height = image.height;
  out.rgb.resize(image.pixels.size() * 3);
  for (std::size_t i = 0; i < image.pixels.size(); ++i) {
    Rgb c = image.pixels[i];
    for (int ch = 0; ch < 3; ++ch) {
      float v = c[ch];
      out.rgb[3 * i + std::size_t(ch)] =
          quantize(encoding == Encoding::srgb ? srgb_from_linear(v) : v);
    }
  }
  return out;
}

}  // namespace illum
