// Scenes from Python: loaded by the same parser as the command line, and
// editable in place (materials, lights, camera, image settings, object
// transforms) without reloading a mesh or a texture: the proxies below hold
// the scene and an index, and write through to it. Renderer.render copies
// the scene under the GIL, so an edit from another thread never races a
// render.
#include <pybind11/stl.h>

#include <filesystem>
#include <map>
#include <string>

#include "bindings.h"
#include "brdf/brdf_registry.h"
#include "illum/animation.h"
#include "illum/render.h"
#include "illum/scene_loader.h"

namespace illum::python {

namespace {

using ScenePtr = std::shared_ptr<Scene>;
// Three floats in (any sequence of three), a tuple out.
using Triple = std::array<float, 3>;
using Tuple3 = std::tuple<float, float, float>;

Vec3 vec(const Triple& t) {
  return {t[0], t[1], t[2]};
}
Tuple3 triple(Vec3 v) {
  return {v.x, v.y, v.z};
}

// A scene's lights, made explicit: the spec's default light (from the camera's
// upper left) becomes the scene's one light, so that it can be edited.
std::vector<Light>& explicit_lights(Scene& s) {
  if (!s.lights) s.lights = resolve_lights(s, resolve_camera(s, s.image.width, s.image.height));
  return *s.lights;
}

Camera& explicit_camera(Scene& s) {
  if (!s.camera) s.camera = resolve_camera(s, s.image.width, s.image.height);
  return *s.camera;
}

template <class T>
T& checked(std::vector<T>& items, std::size_t index, const char* what) {
  if (index >= items.size()) throw py::index_error(std::string(what) + " index out of range");
  return items[index];
}

// What each model takes from MaterialCoefficients (its from()): setting
// another coefficient would change nothing, so it is refused.
const std::map<std::string, std::vector<std::string>, std::less<>> kModelKeys = {
    {"lambert", {"kd"}},
    {"phong", {"kd", "ks", "shininess"}},
    {"blinn-phong", {"kd", "ks", "shininess"}},
    {"cook-torrance", {"kd", "base_color", "roughness", "metallic"}},
};

struct MaterialRef {
  ScenePtr scene;
  std::size_t index;
  Material& get() const { return checked(scene->materials, index, "material"); }
  std::string model() const {
    return std::string(std::visit([](const auto& b) { return b.kModel; }, get().brdf));
  }
  MaterialCoefficients coefficients() const {
    return std::visit([](const auto& b) { return b.coefficients(); }, get().brdf);
  }
  void set_model(const std::string& name) {
    std::optional<Brdf> brdf = make_brdf(name, coefficients());
    if (!brdf) throw py::value_error("unknown model \"" + name + "\" (" + brdf_model_names() + ")");
    get().brdf = *brdf;
  }
  // Sets one coefficient through the model's from(), as a scene file's key would.
  template <class F>
  void set(const char* key, F&& change) {
    std::string m = model();
    auto keys = kModelKeys.find(m);
    if (keys != kModelKeys.end() &&
        std::find(keys->second.begin(), keys->second.end(), key) == keys->second.end())
      throw py::value_error("material \"" + get().name + "\": the " + m + " model has no " + key +
                            " (set model first)");
    MaterialCoefficients c = coefficients();
    change(c);
    get().brdf = *make_brdf(m, c);
  }
};

struct LightRef {
  ScenePtr scene;
  std::size_t index;
  Light& get() const { return checked(explicit_lights(*scene), index, "light"); }
};

struct CameraRef {
  ScenePtr scene;
  Camera& get() const { return explicit_camera(*scene); }
};

struct ObjectRef {
  ScenePtr scene;
  std::size_t index;
  Instance& get() const { return checked(scene->instances, index, "object"); }
};

Tuple3 light_position(const LightRef& l) {
  return std::visit(
      [](const auto& k) -> Tuple3 {
        if constexpr (requires { k.position; }) {
          return triple(k.position);
        } else {
          throw py::attribute_error("a directional light has no position");
        }
      },
      l.get().kind);
}

void set_light_position(const LightRef& l, const Triple& p) {
  std::visit(
      [&](auto& k) {
        if constexpr (requires { k.position; }) {
          k.position = vec(p);
        } else {
          throw py::attribute_error("a directional light has no position");
        }
      },
      l.get().kind);
}

// Where the light shines: -to_light for a directional light, the axis of a
// spot; a point light has none.
Tuple3 light_direction(const LightRef& l) {
  return std::visit(
      [](const auto& k) -> Tuple3 {
        if constexpr (requires { k.to_light; }) return triple(-k.to_light);
        if constexpr (requires { k.axis; }) return triple(k.axis);
        throw py::attribute_error("a point light has no direction");
      },
      l.get().kind);
}

void set_light_direction(const LightRef& l, const Triple& d) {
  Vec3 v = vec(d);
  if (!(length(v) > 0)) throw py::value_error("direction must not be zero");
  std::visit(
      [&](auto& k) {
        if constexpr (requires { k.to_light; }) {
          k.to_light = -normalize(v);
        } else if constexpr (requires { k.axis; }) {
          k.axis = normalize(v);
        } else {
          throw py::attribute_error("a point light has no direction");
        }
      },
      l.get().kind);
}

py::array_t<float> transform_matrix(const ObjectRef& o) {
  py::array_t<float> out({4, 4});
  auto view = out.mutable_unchecked<2>();
  const Mat4& m = o.get().world_from_object.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) view(r, c) = m(r, c);
  return out;
}

void set_transform_matrix(const ObjectRef& o, const py::array_t<float, py::array::forcecast>& a) {
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4)
    throw py::value_error("a transform is a 4x4 matrix");
  auto view = a.unchecked<2>();
  Mat4 m;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m(r, c) = view(r, c);
  Transform t(m);
  if (!t.invertible()) throw py::value_error("a transform must be invertible");
  o.get().world_from_object = t;
}

