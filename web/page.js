// The page: the scene is a JSON object here; every control edits it and
// sends it, as text, to the render worker, which parses it with the
// library's own parser (so a bad value's message is the command line's,
// with its JSON path) and renders it. window.illumPage is the page's state,
// which tests/web/web_test.mjs reads.
'use strict';

const $ = (id) => document.getElementById(id);
const params = new URLSearchParams(location.search);
const page = {
  scene: null, demoText: '', file: 'demo.json', light: 0, material: '',
  nextId: 0, inFlight: false, queued: null, lastRequest: null,
  frames: 0, showShadowMap: false, term: 'final', lastFrame: null, lastError: null, threads: 0, ready: false,
};
window.illumPage = page;
const worker = new Worker('render_worker.js');

// ---- rendering: one request in flight, only the newest one queued
function send(request) {
  page.inFlight = true;
  worker.postMessage(request);
}

function requestRender(text) {
  if (!page.ready) return;
  const request = { type: 'render', id: ++page.nextId, file: page.file,
                    json: text ?? JSON.stringify(page.scene),
                    term: page.term === 'final' ? '' : page.term,
                    shadowLight: $('shadow-view') && $('shadow-view').checked ? page.light : -1 };
  page.lastRequest = request;
  if (page.inFlight) page.queued = request;  // a newer request replaces a waiting one
  else send(request);
}

function showFrame(m) {
  const canvas = $('image');
  if (canvas.width !== m.width || canvas.height !== m.height) {
    canvas.width = m.width;
    canvas.height = m.height;
  }
  canvas.getContext('2d').putImageData(new ImageData(m.pixels, m.width, m.height), 0, 0);
  // A scene without a camera is framed by the library: the page adopts
  // that camera, the same image, so that the mouse can move it.
  if (page.scene && !page.scene.camera && m.camera && m.id === page.lastRequest.id) page.scene.camera = m.camera;
  page.frames += 1;
  page.lastFrame = { id: m.id, width: m.width, height: m.height, ms: m.ms, renderMs: m.renderMs };
  $('frame-info').textContent = `${m.width}x${m.height}: ${m.ms.toFixed(1)} ms a frame ` +
    `(render ${m.renderMs.toFixed(1)} ms + parse and encode; ${page.threads} thread${page.threads > 1 ? 's' : ''})`;
  $('error').hidden = true;
  showShadowMap(m.shadow);
}

function showShadowMap(shadow) {
  const canvas = $('shadow-canvas');
  if (!canvas) return;
  canvas.hidden = !shadow;
  if (!shadow) return;
  canvas.width = shadow.width;
  canvas.height = shadow.height;
  canvas.getContext('2d').putImageData(new ImageData(shadow.pixels, shadow.width, shadow.height), 0, 0);
}

function showError(message, id) {
  page.lastError = { id, message };
  $('error').textContent = message;
  $('error').hidden = false;
}

worker.onmessage = (event) => {
  const m = event.data;
  if (m.type === 'ready') {
    page.ready = true;
    page.threads = m.threads;
    $('status').textContent = `${m.threads} thread${m.threads > 1 ? 's' : ''}` +
      (self.crossOriginIsolated ? ', cross-origin isolated' : '');
    page.demoText = m.demo;
    loadSceneText(m.demo, 'demo.json');
    return;
  }
  if (m.type === 'frame') showFrame(m);
  else if (m.type === 'error') showError(m.message, m.id);
  page.inFlight = false;
  if (page.queued) {
    const next = page.queued;
    page.queued = null;
    send(next);
  }
};

// ---- the scene
function imageSize() {
  const [w, h] = $('size-select').value.split('x').map(Number);
  return { width: w, height: h, samples: Number($('samples-select').value) };
}

function applyImageSettings() {
  const s = page.scene;
  if (s.image === undefined) s.image = {};
  if (typeof s.image !== 'object' || s.image === null) return;  // the library reports it
  Object.assign(s.image, imageSize());
}

// A scene's text: an object goes to the panels; any text, valid or not,
// goes to the library, whose message says what is wrong and where.
function loadSceneText(text, file) {
  page.file = file;
  let scene;
  try {
    scene = JSON.parse(text);
  } catch (_) {
    requestRender(text);
    return;
  }
  if (typeof scene !== 'object' || scene === null || Array.isArray(scene)) {
    requestRender(text);
    return;
  }
  page.scene = scene;
  page.light = 0;
  page.material = Object.keys(scene.materials || {})[0] || '';
  applyImageSettings();
  buildPanels();
  requestRender();
}

