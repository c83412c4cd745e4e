// The page in a real browser (issue 21): Debian's headless Chromium driven
// by playwright-core (no browser download), against build/web served by
// scripts/web_server.py. Run by scripts/web_test.sh:
//   node web_test.mjs [--screenshot FILE]
// Environment: ILLUM_ROOT (the checkout), ILLUM_BIN (the native illum,
// build/release/illum), CHROMIUM (/usr/bin/chromium).
import { chromium } from 'playwright-core';
import { spawn, execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { readPng } from './png.mjs';

const root = process.env.ILLUM_ROOT || path.resolve(import.meta.dirname, '../..');
const illumBin = process.env.ILLUM_BIN || path.join(root, 'build/release/illum');
const screenshot = process.argv.includes('--screenshot') ? process.argv[process.argv.indexOf('--screenshot') + 1] : null;
const scratch = fs.mkdtempSync(path.join(os.tmpdir(), 'illum-web-test-'));
let failures = 0;

function check(ok, what) {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures += 1;
}

function startServer(...options) {
  const server = spawn('python3', [path.join(root, 'scripts/web_server.py'), path.join(root, 'build/web'), '0', ...options],
                       { stdio: ['ignore', 'pipe', 'inherit'] });
  return new Promise((resolve, reject) => {
    server.stdout.on('data', (data) => {
      const port = /127\.0\.0\.1:(\d+)/.exec(String(data));
      if (port) resolve({ server, url: `http://127.0.0.1:${port[1]}/` });
    });
    server.on('exit', (code) => reject(new Error(`the server exited (${code})`)));
  });
}

async function launch() {
  return chromium.launchPersistentContext(path.join(scratch, 'profile'), {
    executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 900 },
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
           '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

// Waits until the page has answered past request `after` (a frame or an
// error) and nothing is in flight; returns the page's state.
async function settled(page, after) {
  await page.waitForFunction((n) => {
    const p = window.illumPage;
    const answered = Math.max(p.lastFrame ? p.lastFrame.id : 0, p.lastError ? p.lastError.id : 0);
    return p.ready && !p.inFlight && !p.queued && answered > n;
  }, after, { timeout: 120000 });
  return page.evaluate(() => ({ lastFrame: window.illumPage.lastFrame, lastError: window.illumPage.lastError,
                                frames: window.illumPage.frames, nextId: window.illumPage.nextId,
                                json: window.illumPage.lastRequest && window.illumPage.lastRequest.json }));
}

function canvasRgb(page) {
  return page.evaluate(() => {
    const c = document.getElementById('image');
    const rgba = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const rgb = [];
    for (let i = 0; i < rgba.length; i += 4) rgb.push(rgba[i], rgba[i + 1], rgba[i + 2]);
    return { width: c.width, height: c.height, rgb };
  });
}

function nativeRender(json, name) {
  const scene = path.join(scratch, `${name}.json`), out = path.join(scratch, `${name}.png`);
  fs.writeFileSync(scene, json);
  execFileSync(illumBin, ['render', scene, '-o', out]);
  return readPng(fs.readFileSync(out));
}

function differences(a, b) {
  let largest = 0, count = 0;
  for (let i = 0; i < a.length; ++i) {
    const d = Math.abs(a[i] - b[i]);
    if (d) count += 1;
    largest = Math.max(largest, d);
  }
  return { largest, count };
}

async function dropFile(page, name, text) {
  await page.evaluate(([fileName, content]) => {
    const transfer = new DataTransfer();
    transfer.items.add(new File([content], fileName, { type: 'application/json' }));
    document.getElementById('drop-zone').dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true }));
  }, [name, text]);
}

async function setSlider(page, id, value) {
  await page.evaluate(([sliderId, v]) => {
    const slider = document.getElementById(sliderId);
    slider.value = String(v);
    slider.dispatchEvent(new Event('input'));
  }, [id, value]);
}

