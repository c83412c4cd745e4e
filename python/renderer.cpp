// Rendering from Python: the frame is rendered with the GIL released (other
// Python threads run meanwhile, and render other scenes on other
// Renderers), into a LinearImage whose buffer becomes the returned array.
#include <pybind11/stl.h>

#include <atomic>
#include <mutex>
#include <optional>
#include <string>

#include "bindings.h"
#include "illum/render.h"

namespace illum::python {

namespace {

// The AOV names render() takes: the renderer's, and the shadow maps.
std::vector<std::string> aov_names() {
  std::vector<std::string> names;
  for (Aov aov : kEveryAov) names.emplace_back(aov_name(aov));
  names.emplace_back("shadowmap");
  return names;
}

std::string aov_list() {
  std::string out;
  for (const std::string& n : aov_names()) out += (out.empty() ? "" : ", ") + n;
  return out;
}

py::array_t<float> grey_array(LinearImage&& image) {
  // One channel of the grey: (R, R) float32.
  py::array_t<float> out({py::ssize_t(image.height), py::ssize_t(image.width)});
  float* p = out.mutable_data();
  for (std::size_t i = 0; i < image.pixels.size(); ++i) p[i] = image.pixels[i].x;
  return out;
}

// A Renderer keeps its frame memory between renders, so one render at a
// time on each; Python threads render at once on Renderers of their own.
struct PyRenderer {
  explicit PyRenderer(int threads) : renderer(threads) {}
  Renderer renderer;
  std::mutex busy;
  // Whether the GIL was held while the last frame was rendered, seen from
  // inside the render (PyGILState_Check): the tests' proof that it was not.
  // Atomic: read by any thread, with the GIL, while another renders.
  std::atomic<bool> gil_held_during_last_render = true;
};

py::object render(PyRenderer& r, const Scene& scene, std::optional<int> width,
                  std::optional<int> height, std::optional<std::string> shading,
                  std::optional<int> samples, const std::vector<std::string>& aov) {
  RenderOptions options;
  auto side = [](std::optional<int> v, const char* name) {
    if (v && (*v < 1 || *v > 16384))
      throw py::value_error(std::string(name) + " must be in 1..16384");
    return v;
  };
  options.width = side(width, "width");
  options.height = side(height, "height");
  if (shading) options.shading = shading_named(*shading);
  if (samples && *samples != 1 && *samples != 4 && *samples != 16)
    throw py::value_error("samples must be 1, 4 or 16");
  options.samples = samples;
  options.max_memory = default_memory_budget();
  bool shadow_maps = false;
  for (const std::string& name : aov) {
    if (name == "shadowmap")
      shadow_maps = true;
    else if (std::optional<Aov> a = aov_from_name(name))
      options.aovs.push_back(*a);
    else
      throw py::value_error("unknown AOV \"" + name + "\" (" + aov_list() + ")");
  }
  // A copy taken under the GIL: edits from other threads cannot race the
  // render. Meshes and textures are shared, not copied.
  Scene frame_scene = scene;
  LinearImage image;
  std::vector<NamedLinearImage> maps;
  std::vector<AovImage> images;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> lock(r.busy);
    r.gil_held_during_last_render = PyGILState_Check() != 0;
    r.renderer.render(frame_scene, options, image);
    if (shadow_maps) maps = r.renderer.shadow_map_depth_images();
    if (!options.aovs.empty()) images = r.renderer.aov_images().images;
  }
  py::array_t<float> array = to_array(std::move(image));
  if (aov.empty()) return array;
  py::dict aovs;
  // Colours as (H, W, 3), depth and lit fractions as (H, W): EXR's values.
  for (AovImage& a : images)
    aovs[py::str(a.name())] = a.aov == Aov::depth || a.aov == Aov::visibility
                                  ? grey_array(std::move(a.image))
                                  : to_array(std::move(a.image));
  for (NamedLinearImage& map : maps)
    aovs[py::str(shadow_map_aov_name(map.name))] = grey_array(std::move(map.image));
  return py::make_tuple(array, aovs);
}

}  // namespace

void bind_renderer(py::module_& m) {
  py::class_<PyRenderer> renderer(
      m, "Renderer", R"(Renders scenes; keeps its threads and frame memory between renders.

Renderer(threads=None): None or 0 is one thread per core. The image is the
same, bit for bit, at any thread count. One render at a time per Renderer;
the GIL is released while it renders, so Python threads with a Renderer each
render at once.)");
  renderer.def(py::init([](std::optional<int> threads) {
                 if (threads && *threads < 0) throw py::value_error("threads must be >= 0");
                 return std::make_unique<PyRenderer>(threads.value_or(0));
               }),
               py::arg("threads") = py::none());
  renderer.def_property_readonly("threads",
                                 [](const PyRenderer& r) { return r.renderer.threads(); });
  renderer.def_property_readonly(
      "_gil_held_during_last_render",
      [](const PyRenderer& r) { return r.gil_held_during_last_render.load(); },
      "For the tests: whether the GIL was held inside the last render (PyGILState_Check).");
  renderer.def("render", &render, py::arg("scene"), py::arg("width") = py::none(),
               py::arg("height") = py::none(), py::arg("shading") = py::none(),
               py::arg("samples") = py::none(), py::arg("aov") = std::vector<std::string>{},
               R"(Renders `scene` and returns the linear image, float32 (height, width, 3).

width, height, shading ("flat", "gouraud", "phong") and samples (1, 4, 16)
override the scene's, as the command line's options do. The values are
linear and unclamped (illum.encode makes them bytes). With aov, a tuple
(image, dict) instead, keyed as the command line names the files:
"ambient", "diffuse", "specular", "emission", "environment" (the
equation's terms before fog: for a scene without fog they add up to the
image), "albedo" (k_d with its texture), "normal" (world space, facing the
side lit, 0 where no surface is) as float32 (H, W, 3); "depth" (-z_eye,
inf where no surface is) and "visibility.<light>" (each shadow-casting
light's lit fraction) as float32 (H, W); "shadowmap" gives each
shadow-casting light's depth map as float32 (R, R) greys in [0, 1] (near
black, far white), keyed "shadowmap.<light>" or, for a cube map,
"shadowmap.<light>.<face>" (+x, -x, +y, -y, +z, -z). ValueError for another
name or a bad option; illum.InputError when the frame would exceed the memory
budget.)");
}

}  // namespace illum::python