// The same scene again (for timing it).
page.rerender = () => requestRender();

function changed() {
  refreshEquation();
  requestRender();
}

function refreshEquation() {
  $('equation').textContent = equationText(page.scene, page.light, page.material) +
    (page.term === 'final' ? '' : `\nshown: the ${page.term} term alone (before fog)`);
}

// ---- controls
const toHex = (c) => '#' + c.map((v) => Math.round(Math.min(Math.max(v, 0), 1) * 255)
  .toString(16).padStart(2, '0')).join('');
const fromHex = (h) => [1, 3, 5].map((i) => parseInt(h.substr(i, 2), 16) / 255);

function addRow(panel, label, ...inputs) {
  const row = document.createElement('label');
  row.append(label, ...inputs);
  panel.append(row);
  return row;
}

function makeInput(type, id, attributes) {
  const input = document.createElement('input');
  input.type = type;
  if (id) input.id = id;
  Object.assign(input, attributes);
  return input;
}

function rangeField(panel, id, label, [min, max, step], get, set) {
  const input = makeInput('range', id, { min, max, step, value: get() });
  const out = document.createElement('output');
  out.textContent = fmt(get());
  input.addEventListener('input', () => {
    set(Number(input.value));
    out.textContent = fmt(input.value);
    changed();
  });
  addRow(panel, label, input, out);
}

function selectField(panel, id, label, options, get, set, rebuild) {
  const select = document.createElement('select');
  select.id = id;
  for (const o of options) select.add(new Option(o, o));
  select.value = get();
  select.addEventListener('change', () => {
    set(select.value);
    if (rebuild) buildPanels();
    changed();
  });
  addRow(panel, label, select);
}

function colorField(panel, id, label, get, set) {
  const input = makeInput('color', id, { value: toHex(get()) });
  input.addEventListener('input', () => {
    set(fromHex(input.value));
    changed();
  });
  addRow(panel, label, input);
}

function vec3Field(panel, id, label, get, set) {
  const box = document.createElement('span');
  box.className = 'vec3';
  const inputs = get().map((v, i) => makeInput('number', `${id}-${'xyz'[i]}`, { value: v, step: 0.1 }));
  for (const input of inputs) {
    input.addEventListener('input', () => {
      set(inputs.map((x) => Number(x.value)));
      changed();
    });
  }
  box.append(...inputs);
  addRow(panel, label, box);
}

function checkField(panel, id, label, get, set) {
  const input = makeInput('checkbox', id, { checked: get() });
  input.addEventListener('change', () => {
    set(input.checked);
    buildPanels();
    changed();
  });
  addRow(panel, label, input);
}

function clearPanel(id) {
  const panel = $(id);
  panel.replaceChildren(panel.querySelector('legend'));
  return panel;
}

// ---- the lecture's panels
function buildLightPanel() {
  const panel = clearPanel('light-panel');
  const lights = page.scene.lights || [];
  if (!lights.length) {
    const add = document.createElement('button');
    add.textContent = 'add a light (the scene has the default one)';
    add.onclick = () => {
      page.scene.lights = [{ type: 'directional', direction: [-1, -1, -1], intensity: 1 }];
      buildPanels();
      changed();
    };
    panel.append(add);
    return;
  }
  selectField(panel, 'light-select', 'light', lights.map((l, i) => `${i}`), () => `${page.light}`,
              (v) => { page.light = Number(v); }, true);
  const light = lights[page.light];
  selectField(panel, 'light-type', 'type', ['directional', 'point', 'spot', 'ambient'],
              () => light.type, (v) => { light.type = v; }, true);
  colorField(panel, 'light-color', 'colour', () => light.color || [1, 1, 1], (v) => { light.color = v; });
  rangeField(panel, 'light-intensity', 'intensity', [0, 10, 0.01], () => light.intensity ?? 1,
             (v) => { light.intensity = v; });
  if (light.type === 'point' || light.type === 'spot') {
    vec3Field(panel, 'light-position', 'position', () => light.position || [0, 0, 0],
              (v) => { light.position = v; });
    vec3Field(panel, 'light-attenuation', 'k_c k_l k_q', () => light.attenuation || [1, 0, 0],
              (v) => { light.attenuation = v; });
  }
  if (light.type === 'directional' || light.type === 'spot')
    vec3Field(panel, 'light-direction', 'direction', () => light.direction || [0, 0, -1],
              (v) => { light.direction = v; });
  if (light.type === 'spot') {
    rangeField(panel, 'light-cutoff', 'cutoff°', [1, 90, 0.5], () => light.cutoff ?? 45,
               (v) => { light.cutoff = v; });
    rangeField(panel, 'light-exponent', 'exponent', [0, 128, 1], () => light.exponent ?? 0,
               (v) => { light.exponent = v; });
  }
}