// The scene file's transform block: T * Rz * Ry * Rx * S (spec).
void set_trs(const ObjectRef& o, const Triple& t, const Triple& r, const py::object& scale) {
  Vec3 s{1, 1, 1};
  if (py::isinstance<py::float_>(scale) || py::isinstance<py::int_>(scale)) {
    float k = scale.cast<float>();
    s = {k, k, k};
  } else {
    s = vec(scale.cast<Triple>());
  }
  if (s.x == 0 || s.y == 0 || s.z == 0) throw py::value_error("scale must not be zero");
  o.get().world_from_object = Transform(translation(vec(t)) * rotation_z(r[2]) * rotation_y(r[1]) *
                                        rotation_x(r[0]) * scaling(s));
}

ScenePtr scene_from_json(const std::string& text, const std::string& base_dir) {
  std::string dir = base_dir.empty() ? std::filesystem::current_path().string() : base_dir;
  return std::make_shared<Scene>(parse_scene(text, "<json>", dir));
}

const std::map<std::string, ShadingModel> kShadings = {{"flat", ShadingModel::flat},
                                                       {"gouraud", ShadingModel::gouraud},
                                                       {"phong", ShadingModel::phong}};

}  // namespace

ShadingModel shading_named(const std::string& name) {
  auto it = kShadings.find(name);
  if (it == kShadings.end())
    throw py::value_error("shading must be \"flat\", \"gouraud\" or \"phong\", not \"" + name +
                          "\"");
  return it->second;
}

std::string shading_name(ShadingModel s) {
  for (const auto& [name, model] : kShadings)
    if (model == s) return name;
  return "?";
}

void bind_materials(py::module_& m);
void bind_lights_camera_objects(py::module_& m);

