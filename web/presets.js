// The gallery's plates (apps/gallery/plates.cpp) as one-click presets, one
// for each of the lecture's fourteen: each sets up the scene of one of a
// plate's panels, the same JSON, so that the panels then vary what the
// plate shows side by side. Plates 10, 11 and 13 build their meshes and
// maps in C++: here the same meshes become OBJ text and the maps PNG
// images, made in the page and put into the module's file system before
// the scene that names them (PLATE_FILES). Kept in step with plates.cpp by
// hand: the numbers are copied from there.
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

// An OBJ of triangles (0-based indices) with a normal per vertex.
function objText(positions, normals, triangles) {
  const lines = positions.map((p) => `v ${p.join(' ')}`).concat(normals.map((n) => `vn ${n.join(' ')}`));
  for (let t = 0; t < triangles.length; t += 3) {
    const f = [0, 1, 2].map((k) => `${triangles[t + k] + 1}//${triangles[t + k] + 1}`);
    lines.push(`f ${f.join(' ')}`);
  }
  return lines.join('\n') + '\n';
}

// Plate 10's panel (t_vertex_mesh): left one quad, right two, whose shared
// vertex (0, 0) lies on the left quad's edge without being its vertex.
function tVertexObj() {
  const positions = [[-2, -1, 0], [0, -1, 0], [0, 1, 0], [-2, 1, 0], [2, -1, 0], [2, 0, 0], [0, 0, 0], [2, 1, 0]];
  const triangles = [4, 5, 6, 4, 6, 1, 6, 5, 7, 6, 7, 2, 0, 1, 2, 0, 2, 3];
  return objText(positions, positions.map(() => [0, 0, 1]), triangles);
}

// Plate 11's corrugated strip (corrugated_mesh): ridges at every other
// vertex, the averaged vertex normals all straight up but at the two edges.
function corrugatedObj() {
  const columns = 12, rows = 2, positions = [], normals = [], triangles = [];
  for (let j = 0; j <= rows; ++j)
    for (let i = 0; i <= columns; ++i) {
      positions.push([-2.4 + 0.4 * i, i % 2 ? 0.25 : 0, -1.5 + 1.5 * j]);
      const edge = i === 0 || i === columns;
      const s = (i === 0) === (i % 2 === 0) ? -1 : 1;
      const n = edge ? [s * 0.25, 0.4, 0] : [0, 1, 0];
      const l = Math.hypot(...n);
      normals.push(n.map((c) => c / l));
    }
  for (let j = 0; j < rows; ++j)
    for (let i = 0; i < columns; ++i) {
      const a = j * (columns + 1) + i, b = a + 1, c = a + columns + 1, d = c + 1;
      triangles.push(a, c, b, b, c, d);
    }
  return objText(positions, normals, triangles);
}

// A PNG of `width` x `height` whose texel (i, j), row 0 at the top, is
// rgb(i, j) in bytes.
async function pngBytes(width, height, rgb) {
  const canvas = new OffscreenCanvas(width, height);
  const context = canvas.getContext('2d');
  const image = context.createImageData(width, height);
  for (let j = 0; j < height; ++j)
    for (let i = 0; i < width; ++i) {
      const at = 4 * (j * width + i), c = rgb(i, j);
      image.data.set([c[0], c[1], c[2], 255], at);
    }
  context.putImageData(image, 0, 0);
  return (await canvas.convertToBlob({ type: 'image/png' })).arrayBuffer();
}

const srgbByte = (v) => Math.round(255 * (v <= 0.0031308 ? 12.92 * v : 1.055 * v ** (1 / 2.4) - 0.055));

// Plate 13's maps (checker_texture, height_texture): the checks' linear
// colours sRGB-encoded, as a colour map is decoded; ripples of height in
// u and v as grey data.
const checkerPng = () => pngBytes(128, 128, (i, j) =>
  ((Math.floor(i / 16) + Math.floor(j / 16)) % 2 ? [0.9, 0.85, 0.7] : [0.15, 0.3, 0.6]).map(srgbByte));
const heightPng = () => pngBytes(256, 256, (i, j) => {
  const h = 0.5 + 0.25 * Math.sin((i * 2 * Math.PI) / 16) + 0.25 * Math.sin((j * 2 * Math.PI) / 32);
  return [0, 1, 2].map(() => Math.round(255 * h));
});

// Plate 10's and 11's scenes (facing_panel_scene, parallel_normals).
function tVertexScene() {
  return { format: 'illum/1', image: Object.assign({}, BACKGROUND), shading: 'gouraud',
    camera: { position: [0, 0, 4.2], target: [0, 0, 0], fov_y: 45 }, ambient: [0.05, 0.05, 0.05],
    materials: { m: { model: 'blinn-phong', kd: [0.5, 0.45, 0.3], ks: [0.9, 0.9, 0.9], shininess: 25 } },
    lights: [{ type: 'point', position: [0, 0, 1.2] }],
    objects: [{ mesh: 'presets/t_vertices.obj', material: 'm' }] };
}
function corrugatedScene() {
  return { format: 'illum/1', image: Object.assign({}, BACKGROUND), shading: 'gouraud',
    camera: { position: [0, 3.2, 3.6], target: [0, 0, 0], fov_y: 45 }, ambient: [0.08, 0.08, 0.08],
    materials: { m: { model: 'blinn-phong', kd: [0.6, 0.5, 0.35], ks: [0.3, 0.3, 0.3], shininess: 20 } },
    lights: [{ type: 'directional', direction: [-1, -0.6, -0.3] }],
    objects: [{ mesh: 'presets/corrugated.obj', material: 'm' }] };
}
const texturedSphere = (maps) => sphereScene(
  Object.assign({ model: 'blinn-phong', kd: [0.8, 0.8, 0.8], ks: [0.4, 0.4, 0.4], shininess: 40 }, maps),
  directionalFrom(35), { ambient: [0.1, 0.1, 0.1] });

const text = (path, content) => ({ path, bytes: new TextEncoder().encode(content).buffer });

// The files a preset's scene names, made when it is chosen.
const PLATE_FILES = {
  '10 T-vertices: Gouraud, a seam at the T-vertex': async () => [text('presets/t_vertices.obj', tVertexObj())],
  '11 parallel normals: Gouraud sees a flat strip': async () => [text('presets/corrugated.obj', corrugatedObj())],
  '13 texture and bump: texture map': async () => [{ path: 'presets/checker.png', bytes: await checkerPng() }],
  '13 texture and bump: bump map': async () => [{ path: 'presets/ripples.png', bytes: await heightPng() }],
};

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
  '10 T-vertices: Gouraud, a seam at the T-vertex': tVertexScene,
  '11 parallel normals: Gouraud sees a flat strip': corrugatedScene,
  '12 shadow buffering: shadowed spot light': shadowScene,
  '13 texture and bump: texture map': () => texturedSphere({ texture: 'presets/checker.png' }),
  '13 texture and bump: bump map': () => texturedSphere({ bump: 'presets/ripples.png', bump_scale: 0.05 }),
  '14 Cook-Torrance: metal, roughness 0.4': () => sphereScene(
    { model: 'cook-torrance', base_color: [0.95, 0.95, 0.95], metallic: 1, roughness: 0.4 }, directionalFrom(35),
    { ambient: [0.05, 0.05, 0.05] }),
};