// The demo on load, against the native `illum render` of the same scene.
async function testMatchesNative(page, url) {
  await page.goto(`${url}index.html?size=320x180&samples=4`);
  const state = await settled(page, 0);
  check(state.lastFrame && !state.lastError, `the demo's first frame (${JSON.stringify(state.lastFrame)})`);
  const shown = await canvasRgb(page), native = nativeRender(state.json, 'demo');
  check(shown.width === native.width && shown.height === native.height, `the canvas is ${shown.width}x${shown.height}`);
  const d = differences(shown.rgb, native.rgb);
  console.log(`     canvas vs native illum render: ${d.count} of ${shown.rgb.length} channels differ, by at most ${d.largest}/255`);
  // The same bytes are what we see (0 channels differ at 320x180, 4
  // samples). 1/255 is allowed: wasm and x86-64 share IEEE float arithmetic
  // (no FMA contraction on either), but not the C library (musl's
  // expf/powf/sinf in wasm, glibc's natively), whose last-bit differences
  // can move a value across a quantization step.
  check(d.largest <= 1, 'the canvas is the native image within 1/255');
  return { state, shown };
}

// A server without COOP/COEP: no SharedArrayBuffer, so the module without
// threads, which must show the same bytes as the threaded one.
async function testWithoutIsolation(page, threadedImage) {
  const { server, url } = await startServer('--no-isolation');
  try {
    await page.goto(`${url}index.html?size=320x180&samples=4`);
    await settled(page, 0);
    const info = await page.evaluate(() => ({ threads: window.illumPage.threads, isolated: self.crossOriginIsolated }));
    const d = differences((await canvasRgb(page)).rgb, threadedImage.rgb);
    check(info.threads === 1 && !info.isolated && d.largest === 0,
          `not isolated: 1 thread, the threaded module's bytes (${d.count} channels differ)`);
  } finally {
    server.kill();
  }
}

// Many changes while a frame renders: only the newest is rendered next.
async function testDropsStaleFrames(page, before) {
  await page.evaluate(() => {
    const slider = document.getElementById('light-intensity');
    for (let i = 1; i <= 10; ++i) {
      slider.value = String(0.1 * i);
      slider.dispatchEvent(new Event('input'));
    }
  });
  const after = await settled(page, before.nextId);
  check(after.frames === before.frames + 2 && after.lastFrame.id === after.nextId,
        `10 changes at once render 2 frames, the first and the newest (${after.frames - before.frames})`);
  check(JSON.parse(after.json).lights[0].intensity === 1, 'the newest frame has the last intensity, 1');
  return after;
}

// The shadow map from the light, and the texture toggle: each changes what
// is shown, and the library accepts the scene.
async function testShadowMapAndTexture(page, before) {
  await page.evaluate(() => document.getElementById('shadow-view').click());
  const shadowed = await settled(page, before.nextId);
  const greys = await page.evaluate(() => {
    const c = document.getElementById('shadow-canvas');
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    const seen = new Set();
    for (let i = 0; i < d.length; i += 4) seen.add(d[i]);
    return { hidden: c.hidden, width: c.width, height: c.height, levels: seen.size };
  });
  check(!shadowed.lastError && !greys.hidden && greys.width === 256 && greys.levels > 16,
        `light 0's shadow map is shown (${greys.width}x${greys.height}, ${greys.levels} grey levels)`);
  const plain = await canvasRgb(page);
  await page.evaluate(() => document.getElementById('material-texture').click());
  const textured = await settled(page, shadowed.nextId);
  const d = differences(plain.rgb, (await canvasRgb(page)).rgb);
  check(!textured.lastError && JSON.parse(textured.json).materials.ground.texture === 'textures/bricks.png' &&
        d.count > plain.rgb.length / 10, `the bricks texture on the ground changes ${d.count} channels`);
  return textured;
}

