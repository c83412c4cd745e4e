// The illumination equation as pictures (spec, "Additions: outputs"): one
// scene's ambient, diffuse and specular terms side by side with their sum,
// under Phong shading and under Gouraud, whose vertices miss the highlight.
#include <string>

#include "gallery/panels.h"
#include "gallery/plates.h"

namespace illum::gallery {

namespace {

// The lecture's sphere: a Phong material lit by one point light up and to
// the left, with ambient light; no emission and no environment, so the
// three terms are the whole equation.
Scene lecture_sphere(const char* shading) {
  return scene_from(std::string(R"({"image": {"samples": 4, "background": [0, 0, 0]},
    "camera": {"position": [0, 0, 3.6], "target": [0, 0, 0], "fov_y": 40},
    "shading": ")") +
                    shading + R"(", "ambient": [0.25, 0.25, 0.25],
    "lights": [{"type": "point", "position": [-3, 3, 4], "intensity": 1}],
    "materials": {"m": {"model": "phong", "ka": [0.5, 0.3, 0.2], "kd": [0.6, 0.35, 0.25],
                        "ks": [0.35, 0.35, 0.35], "shininess": 30}},
    "objects": [{"primitive": "sphere", "material": "m", "segments": 24, "rings": 12}]})");
}

// A panel showing `term` of `scene` alone, encoded as the image is.
Panel term_panel(std::string label, const Scene& scene, Aov term) {
  auto shared = std::make_shared<const Scene>(scene);
  return {std::move(label), [shared, term](Renderer& renderer, int width, int height) {
            RenderOptions options;
            options.width = width;
            options.height = height;
            options.aovs = {term};
            renderer.render(*shared, options);
            return encode(renderer.aov_images().images.at(0).image, shared->image.encoding);
          }};
}

Plate equation_terms() {
  Plate p{"20_equation_terms",
          "The illumination equation, term by term",
          "I = I_a k_a + f_att I_l (k_d (n.s) + k_s (r.v)^p): each term rendered alone "
          "(`illum render --aov ambient,diffuse,specular`) and their sum, the image. Top, Phong "
          "shading; bottom, Gouraud on the same coarse sphere, whose vertex terms lose the "
          "highlight's shape.",
          4,
          {}};
  for (const char* shading : {"phong", "gouraud"}) {
    const Scene scene = lecture_sphere(shading);
    const std::string s = shading;
    p.panels.push_back(term_panel(s + ": ambient I_a k_a", scene, Aov::ambient));
    p.panels.push_back(term_panel(s + ": diffuse k_d I (n.s)", scene, Aov::diffuse));
    p.panels.push_back(term_panel(s + ": specular k_s I (r.v)^p", scene, Aov::specular));
    p.panels.push_back(rendered(s + ": the sum, I", scene));
  }
  return p;
}

}  // namespace

std::vector<Plate> equation_plates() {
  return {equation_terms()};
}

}  // namespace illum::gallery