const PRESET_COLOR = [0.8, 0.5, 0.2];

function buildMaterialPanel() {
  const panel = clearPanel('material-panel');
  const names = Object.keys(page.scene.materials || {});
  if (!names.length) {
    panel.append('the scene has no named materials');
    return;
  }
  selectField(panel, 'material-select', 'material', names, () => page.material,
              (v) => { page.material = v; }, true);
  const m = page.scene.materials[page.material];
  const eff = () => effectiveMaterial(m);
  selectField(panel, 'material-model', 'model', ['lambert', 'phong', 'blinn-phong', 'cook-torrance'],
              () => eff().model, (v) => { m.model = v; }, true);
  if (eff().model === 'cook-torrance') {
    colorField(panel, 'material-base-color', 'base colour', () => eff().base_color, (v) => { m.base_color = v; });
    rangeField(panel, 'material-roughness', 'roughness', [0, 1, 0.01], () => eff().roughness, (v) => { m.roughness = v; });
    rangeField(panel, 'material-metallic', 'metallic', [0, 1, 0.01], () => eff().metallic, (v) => { m.metallic = v; });
  } else {
    selectField(panel, 'material-preset', 'preset', ['none', 'metal', 'plastic'], () => m.preset || 'none', (v) => {
      // A preset's coefficients come from its colour: explicit ones would override it.
      for (const key of ['ka', 'kd', 'ks']) delete m[key];
      if (v === 'none') delete m.preset;
      else { m.preset = v; m.color = m.color || PRESET_COLOR; }
    }, true);
    if (m.preset) colorField(panel, 'material-color', 'preset colour', () => m.color, (v) => { m.color = v; });
    colorField(panel, 'material-ka', 'k_a', () => eff().ka, (v) => { m.ka = v; });
    colorField(panel, 'material-kd', 'k_d', () => eff().kd, (v) => { m.kd = v; });
    colorField(panel, 'material-ks', 'k_s', () => eff().ks, (v) => { m.ks = v; });
    rangeField(panel, 'material-shininess', 'shininess p', [0, 1000, 1], () => eff().shininess, (v) => { m.shininess = v; });
  }
  checkField(panel, 'material-texture', 'texture (bricks)', () => !!m.texture,
             (on) => { if (on) m.texture = 'textures/bricks.png'; else delete m.texture; });
  checkField(panel, 'material-bump', 'bump map (bricks)', () => !!m.bump,
             (on) => { if (on) m.bump = 'textures/bricks.png'; else delete m.bump; });
}

function buildShadingPanel() {
  const panel = clearPanel('shading-panel');
  const s = page.scene;
  selectField(panel, 'shading', 'shading', ['flat', 'gouraud', 'phong'], () => s.shading || 'phong',
              (v) => { s.shading = v; });
  selectField(panel, 'term-select', 'show', ['final', 'ambient', 'diffuse', 'specular', 'emission', 'environment', 'albedo', 'normal', 'depth'], () => page.term,
              (v) => { page.term = v; });
  colorField(panel, 'ambient', 'ambient I_a', () => s.ambient || [0.1, 0.1, 0.1], (v) => { s.ambient = v; });
  selectField(panel, 'fog-mode', 'fog', ['none', 'linear', 'exp', 'exp2'], () => (s.fog && s.fog.mode) || 'none', (v) => {
    if (v === 'none') delete s.fog;
    else s.fog = Object.assign({ color: [0.7, 0.7, 0.7], start: 5, end: 20, density: 0.08 }, s.fog, { mode: v });
  }, true);
  if (!s.fog) return;
  colorField(panel, 'fog-color', 'fog colour', () => s.fog.color || [0.7, 0.7, 0.7], (v) => { s.fog.color = v; });
  if (s.fog.mode === 'linear') {
    rangeField(panel, 'fog-start', 'start', [0, 60, 0.1], () => s.fog.start ?? 5, (v) => { s.fog.start = v; });
    rangeField(panel, 'fog-end', 'end', [0, 60, 0.1], () => s.fog.end ?? 20, (v) => { s.fog.end = v; });
  } else {
    rangeField(panel, 'fog-density', 'density', [0, 0.5, 0.001], () => s.fog.density ?? 0.08, (v) => { s.fog.density = v; });
  }
}