// Dragging on the canvas orbits the camera about its target.
async function testOrbit(page, before) {
  const box = await page.locator('#image').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.down();
  await page.mouse.move(box.x + box.width / 2 + 60, box.y + box.height / 2 + 10, { steps: 3 });
  await page.mouse.up();
  const after = await settled(page, before.nextId);
  const camBefore = JSON.parse(before.json).camera, camAfter = JSON.parse(after.json).camera;
  const radius = (c) => Math.hypot(...c.position.map((v, i) => v - c.target[i]));
  check(String(camAfter.position) !== String(camBefore.position) &&
        Math.abs(radius(camAfter) - radius(camBefore)) < 1e-9 && !after.lastError,
        `a drag orbits the camera at the same distance (${camBefore.position} -> ${camAfter.position.map((v) => v.toFixed(2))})`);
  // The wheel zooms: one notch out is e^0.1 times the distance.
  await page.mouse.wheel(0, 100);
  const zoomed = await settled(page, after.nextId);
  const camZoomed = JSON.parse(zoomed.json).camera;
  check(Math.abs(radius(camZoomed) / radius(camAfter) - Math.exp(0.1)) < 1e-6,
        `a wheel notch zooms out by e^0.1 (${(radius(camZoomed) / radius(camAfter)).toFixed(6)})`);
  // Shift-drag pans: the target moves, the camera's offset from it stays.
  await page.keyboard.down('Shift');
  await page.mouse.move(box.x + 100, box.y + 100);
  await page.mouse.down();
  await page.mouse.move(box.x + 140, box.y + 80, { steps: 2 });
  await page.mouse.up();
  await page.keyboard.up('Shift');
  const panned = await settled(page, zoomed.nextId);
  const camPanned = JSON.parse(panned.json).camera;
  const offset = (c) => c.position.map((v, i) => v - c.target[i]);
  const offsetChange = Math.hypot(...offset(camPanned).map((v, i) => v - offset(camZoomed)[i]));
  check(String(camPanned.target) !== String(camZoomed.target) && offsetChange < 1e-9,
        `a shift-drag pans: the target moves (${camPanned.target.map((v) => v.toFixed(2))}), the view direction stays`);
  return panned;
}

const LAMBERT_SCENE = JSON.stringify({
  format: 'illum/1',
  image: { encoding: 'linear', background: [0, 0, 0] },
  camera: { position: [0, 0, 5], target: [0, 0, 0], fov_y: 45 },
  ambient: [0, 0, 0],
  lights: [{ type: 'directional', direction: [0, 0, -1], intensity: 0.5 }],
  materials: { white: { model: 'lambert', kd: [0.6, 0.5, 0.4] } },
  objects: [{ primitive: 'sphere', radius: 1.5, segments: 64, rings: 32, material: 'white' }],
});

// A dropped scene; then the intensity slider doubled on a Lambert surface
// doubles the linear colour: I = I_light k_d max(n.s, 0), linear encoding,
// no ambient. Bytes b = round(255 x) and round(255 * 2x) differ from 2b by
// at most 1.
async function testLambertDoubling(page, before) {
  await dropFile(page, 'lambert.json', LAMBERT_SCENE);
  const half = await settled(page, before.nextId);
  check(!half.lastError && JSON.parse(half.json).lights[0].intensity === 0.5, 'the dropped lambert.json renders');
  const a = await canvasRgb(page);
  await setSlider(page, 'light-intensity', 1);
  const full = await settled(page, half.nextId);
  const b = await canvasRgb(page);
  let lit = 0, worst = 0;
  for (let i = 0; i < a.rgb.length; ++i) {
    if (a.rgb[i] > 0) lit += 1;
    worst = Math.max(worst, Math.abs(b.rgb[i] - 2 * a.rgb[i]));
  }
  const centre = 3 * (Math.floor(a.height / 2) * a.width + Math.floor(a.width / 2));
  check(JSON.parse(full.json).lights[0].intensity === 1, 'the slider set the intensity to 1');
  check(lit > a.rgb.length / 10 && worst <= 1,
        `intensity 0.5 -> 1 doubles every channel within 1/255 (${lit} lit channels, worst ${worst})`);
  check(Math.abs(a.rgb[centre] - 255 * 0.5 * 0.6) <= 1.5 && Math.abs(b.rgb[centre] - 255 * 0.6) <= 1.5,
        `the centre's red is 255 * I * k_d: ${a.rgb[centre]} ~ 76.5, ${b.rgb[centre]} ~ 153`);
  return full;
}

