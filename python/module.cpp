// The module's entry point and its errors: illum's InputError and
// OutputError become Python exceptions of the same names, so that a script
// tells bad input from a failed write as the command line's exit statuses do.
#include "bindings.h"
#include "illum/error.h"

namespace illum::python {

PYBIND11_MODULE(_illum, m) {
  m.doc() =
      "illum: a CPU renderer of the classical illumination pipeline (the C++ core; use the "
      "`illum` package)";
  // ValueError and OSError as bases: code that catches those keeps working.
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<OutputError>(m, "OutputError", PyExc_OSError);
  m.attr("InputError").attr("__doc__") =
      "Bad input: a scene, model or image that cannot be read. The message names the file and "
      "the JSON path (\"objects[2].material\"), line or byte.";
  m.attr("OutputError").attr("__doc__") =
      "An image could not be written; the message names the path and the reason.";
  m.attr("__version__") = ILLUM_VERSION;
  bind_images(m);
  bind_scene(m);
  bind_renderer(m);
}

}  // namespace illum::python