function buildShadowPanel() {
  const panel = clearPanel('shadow-panel');
  const light = (page.scene.lights || [])[page.light];
  if (!light || light.type === 'ambient') {
    panel.append('no shadows from this light');
    return;
  }
  const shadow = () => (typeof light.shadow === 'object' ? light.shadow : {});
  checkField(panel, 'shadow-enabled', `light ${page.light} casts shadows`,
             () => !!light.shadow && shadow().enabled !== false,
             (on) => { if (on) light.shadow = Object.assign({}, shadow(), { enabled: true }); else delete light.shadow; });
  if (!light.shadow) return;
  selectField(panel, 'shadow-resolution', 'resolution', ['256', '512', '1024', '2048', '4096'],
              () => `${shadow().resolution ?? 2048}`, (v) => { light.shadow.resolution = Number(v); });
  selectField(panel, 'shadow-filter', 'filter', ['none', 'pcf'], () => shadow().filter || 'pcf',
              (v) => { light.shadow.filter = v; });
  rangeField(panel, 'shadow-kernel', 'PCF kernel', [1, 9, 2], () => shadow().kernel ?? 3,
             (v) => { light.shadow.kernel = v; });
  checkField(panel, 'shadow-view', 'show the map from the light', () => page.showShadowMap,
             (on) => { page.showShadowMap = on; });
  const canvas = document.createElement('canvas');
  canvas.id = 'shadow-canvas';
  canvas.className = 'shadow-map';
  canvas.hidden = true;
  panel.append(canvas);
}

function buildPanels() {
  buildLightPanel();
  buildMaterialPanel();
  buildShadingPanel();
  buildShadowPanel();
  refreshEquation();
}

// ---- orbit (drag), pan (shift-drag or right-drag) and zoom (wheel)
const sub = (a, b) => a.map((v, i) => v - b[i]);
const add = (a, b) => a.map((v, i) => v + b[i]);
const scale = (a, k) => a.map((v) => v * k);
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const normalize = (a) => scale(a, 1 / Math.hypot(...a));

function camera() {
  const s = page.scene;
  if (!s.camera || !s.camera.position) s.camera = Object.assign({ position: [0, 0, 5], target: [0, 0, 0] }, s.camera);
  s.camera.target = s.camera.target || [0, 0, 0];
  return s.camera;
}

function orbit(dx, dy) {
  const cam = camera();
  const offset = sub(cam.position, cam.target);
  const r = Math.hypot(...offset);
  let azimuth = Math.atan2(offset[0], offset[2]);
  let elevation = Math.asin(Math.max(-1, Math.min(1, offset[1] / r)));
  azimuth -= dx * 0.01;
  elevation = Math.max(-1.5, Math.min(1.5, elevation + dy * 0.01));
  cam.position = add(cam.target, [r * Math.cos(elevation) * Math.sin(azimuth), r * Math.sin(elevation),
                                  r * Math.cos(elevation) * Math.cos(azimuth)]);
}

function pan(dx, dy) {
  const cam = camera();
  const forward = normalize(sub(cam.target, cam.position));
  const right = normalize(cross(forward, cam.up || [0, 1, 0]));
  const up = cross(right, forward);
  const k = Math.hypot(...sub(cam.position, cam.target)) * 0.002;
  const move = add(scale(right, -dx * k), scale(up, dy * k));
  cam.position = add(cam.position, move);
  cam.target = add(cam.target, move);
}

function zoom(steps) {
  const cam = camera();
  cam.position = add(cam.target, scale(sub(cam.position, cam.target), Math.exp(steps * 0.1)));
}