const PHONG_SCENE = JSON.stringify({
  format: 'illum/1',
  image: { encoding: 'linear', background: [0, 0, 0] },
  camera: { position: [0, 0, 5], target: [0, 0, 0], fov_y: 45 },
  ambient: [0.1, 0.1, 0.1],
  lights: [{ type: 'point', position: [2, 2, 4], intensity: 0.6 }],
  materials: { glossy: { model: 'phong', kd: [0.5, 0.4, 0.3], ks: [0.3, 0.3, 0.3], shininess: 20 } },
  objects: [{ primitive: 'sphere', radius: 1.5, segments: 64, rings: 32, material: 'glossy' }],
});

// The terms alone add up to the image: ambient + diffuse + specular is the
// final linear image (no fog, nothing clamped: at most 0.53) within the
// three roundings, 2/255.
async function testTermsAddUp(page, before) {
  await dropFile(page, 'phong.json', PHONG_SCENE);
  let state = await settled(page, before.nextId);
  const images = { final: await canvasRgb(page) };
  for (const term of ['ambient', 'diffuse', 'specular']) {
    await page.evaluate((t) => {
      const select = document.getElementById('term-select');
      select.value = t;
      select.dispatchEvent(new Event('change'));
    }, term);
    state = await settled(page, state.nextId);
    images[term] = await canvasRgb(page);
  }
  let worst = 0;
  const nonzero = { ambient: 0, diffuse: 0, specular: 0 };
  for (let i = 0; i < images.final.rgb.length; ++i) {
    const sum = images.ambient.rgb[i] + images.diffuse.rgb[i] + images.specular.rgb[i];
    worst = Math.max(worst, Math.abs(images.final.rgb[i] - sum));
    for (const t of Object.keys(nonzero)) if (images[t].rgb[i] > 0) nonzero[t] += 1;
  }
  check(!state.lastError && worst <= 2 && nonzero.ambient > 1000 && nonzero.diffuse > 1000 && nonzero.specular > 100,
        `ambient + diffuse + specular = the image within ${worst}/255 (non-zero channels ${JSON.stringify(nonzero)})`);
  await page.evaluate(() => {
    const select = document.getElementById('term-select');
    select.value = 'final';
    select.dispatchEvent(new Event('change'));
  });
  return settled(page, state.nextId);
}

// A scene the library refuses: its message, with the JSON path, in the page.
async function testInvalidScene(page, before) {
  const bad = JSON.stringify({ format: 'illum/1', materials: { m: { model: 'lambert' } },
    objects: [{ primitive: 'sphere', material: 'm' }, { primitive: 'cube', material: 'nowhere' }] });
  await dropFile(page, 'bad.json', bad);
  const state = await settled(page, before.nextId);
  const shown = await page.evaluate(() => !document.getElementById('error').hidden &&
                                          document.getElementById('error').textContent);
  const expected = 'bad.json: objects[1].material: no material named "nowhere"';
  check(state.lastError && state.lastError.message === expected && shown === expected,
        `the invalid scene's error is shown with its JSON path: ${shown}`);
}

const QUAD_OBJ = 'mtllib quad.mtl\nv -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0.5\nusemtl red\nf 1 2 3\nf 1 3 4\n';
const QUAD_MTL = 'newmtl red\nKd 0.9 0.1 0.1\nKa 0.9 0.1 0.1\n';

