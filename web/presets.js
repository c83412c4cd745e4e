// The gallery's plates (apps/gallery/plates.cpp) as one-click presets (01-09,
// 12 and 14; 10, 11 and 13 build their meshes or maps in C++): each
// sets up the scene of one of a plate's panels, the same JSON, so that the
// panels then vary what the plate shows side by side. Kept in step with
// plates.cpp by hand: the numbers are copied from there.
'use strict';

const BACKGROUND = { samples: 4, background: [0.06, 0.06, 0.08] };

function directionalFrom(degrees) {  // around y, 0 = from the viewer
  const r = (degrees * Math.PI) / 180;
  return [{ type: 'directional', direction: [-Math.sin(r), -0.3, -Math.cos(r)] }];
}

function sphereScene(material, lights, extra = {}, segments = 64, rings = 32) {
  return Object.assign({ format: 'illum/1', image: Object.assign({}, BACKGROUND),
    camera: { position: [0, 0, 3.6], target: [0, 0, 0], fov_y: 40 }, materials: { m: material }, lights,
    objects: [{ primitive: 'sphere', material: 'm', segments, rings }] }, extra);
}

function rowScene(lightExtra, extra) {
  const objects = [{ primitive: 'plane', material: 'floor', transform: { scale: [6, 1, 30], translate: [0, -1, -10] } }];
  for (let i = 0; i < 6; ++i)
    objects.push({ primitive: 'sphere', material: 'ball', transform: { translate: [i % 2 ? 1.2 : -1.2, -0.4, 2 - 4 * i], scale: 0.6 } });
  return Object.assign({ format: 'illum/1', image: Object.assign({}, BACKGROUND),
    camera: { position: [0, 1.2, 6], target: [0, -0.5, -6], fov_y: 45 }, ambient: [0.05, 0.05, 0.05],
    materials: { floor: { model: 'lambert', kd: [0.7, 0.7, 0.7] },
                 ball: { model: 'blinn-phong', kd: [0.8, 0.3, 0.2], ks: [0.4, 0.4, 0.4], shininess: 40 } },
    lights: [Object.assign({ type: 'point', position: [0, 2, 4] }, lightExtra)], objects }, extra);
}

// A floor of 2 x 2 squares (8 triangles) under a point light at (lx, 0.8, lz).
function quadScene(shading, lx, lz) {
  return { format: 'illum/1', image: Object.assign({}, BACKGROUND), shading,
    camera: { position: [0, 4.2, 3.2], target: [0, 0, 0], fov_y: 45 }, ambient: [0.05, 0.05, 0.05],
    materials: { m: { model: 'blinn-phong', kd: [0.25, 0.25, 0.45], ks: [1, 1, 1], shininess: 120 } },
    lights: [{ type: 'point', position: [lx, 0.8, lz] }],
    objects: [{ primitive: 'plane', material: 'm', subdivisions: 2, transform: { scale: 4 } }] };
}

function shadowScene() {
  return { format: 'illum/1', image: Object.assign({}, BACKGROUND),
    camera: { position: [3.5, 3, 5], target: [0, 0.3, 0], fov_y: 40 }, ambient: [0.12, 0.12, 0.12],
    materials: { floor: { model: 'lambert', kd: [0.75, 0.75, 0.7] },
                 red: { model: 'blinn-phong', kd: [0.8, 0.2, 0.15], ks: [0.4, 0.4, 0.4], shininess: 40 },
                 blue: { model: 'blinn-phong', kd: [0.2, 0.35, 0.8], ks: [0.4, 0.4, 0.4], shininess: 40 } },
    lights: [{ type: 'spot', position: [-2, 4.5, 1.5], direction: [2, -4.5, -1.5], cutoff: 40,
               shadow: { enabled: true, resolution: 1024 } }],
    objects: [{ primitive: 'plane', material: 'floor', transform: { scale: 8 } },
              { primitive: 'cube', material: 'red', transform: { translate: [-0.6, 0.5, 0] } },
              { primitive: 'sphere', material: 'blue', transform: { translate: [0.9, 0.6, 0.4], scale: 0.6 } }] };
}

const PLATE_PRESETS = {
  '01 diffuse: light at 45°': () => sphereScene({ model: 'lambert', kd: [0.8, 0.55, 0.3] }, directionalFrom(45),
                                               { ambient: [0.12, 0.12, 0.12] }),
  '02 ambient: I_a = 0.25': () => sphereScene({ model: 'lambert', kd: [0.3, 0.6, 0.9] }, directionalFrom(110),
                                             { ambient: [0.25, 0.25, 0.25] }),
  '03 attenuation: 1 / (1 + 0.25 d)': () => rowScene({ attenuation: [1, 0.25, 0] }, {}),
  '04 fog: linear, 6 to 24': () => rowScene({}, { fog: { mode: 'linear', start: 6, end: 24, color: [0.5, 0.55, 0.6] } }),
  '05 Phong k_s 0.6, p 50': () => sphereScene({ model: 'phong', kd: [0.45, 0.12, 0.1], ks: [0.6, 0.6, 0.6], shininess: 50 },
                                            directionalFrom(25), { ambient: [0.1, 0.1, 0.1] }),
  '06 Phong against Blinn-Phong, p 30': () => sphereScene({ model: 'phong', kd: [0.2, 0.35, 0.6], ks: [0.7, 0.7, 0.7], shininess: 30 },
                                                        directionalFrom(60), { ambient: [0.08, 0.08, 0.08] }),
  '07 metal and plastic: metal': () => sphereScene({ preset: 'metal', color: [0.85, 0.6, 0.2], shininess: 60 },
                                                  directionalFrom(30), { ambient: [0.15, 0.15, 0.15] }),
  '08 shading models: Gouraud, 10 x 6': () => sphereScene(
    { model: 'blinn-phong', kd: [0.3, 0.6, 0.35], ks: [0.6, 0.6, 0.6], shininess: 40 }, directionalFrom(30),
    { ambient: [0.1, 0.1, 0.1], shading: 'gouraud' }, 10, 6),
  '09 Gouraud: the highlight inside a square vanishes': () => quadScene('gouraud', 1.19, 0.58),
  '12 shadow buffering: shadowed spot light': shadowScene,
  '14 Cook-Torrance: metal, roughness 0.4': () => sphereScene(
    { model: 'cook-torrance', base_color: [0.95, 0.95, 0.95], metallic: 1, roughness: 0.4 }, directionalFrom(35),
    { ambient: [0.05, 0.05, 0.05] }),
};