function setUpMouse() {
  const canvas = $('image');
  let last = null;
  canvas.addEventListener('contextmenu', (e) => e.preventDefault());
  canvas.addEventListener('pointerdown', (e) => {
    last = { x: e.clientX, y: e.clientY, pan: e.shiftKey || e.button === 2 };
    canvas.setPointerCapture(e.pointerId);
  });
  canvas.addEventListener('pointerup', () => { last = null; });
  canvas.addEventListener('pointermove', (e) => {
    if (!last || !page.scene) return;
    const dx = e.clientX - last.x, dy = e.clientY - last.y;
    last.x = e.clientX;
    last.y = e.clientY;
    (last.pan ? pan : orbit)(dx, dy);
    changed();
  });
  canvas.addEventListener('wheel', (e) => {
    e.preventDefault();
    if (!page.scene) return;
    zoom(Math.sign(e.deltaY));
    changed();
  }, { passive: false });
}

// ---- scenes: the lecture's (scenes/), and the user's, dropped or chosen
const MODEL_EXTENSIONS = ['.obj', '.gltf', '.glb', '.ply', '.stl'];
const isModel = (name) => MODEL_EXTENSIONS.some((e) => name.toLowerCase().endsWith(e));

async function loadSceneFile(file) {
  loadSceneText(await file.text(), file.name);
}

// A model (with the files beside it: an OBJ's MTL and textures, a glTF's
// buffers and images) goes into the module's file system under models/,
// in a scene of its own: no camera (the library frames it) and no light
// (the spec's default light), its own materials.
async function loadModelFiles(files) {
  for (const file of files) {
    const bytes = await file.arrayBuffer();
    worker.postMessage({ type: 'file', path: 'models/' + file.name, bytes }, [bytes]);
  }
  const model = files.find((f) => isModel(f.name));
  const scene = { format: 'illum/1', image: { background: [0.02, 0.02, 0.035] }, objects: [{ mesh: 'models/' + model.name }] };
  loadSceneText(JSON.stringify(scene), model.name);
}

function loadDropped(files) {
  if (files.some((f) => isModel(f.name))) loadModelFiles(files);
  else if (files.length) loadSceneFile(files[0]);
}

function setUpDropZone() {
  const zone = $('drop-zone');
  zone.addEventListener('dragover', (e) => { e.preventDefault(); zone.classList.add('over'); });
  zone.addEventListener('dragleave', () => zone.classList.remove('over'));
  zone.addEventListener('drop', (e) => {
    e.preventDefault();
    zone.classList.remove('over');
    loadDropped([...e.dataTransfer.files]);
  });
  $('file-input').addEventListener('change', (e) => loadDropped([...e.target.files]));
}

async function setUpSceneList() {
  const select = $('scene-select');
  try {
    for (const name of await (await fetch('scenes/index.json')).json()) select.add(new Option(name, name));
  } catch (_) { /* the demo alone */ }
  select.addEventListener('change', async () => {
    const text = select.value ? await (await fetch('scenes/' + select.value)).text() : page.demoText;
    loadSceneText(text, select.value || 'demo.json');
  });
}

function setUpPlates() {
  const select = $('plate-select');
  for (const name of Object.keys(PLATE_PRESETS)) select.add(new Option(name, name));
  select.addEventListener('change', async () => {
    const name = select.value;
    if (!name) return;
    // The worker takes messages in order: the files are there before the scene.
    for (const { path, bytes } of PLATE_FILES[name] ? await PLATE_FILES[name]() : [])
      worker.postMessage({ type: 'file', path, bytes }, [bytes]);
    loadSceneText(JSON.stringify(PLATE_PRESETS[name]()), `plate ${name}`);
  });
}

function setUpImageSettings() {
  if (params.get('size')) {
    $('size-select').add(new Option(params.get('size')));
    $('size-select').value = params.get('size');
  }
  if (params.get('samples')) $('samples-select').value = params.get('samples');
  for (const id of ['size-select', 'samples-select'])
    $(id).addEventListener('change', () => {
      if (!page.scene) return;
      applyImageSettings();
      requestRender();
    });
}

// The texture and bump toggles' image, put into the module's file system.
async function sendTexture() {
  const bytes = await (await fetch('textures/bricks.png')).arrayBuffer();
  worker.postMessage({ type: 'file', path: 'textures/bricks.png', bytes }, [bytes]);
}

// Offline once loaded (web/offline_worker.js); page.offline says when its
// cache is filled. Service workers need a secure context (127.0.0.1 is one).
if ('serviceWorker' in navigator) {
  navigator.serviceWorker.register('offline_worker.js')
    .then(() => navigator.serviceWorker.ready)
    .then(() => { page.offline = true; }, () => {});
}
setUpMouse();
setUpDropZone();
setUpSceneList();
setUpPlates();
setUpImageSettings();
sendTexture();