// The scene file's `image` block and the scene-wide settings.
void bind_image_settings(py::class_<Scene, ScenePtr>& scene) {
  scene.def_property(
      "width", [](const Scene& s) { return s.image.width; },
      [](Scene& s, int w) {
        if (w < 1 || w > 16384) throw py::value_error("width must be in 1..16384");
        s.image.width = w;
      });
  scene.def_property(
      "height", [](const Scene& s) { return s.image.height; },
      [](Scene& s, int h) {
        if (h < 1 || h > 16384) throw py::value_error("height must be in 1..16384");
        s.image.height = h;
      });
  scene.def_property(
      "samples", [](const Scene& s) { return s.image.samples; },
      [](Scene& s, int k) {
        if (k != 1 && k != 4 && k != 16) throw py::value_error("samples must be 1, 4 or 16");
        s.image.samples = k;
      });
  scene.def_property(
      "background", [](const Scene& s) { return triple(s.image.background); },
      [](Scene& s, const Triple& c) { s.image.background = vec(c); }, "Linear RGB.");
  scene.def_property(
      "encoding",
      [](const Scene& s) { return s.image.encoding == Encoding::srgb ? "srgb" : "linear"; },
      [](Scene& s, const std::string& e) {
        if (e != "srgb" && e != "linear")
          throw py::value_error("encoding must be \"srgb\" or \"linear\"");
        s.image.encoding = e == "srgb" ? Encoding::srgb : Encoding::linear;
      });
  scene.def_property(
      "shading", [](const Scene& s) { return shading_name(s.shading); },
      [](Scene& s, const std::string& name) { s.shading = shading_named(name); },
      "\"flat\", \"gouraud\" or \"phong\".");
  scene.def_property(
      "ambient", [](const Scene& s) { return triple(s.ambient); },
      [](Scene& s, const Triple& c) { s.ambient = vec(c); }, "I_a, linear RGB.");
}

