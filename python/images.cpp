// Images between numpy and illum: float32 (H, W, 3) linear arrays, uint8
// encodings, and files written by extension as the command line writes them.
#include <string>

#include "bindings.h"
#include "illum/error.h"
#include "illum/image.h"

namespace illum::python {

namespace {

Encoding encoding_named(const std::string& name) {
  if (name == "srgb") return Encoding::srgb;
  if (name == "linear") return Encoding::linear;
  throw py::value_error("encoding must be \"srgb\" or \"linear\", not \"" + name + "\"");
}

Image8 to_image8(const py::array_t<uint8_t, py::array::c_style | py::array::forcecast>& array) {
  if (array.ndim() != 3 || array.shape(2) != 3)
    throw py::value_error("expected a uint8 array of shape (height, width, 3)");
  Image8 out;
  out.height = int(array.shape(0));
  out.width = int(array.shape(1));
  out.rgb.assign(array.data(), array.data() + array.size());
  return out;
}

py::array_t<uint8_t> encode_array(const py::array& image, const std::string& encoding) {
  Encoding e = encoding_named(encoding);
  LinearImage linear = to_linear_image(image);
  Image8 bytes;
  {
    py::gil_scoped_release release;
    bytes = encode(linear, e);
  }
  auto* owned = new std::vector<uint8_t>(std::move(bytes.rgb));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<std::vector<uint8_t>*>(p); });
  return py::array_t<uint8_t>({py::ssize_t(bytes.height), py::ssize_t(bytes.width), py::ssize_t(3)},
                              owned->data(), free_when_done);
}

// Writes `image` (float linear, or uint8 already encoded) as `path`'s
// extension says, atomically; the problem with the name or bit depth is a
// ValueError before anything is encoded.
void save(const std::string& path, const py::array& image, const std::string& encoding,
          int bit_depth, bool fsync) {
  WriteOptions options;
  options.bit_depth = bit_depth;
  options.output.sync = fsync;
  std::string problem = image_output_problem(path, options);
  if (!problem.empty()) throw py::value_error(problem);
  Encoding e = encoding_named(encoding);
  if (image.dtype().is(py::dtype::of<uint8_t>())) {
    Image8 bytes = to_image8(image);
    py::gil_scoped_release release;
    write_file_atomically(path, image_file_bytes(path, bytes, options), options.output);
    return;
  }
  LinearImage linear = to_linear_image(image);
  py::gil_scoped_release release;
  write_image(path, linear, e, options);
}

py::bytes png_of(const py::array& image, const std::string& encoding) {
  std::vector<uint8_t> bytes;
  if (image.dtype().is(py::dtype::of<uint8_t>())) {
    bytes = png_bytes(to_image8(image));
  } else {
    bytes = png_bytes(encode(to_linear_image(image), encoding_named(encoding)));
  }
  return py::bytes(reinterpret_cast<const char*>(bytes.data()), bytes.size());
}

}  // namespace

py::array_t<float> to_array(LinearImage&& image) {
  auto* owned = new LinearImage(std::move(image));
  py::capsule free_when_done(owned, [](void* p) { delete static_cast<LinearImage*>(p); });
  const auto h = py::ssize_t(owned->height), w = py::ssize_t(owned->width);
  const auto f = py::ssize_t(sizeof(float));
  return py::array_t<float>({h, w, py::ssize_t(3)}, {w * 3 * f, 3 * f, f},
                            reinterpret_cast<const float*>(owned->pixels.data()), free_when_done);
}

LinearImage to_linear_image(const py::array& array) {
  auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(array);
  if (!a || a.ndim() != 3 || a.shape(2) != 3)
    throw py::value_error("expected a float array of shape (height, width, 3)");
  LinearImage out;
  out.height = int(a.shape(0));
  out.width = int(a.shape(1));
  out.pixels.resize(std::size_t(out.width) * std::size_t(out.height));
  const float* p = a.data();
  for (Rgb& pixel : out.pixels) {
    pixel = {p[0], p[1], p[2]};
    p += 3;
  }
  return out;
}

void bind_images(py::module_& m) {
  m.def("encode", &encode_array, py::arg("image"), py::arg("encoding") = "srgb",
        R"(Encodes a linear float image (H, W, 3) to uint8 (H, W, 3).

"srgb" applies the sRGB curve, "linear" only clamps; either way each value
becomes floor(clamp(v, 0, 1) * 255 + 0.5), as the renderer's PNG has it.)");
  m.def("save", &save, py::arg("path"), py::arg("image"), py::arg("encoding") = "srgb",
        py::arg("bit_depth") = 8, py::arg("fsync") = true,
        R"(Writes an image to `path` in the format of its extension, as `illum render -o` does.

.png (8 bits, or 16 with bit_depth=16), .jpg/.jpeg (quality 95) or .exr
(32-bit float linear RGB, unclamped; `encoding` does not apply). `image` is a
linear float array (H, W, 3), encoded as `encoding` says ("srgb" or
"linear"), or a uint8 array (H, W, 3) already encoded. The file is replaced
whole or not at all (written beside it, fsynced unless fsync=False, then
renamed). ValueError for an unknown extension or bit depth, before anything
is written; illum.OutputError when the file cannot be written.)");
  m.def("png_bytes", &png_of, py::arg("image"), py::arg("encoding") = "srgb",
        "The 8-bit PNG file of an image (float linear, encoded as `encoding` says, or uint8), "
        "as bytes.");
}

}  // namespace illum::python