// A dropped OBJ with its MTL: rendered in a scene of its own, framed by the
// library, the native image of the same scene with the same files.
async function testDropModel(page, before) {
  await page.evaluate(([obj, mtl]) => {
    const transfer = new DataTransfer();
    transfer.items.add(new File([obj], 'quad.obj'));
    transfer.items.add(new File([mtl], 'quad.mtl'));
    document.getElementById('drop-zone').dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true }));
  }, [QUAD_OBJ, QUAD_MTL]);
  const state = await settled(page, before.nextId);
  fs.mkdirSync(path.join(scratch, 'models'), { recursive: true });
  fs.writeFileSync(path.join(scratch, 'models/quad.obj'), QUAD_OBJ);
  fs.writeFileSync(path.join(scratch, 'models/quad.mtl'), QUAD_MTL);
  const shown = await canvasRgb(page), native = nativeRender(state.json, 'quad');
  let red = 0;
  for (let i = 0; i < shown.rgb.length; i += 3) if (shown.rgb[i] > shown.rgb[i + 1] + 60) red += 1;
  const d = differences(shown.rgb, native.rgb);
  const adopted = await page.evaluate(() => !!window.illumPage.scene.camera);
  check(!state.lastError && red > shown.rgb.length / 30 && d.largest <= 1 && adopted,
        `the dropped quad.obj + quad.mtl is red (${red} pixels), the native image (${d.count} channels differ), its framed camera adopted`);
  return state;
}

// Every scene of the page's list (the conformance scenes) renders, none
// refused by the module.
async function testSceneList(page, url) {
  await page.goto(`${url}index.html?size=160x90&samples=1`);
  let state = await settled(page, 0);
  const names = await page.evaluate(() => [...document.getElementById('scene-select').options].map((o) => o.value).filter(Boolean));
  const refused = [];
  for (const name of names) {
    await page.selectOption('#scene-select', name);
    state = await settled(page, state.nextId);
    if (state.lastError && state.lastError.id === state.nextId) refused.push(`${name}: ${state.lastError.message}`);
  }
  check(names.length >= 10 && refused.length === 0,
        `the ${names.length} listed scenes render (${refused.join('; ') || 'none refused'})`);
  const plates = await page.evaluate(() => [...document.getElementById('plate-select').options].map((o) => o.value).filter(Boolean));
  const platesRefused = [];
  for (const name of plates) {
    await page.selectOption('#plate-select', name);
    state = await settled(page, state.nextId);
    if (state.lastError && state.lastError.id === state.nextId) platesRefused.push(`${name}: ${state.lastError.message}`);
  }
  check(plates.length === 15 && platesRefused.length === 0,
        `the ${plates.length} plate presets render (${platesRefused.join('; ') || 'none refused'})`);
  await testCorrugatedPreset(page, state);
}

// Plate 11's preset, its mesh made in the page: Gouraud shading of the
// averaged normals (all straight up) sees a flat strip, nearly one colour;
// flat shading shows its ridges, two colours far apart.
async function testCorrugatedPreset(page, before) {
  await page.selectOption('#plate-select', '11 parallel normals: Gouraud sees a flat strip');
  let state = await settled(page, before.nextId);
  const spread = async () => {  // of red, over the middle ninth: all strip
    const { width, height, rgb } = await canvasRgb(page);
    let lo = 255, hi = 0;
    for (let y = Math.floor(height / 3); y < (2 * height) / 3; ++y)
      for (let x = Math.floor(width / 3); x < (2 * width) / 3; ++x) {
        lo = Math.min(lo, rgb[3 * (y * width + x)]);
        hi = Math.max(hi, rgb[3 * (y * width + x)]);
      }
    return hi - lo;
  };
  const gouraud = await spread();
  await page.selectOption('#shading', 'flat');
  state = await settled(page, state.nextId);
  const flat = await spread();
  check(!state.lastError && gouraud < 30 && flat > 60,
        `plate 11's strip: red spread ${gouraud} under Gouraud (flat-looking), ${flat} under flat shading (ridges)`);
  return state;
}

// Offline once loaded: the server stopped, a reload still renders (the
// service worker's cache), still cross-origin isolated. Stops `server`.
async function testOffline(page, url, server) {
  await page.goto(`${url}index.html?size=160x90&samples=1`);
  await settled(page, 0);
  await page.waitForFunction(() => window.illumPage.offline === true, null, { timeout: 60000 });
  server.kill();
  await new Promise((resolve) => server.once('exit', resolve));
  await page.reload();
  const state = await settled(page, 0);
  const info = await page.evaluate(() => ({ isolated: self.crossOriginIsolated, threads: window.illumPage.threads }));
  check(state.lastFrame && !state.lastError && state.lastFrame.width === 160,
        `with the server stopped, a reload renders from the cache (${info.threads} threads, isolated ${info.isolated})`);
}

