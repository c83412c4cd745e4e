// The Python module `illum._illum` (pybind11): what each part binds. The
// package `illum` (python/illum/__init__.py) re-exports it with a little
// Python on top (Image, for notebooks).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "illum/image.h"
#include "illum/scene.h"

namespace illum::python {

namespace py = pybind11;

// A float32 array of shape (H, W, 3) that owns `image`'s pixels: the frame is
// moved into the capsule that the array's base holds, never copied.
py::array_t<float> to_array(LinearImage&& image);
// A float array of shape (H, W, 3) (any float dtype, any strides) as a
// LinearImage; ValueError for another shape.
LinearImage to_linear_image(const py::array& array);

// "flat", "gouraud", "phong"; ValueError for another name.
ShadingModel shading_named(const std::string& name);
std::string shading_name(ShadingModel s);

void bind_scene(py::module_& m);
void bind_renderer(py::module_& m);
void bind_images(py::module_& m);

}  // namespace illum::python