void bind_scene(py::module_& m) {
  bind_materials(m);
  bind_lights_camera_objects(m);
  py::class_<Scene, ScenePtr> scene(
      m, "Scene", R"(A loaded scene: meshes and textures in memory, everything else editable.

Make one with illum.load_scene(path), Scene.from_json(text) or
Scene.from_dict(d). Edits (materials, lights, camera, image settings,
objects' transforms) apply to the next render; nothing is reloaded.)");
  scene.def_static("from_json", &scene_from_json, py::arg("text"), py::arg("base_dir") = "",
                   "A scene from the text of a scene file (the spec's JSON). Relative paths in "
                   "it are resolved against base_dir (default: the working folder). Raises "
                   "illum.InputError whose message has the JSON path of the problem.");
  scene.def_static(
      "from_dict",
      [](const py::dict& d, const std::string& base_dir) {
        std::string text = py::str(py::module_::import("json").attr("dumps")(d));
        return scene_from_json(text, base_dir);
      },
      py::arg("d"), py::arg("base_dir") = "",
      "A scene from a dict shaped as a scene file (through json.dumps): the same parser, the "
      "same illum.InputError with the JSON path.");
  scene.def_property_readonly(
      "source", [](const Scene& s) { return s.source; }, "The file the scene came from.");
  scene.def_property_readonly(
      "materials",
      [](const ScenePtr& s) {
        std::vector<MaterialRef> out;
        for (std::size_t i = 0; i < s->materials.size(); ++i) out.push_back({s, i});
        return out;
      },
      "The materials, [0] the default one; each edits the scene in place.");
  scene.def(
      "material",
      [](const ScenePtr& s, const std::string& name) {
        for (std::size_t i = 0; i < s->materials.size(); ++i)
          if (s->materials[i].name == name) return MaterialRef{s, i};
        throw py::key_error("no material named \"" + name + "\"");
      },
      py::arg("name"), "The material of that name.");
  scene.def_property_readonly(
      "lights",
      [](const ScenePtr& s) {
        std::vector<LightRef> out;
        for (std::size_t i = 0; i < explicit_lights(*s).size(); ++i) out.push_back({s, i});
        return out;
      },
      "The lights, editable in place (a scene without lights gets the spec's default light "
      "here, fixed where the camera puts it now).");
  scene.def_property_readonly(
      "camera", [](const ScenePtr& s) { return CameraRef{s}; },
      "The camera, editable in place (a scene without one gets the framed camera here).");
  scene.def_property_readonly(
      "objects",
      [](const ScenePtr& s) {
        std::vector<ObjectRef> out;
        for (std::size_t i = 0; i < s->instances.size(); ++i) out.push_back({s, i});
        return out;
      },
      "The mesh instances in draw order (a model file or glTF node tree gives one per part).");
  bind_image_settings(scene);
  scene.def(
      "copy", [](const Scene& s) { return std::make_shared<Scene>(s); },
      "A copy to edit apart; meshes and textures are shared, not copied.");
  // Spec, "Additions: animation".
  scene.def_property_readonly(
      "frames", [](const Scene& s) { return frame_count(s); },
      "Frames of its animation (1 for a scene that does not move).");
  scene.def_property_readonly(
      "fps", [](const Scene& s) { return frames_per_second(s); }, "Its frames per second.");
  scene.def(
      "at_frame",
      [](const Scene& s, int frame) {
        if (frame < 0 || frame >= frame_count(s))
          throw py::index_error("frame " + std::to_string(frame) + " of " +
                                std::to_string(frame_count(s)));
        return std::make_shared<Scene>(scene_at_frame(s, frame));
      },
      py::arg("frame"),
      "The scene at frame f, time f / fps, as `illum render --frame F` renders it: a new "
      "Scene sharing the meshes and textures.");
  m.def(
      "load_scene",
      [](const std::string& path) {
        LoadLimits limits;
        limits.max_memory = default_memory_budget();
        Scene s;
        {
          py::gil_scoped_release release;
          s = load_scene_or_model(path, limits);
        }
        return std::make_shared<Scene>(std::move(s));
      },
      py::arg("path"),
      "Loads a scene file (.json) or a model (.obj, .gltf, .glb, .ply, .stl, placed in a scene "
      "of its own as `illum render MODEL` does). Raises illum.InputError naming the file and "
      "the place in it.");
}

void bind_materials(py::module_& m) {
  py::class_<MaterialRef> mat(m, "Material",
                              "A material of a scene; setting an attribute edits the scene.");
  mat.def_property_readonly("name", [](const MaterialRef& r) { return r.get().name; });
  mat.def_property("model", &MaterialRef::model, &MaterialRef::set_model,
                   "The reflection model: \"lambert\", \"phong\", \"blinn-phong\" or "
                   "\"cook-torrance\"; changing it keeps the look as far as it can.");
  mat.def_property(
      "ka", [](const MaterialRef& r) { return triple(r.get().ka); },
      [](const MaterialRef& r, const Triple& c) { r.get().ka = vec(c); }, "Ambient reflectance.");
  mat.def_property(
      "kd", [](const MaterialRef& r) { return triple(r.coefficients().kd); },
      [](MaterialRef& r, const Triple& c) {
        r.set("kd", [&](MaterialCoefficients& k) { k.kd = k.base_color = vec(c); });
      },
      "Diffuse reflectance (cook-torrance: its base colour).");
  mat.def_property(
      "ks", [](const MaterialRef& r) { return triple(r.coefficients().ks); },
      [](MaterialRef& r, const Triple& c) {
        r.set("ks", [&](MaterialCoefficients& k) { k.ks = vec(c); });
      },
      "Specular reflectance (phong, blinn-phong).");
  mat.def_property(
      "shininess", [](const MaterialRef& r) { return r.coefficients().shininess; },
      [](MaterialRef& r, float p) {
        if (!(p >= 0)) throw py::value_error("shininess must be >= 0");
        r.set("shininess", [&](MaterialCoefficients& k) { k.shininess = p; });
      },
      "The specular exponent p (phong, blinn-phong).");
  mat.def_property(
      "roughness", [](const MaterialRef& r) { return r.coefficients().roughness; },
      [](MaterialRef& r, float v) {
        if (!(v >= 0 && v <= 1)) throw py::value_error("roughness must be in [0, 1]");
        r.set("roughness", [&](MaterialCoefficients& k) { k.roughness = v; });
      },
      "Cook-Torrance roughness.");
  mat.def_property(
      "metallic", [](const MaterialRef& r) { return r.coefficients().metallic; },
      [](MaterialRef& r, float v) {
        if (!(v >= 0 && v <= 1)) throw py::value_error("metallic must be in [0, 1]");
        r.set("metallic", [&](MaterialCoefficients& k) { k.metallic = v; });
      },
      "Cook-Torrance metallic.");
  mat.def_property(
      "emission", [](const MaterialRef& r) { return triple(r.get().emission); },
      [](const MaterialRef& r, const Triple& c) { r.get().emission = vec(c); }, "Linear RGB.");
  mat.def("__repr__", [](const MaterialRef& r) {
    return "<illum.Material \"" + r.get().name + "\" " + r.model() + ">";
  });
}

void bind_lights_camera_objects(py::module_& m) {
  py::class_<LightRef> light(m, "Light",
                             "A light of a scene; setting an attribute edits the scene.");
  light.def_property_readonly(
      "type", [](const LightRef& l) { return std::string(l.get().type()); },
      "\"directional\", \"point\" or \"spot\".");
  light.def_property("position", &light_position, &set_light_position,
                     "Where a point or spot light is (world space).");
  light.def_property("direction", &light_direction, &set_light_direction,
                     "Where a directional or spot light shines (normalized when set).");
  light.def_property(
      "radiance", [](const LightRef& l) { return triple(l.get().radiance()); },
      [](const LightRef& l, const Triple& c) {
        std::visit([&](auto& k) { k.radiance = vec(c); }, l.get().kind);
      },
      "I_light: the scene file's color times intensity, linear RGB.");
  light.def_property_readonly("casts_shadows",
                              [](const LightRef& l) { return bool(l.get().shadow); });
  light.def("__repr__",
            [](const LightRef& l) { return "<illum.Light " + std::string(l.get().type()) + ">"; });

  py::class_<CameraRef> camera(m, "Camera",
                               "The scene's camera; setting an attribute edits the scene.");
  auto vec_property = [&](const char* name, Vec3 Camera::*member) {
    camera.def_property(
        name, [member](const CameraRef& c) { return triple(c.get().*member); },
        [member](const CameraRef& c, const Triple& v) { c.get().*member = vec(v); });
  };
  vec_property("position", &Camera::position);
  vec_property("target", &Camera::target);
  vec_property("up", &Camera::up);
  auto float_property = [&](const char* name, float Camera::*member) {
    camera.def_property(
        name, [member](const CameraRef& c) { return c.get().*member; },
        [member](const CameraRef& c, float v) {
          if (!(v > 0)) throw py::value_error("must be > 0");
          c.get().*member = v;
        });
  };
  float_property("fov_y", &Camera::fov_y);
  float_property("near", &Camera::near);
  float_property("far", &Camera::far);

  py::class_<ObjectRef> object(m, "Object",
                               "A mesh instance of a scene: its transform and material.");
  object.def_property("transform", &transform_matrix, &set_transform_matrix,
                      "world_from_object as a 4x4 float32 matrix (column vectors: p' = M p).");
  object.def("set_transform", &set_trs, py::arg("translate") = Triple{0, 0, 0},
             py::arg("rotate") = Triple{0, 0, 0}, py::arg("scale") = py::float_(1.0),
             "Sets the transform as a scene file's transform block does: T * Rz * Ry * Rx * S, "
             "rotations in degrees.");
  object.def_property(
      "material", [](const ObjectRef& o) { return o.get().material; },
      [](const ObjectRef& o, uint32_t index) {
        if (index >= o.scene->materials.size())
          throw py::index_error("material index out of range");
        o.get().material = index;
      },
      "The index of its material in Scene.materials.");
  object.def_property_readonly("triangles",
                               [](const ObjectRef& o) { return o.get().mesh->triangle_count(); });
}

}  // namespace illum::python
