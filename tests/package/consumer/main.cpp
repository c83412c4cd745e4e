// Renders the demo scene small through the installed headers and library;
// fails unless the centre pixel shows the scene rather than its background.
#include <illum/render.h>
#include <illum/scene_loader.h>

#include <cstdio>

int main() {
  illum::Scene scene = illum::demo_scene();
  illum::LinearImage image =
      illum::Renderer(1).render(scene, {.width = 32, .height = 18, .samples = 1});
  illum::Rgb centre = image.at(16, 9), background = scene.image.background;
  std::printf("%dx%d, centre %g %g %g\n", image.width, image.height, centre.x, centre.y, centre.z);
  return centre.x == background.x && centre.y == background.y && centre.z == background.z;
}
