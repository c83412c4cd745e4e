// The viewer's decisions, without a window: the orbiting camera, what each
// key switches, and the scene a frame renders.
#include <gtest/gtest.h>

#include <set>

#include "illum/scene_loader.h"
#include "test_support.h"
#include "viewer/view_state.h"

namespace illum::viewer {
namespace {

Scene demo() {
  return test::scene_from(R"({"camera": {"position": [1, 2, 5], "target": [0, 0.5, 0]},
    "fog": {"mode": "linear", "start": 2, "end": 9},
    "lights": [{"type": "directional", "direction": [0, -1, 0], "shadow": {}},
               {"type": "point", "position": [2, 2, 0]}],
    "materials": {"m": {"model": "phong", "kd": [0.5, 0.4, 0.3], "ks": [0.3, 0.3, 0.3],
                        "shininess": 62, "texture_filter": "bilinear"}},
    "objects": [{"primitive": "sphere", "material": "m"}]})");
}

TEST(ViewState, OrbitCameraRoundTripsTheScenesCamera) {
  Camera c = demo().camera.value();
  Camera back = OrbitCamera::from(c).camera();
  test::expect_near(back.position, c.position, 1e-5f);
  test::expect_near(back.target, c.target, 1e-6f);
}

TEST(ViewState, OrbitKeepsTheDistanceZoomShortensItPanMovesTheTarget) {
  OrbitCamera o = OrbitCamera::from(demo().camera.value());
  float d = length(o.camera().position - o.target);
  o.orbit(50, -20);
  EXPECT_NEAR(length(o.camera().position - o.target), d, 1e-4);
  o.zoom(3);
  EXPECT_NEAR(length(o.camera().position - o.target), d * 0.729f, 1e-3);
  Vec3 before = o.target;
  o.pan(10, 0, 480);
  EXPECT_GT(length(o.target - before), 0.01f);
  o.orbit(0, 100000);  // pitch stops short of the pole
  EXPECT_LT(o.pitch, 1.56f);
}

TEST(ViewState, KeysSwitchWhatTheySay) {
  Scene scene = demo();
  ViewState s = initial_state(scene, 640, 480);
  ASSERT_EQ(s.lights.size(), 2u);
  EXPECT_TRUE(press(s, '1'));
  EXPECT_EQ(s.shading, ShadingModel::flat);
  EXPECT_TRUE(press(s, '2'));
  EXPECT_EQ(s.shading, ShadingModel::gouraud);
  EXPECT_TRUE(press(s, 's'));
  EXPECT_FALSE(s.shadows);
  EXPECT_TRUE(press(s, 'f'));
  EXPECT_FALSE(s.fog);
  EXPECT_TRUE(press(s, 't'));
  EXPECT_FALSE(s.maps);
  EXPECT_TRUE(press(s, 'l'));
  EXPECT_EQ(s.selected_light, 1);
  Vec3 before = std::get<PointLight>(s.lights[1].kind).position;
  EXPECT_TRUE(press(s, kRight));
  Vec3 after = std::get<PointLight>(s.lights[1].kind).position;
  EXPECT_GT(length(after - before), 0.1f);
  // About the orbit target, at the same distance.
  EXPECT_NEAR(length(after - s.camera.target), length(before - s.camera.target), 1e-4);
  s.camera.orbit(40, 0);
  EXPECT_TRUE(press(s, 'r'));
  test::expect_near(s.camera.camera().position, scene.camera->position, 1e-5f);
  EXPECT_FALSE(press(s, 'x'));  // not a key of the viewer
}

TEST(ViewState, TheFramesSceneAppliesTheSwitches) {
  Scene scene = demo();
  ViewState s = initial_state(scene, 640, 480);
  s.shadows = s.fog = false;
  s.shading = ShadingModel::flat;
  Scene v = view_scene(scene, s);
  EXPECT_EQ(v.shading, ShadingModel::flat);
  EXPECT_EQ(v.fog.mode, FogMode::none);
  for (const Light& light : *v.lights) EXPECT_FALSE(light.shadow);
  EXPECT_TRUE((*view_scene(scene, initial_state(scene, 640, 480)).lights)[0].shadow);
}

TEST(ViewState, ModelsCycleThroughEveryRegisteredOneAndBack) {
  Scene scene = demo();
  ViewState s = initial_state(scene, 640, 480);
  std::set<std::size_t> seen;
  for (std::size_t k = 0; k < std::variant_size_v<Brdf>; ++k) {
    press(s, 'm');
    const Brdf b = view_scene(scene, s).materials.back().brdf;
    seen.insert(b.index());
    if (const auto* ct = std::get_if<CookTorrance>(&b)) {
      // Phong p = 62 as a lobe of the same width: alpha^2 = 2 / (p + 2).
      EXPECT_NEAR(ct->alpha * ct->alpha, 2.0 / 64, 1e-5);
      test::expect_near(ct->base_color, {0.5f, 0.4f, 0.3f});
    }
  }
  EXPECT_EQ(seen.size(), std::variant_size_v<Brdf>);
  press(s, 'm');  // back to each material's own
  EXPECT_TRUE(std::holds_alternative<Phong>(view_scene(scene, s).materials.back().brdf));
}

TEST(ViewState, ACyclesThroughTheTermsAndBackToTheImage) {
  Scene scene = demo();
  ViewState s = initial_state(scene, 640, 480);
  EXPECT_FALSE(shown_aov(s));
  std::vector<Aov> seen;
  for (std::size_t k = 0; k < std::size(kViewerAovs); ++k) {
    EXPECT_TRUE(press(s, 'a'));
    ASSERT_TRUE(shown_aov(s));
    seen.push_back(*shown_aov(s));
  }
  EXPECT_EQ(seen.front(), Aov::ambient);
  EXPECT_EQ(seen[1], Aov::diffuse);
  EXPECT_EQ(seen[2], Aov::specular);
  EXPECT_NE(status_line(s, 1, 1).find("showing depth"), std::string::npos) << status_line(s, 1, 1);
  EXPECT_TRUE(press(s, 'a'));
  EXPECT_FALSE(shown_aov(s));
  EXPECT_EQ(status_line(s, 1, 1).find("showing"), std::string::npos);
}

TEST(ViewState, StatusLineShowsFrameTimeAndTriangles) {
  Scene scene = demo();
  ViewState s = initial_state(scene, 640, 480);
  std::string line = status_line(s, 12.5, 1984);
  EXPECT_NE(line.find("12.5 ms"), std::string::npos) << line;
  EXPECT_NE(line.find("1984 triangles"), std::string::npos) << line;
  EXPECT_GE(help_lines().size(), 8u);
}

}  // namespace
}  // namespace illum::viewer