// A dropped binary glTF with its embedded texture (assimp-testmodels'
// BoxTextured.glb, installed by scripts/setup.sh): the native image of the
// same scene and file.
async function testDropGlb(page, before) {
  const glb = '/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb';
  const bytes = fs.readFileSync(glb).toString('base64');
  await page.evaluate((b64) => {
    const raw = Uint8Array.from(atob(b64), (c) => c.charCodeAt(0));
    const transfer = new DataTransfer();
    transfer.items.add(new File([raw], 'BoxTextured.glb'));
    document.getElementById('drop-zone').dispatchEvent(new DragEvent('drop', { dataTransfer: transfer, bubbles: true }));
  }, bytes);
  const state = await settled(page, before.nextId);
  fs.mkdirSync(path.join(scratch, 'models'), { recursive: true });
  fs.copyFileSync(glb, path.join(scratch, 'models/BoxTextured.glb'));
  const shown = await canvasRgb(page), native = nativeRender(state.json, 'box');
  const d = differences(shown.rgb, native.rgb);
  const background = differences(shown.rgb, new Uint8Array(shown.rgb.length).fill(shown.rgb[0]));
  check(!state.lastError && d.largest <= 1 && background.count > shown.rgb.length / 10,
        `the dropped BoxTextured.glb is the native image (${d.count} channels differ, by at most ${d.largest}/255)`);
  return state;
}

async function takeScreenshot(page, url) {
  await page.goto(`${url}index.html`);
  const first = await settled(page, 0);
  await page.evaluate(() => document.getElementById('shadow-view').click());
  await settled(page, first.nextId);
  await page.screenshot({ path: screenshot, fullPage: true });
  console.log(`     screenshot: ${screenshot}`);
}

// The demo's frame time at 640x480 with its own 4 samples: the median of
// 5 frames after one warm-up (docs/performance.md).
async function printTiming(page, url) {
  await page.goto(`${url}index.html?size=640x480&samples=4`);
  let state = await settled(page, 0);
  const times = [];
  for (let i = 0; i < 6; ++i) {
    await page.evaluate(() => window.illumPage.rerender());
    state = await settled(page, state.nextId);
    if (i > 0) times.push(state.lastFrame.renderMs);
  }
  times.sort((x, y) => x - y);
  const threads = await page.evaluate(() => window.illumPage.threads);
  console.log(`     demo 640x480, 4 samples, ${threads} threads: render median ${times[2].toFixed(1)} ms, ` +
              `min ${times[0].toFixed(1)} ms (parse + render + encode ${state.lastFrame.ms.toFixed(1)} ms)`);
}

async function main() {
  const { server, url } = await startServer();
  const browser = await launch();
  try {
    const page = browser.pages()[0] || (await browser.newPage());
    page.on('pageerror', (e) => check(false, `no error in the page: ${e.message}`));
    const { shown } = await testMatchesNative(page, url);
    await testWithoutIsolation(page, shown);
    await page.goto(`${url}index.html?size=320x180&samples=4`);
    const stale = await testDropsStaleFrames(page, await settled(page, 0));
    await testOrbit(page, await testShadowMapAndTexture(page, stale));
    const lambert = await testLambertDoubling(page, await settled(page, -1));
    const model = await testDropGlb(page, await testDropModel(page, lambert));
    await testInvalidScene(page, await testTermsAddUp(page, model));
    if (screenshot) await takeScreenshot(page, url);
    if (process.argv.includes('--timing')) await printTiming(page, url);
    await testSceneList(page, url);
    await testOffline(page, url, server);
  } finally {
    await browser.close();
    server.kill();
    fs.rmSync(scratch, { recursive: true, force: true });
  }
  console.log(failures ? `${failures} web test(s) failed` : 'all web tests passed');
  process.exit(failures ? 1 : 0);
}

main().catch((e) => {
  console.error(e);
  process.exit(1);
});
