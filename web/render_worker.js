// The renderer's thread: the WebAssembly module (illum.js, illum.wasm) runs
// here so that a frame never blocks the page. With WebAssembly threads the
// module's own pthreads (illum.worker.js, pre-started) share the tiles.
//
// Messages in: {type: 'render', id, json, file, term, shadowLight} (term: ''
// for the image, or an AOV's name for that term alone; shadowLight
// >= 0: that light's shadow map comes back too, as frame.shadow); {type: 'file', path,
// bytes} puts a file into the module's file system (textures, models).
// Messages out: {type: 'ready', threads, demo}; {type: 'frame', id, width,
// height, pixels, ms, renderMs, camera}; {type: 'error', id, message}.
// The page sends a request only when the last one is answered and keeps
// only its newest one meanwhile, so no stale frame is ever rendered.
// WebAssembly threads need a SharedArrayBuffer, which only a cross-origin
// isolated page has (scripts/web_server.py sends COOP/COEP); otherwise the
// module without threads, which renders the same bytes.
const threaded = self.crossOriginIsolated === true;
const script = threaded ? 'illum.js' : 'illum_single.js';
importScripts(script);

let illum = null;
const early = [];  // messages that came before the module was ready

// The module's memory as it is now. With threads, memory grown by another
// thread (a frame's buffers) is seen here only after the glue's next heap
// access checks for it (Emscripten's GROWABLE_HEAP_U8), which UTF8ToString
// makes.
function heap() {
  illum.UTF8ToString(illum._illum_web_error());
  return illum.HEAPU8;
}

// A copy out of the module's (shared, growable) memory: ImageData takes no
// SharedArrayBuffer, and the copy can be transferred.
function copyOut(start, bytes) {
  return new Uint8ClampedArray(heap().subarray(start, start + bytes));
}

function renderScene(request) {
  const ok = illum.ccall('illum_web_render', 'number', ['string', 'string', 'string'],
                         [request.json, request.file || 'scene.json', request.term || '']);
  if (!ok) {
    postMessage({ type: 'error', id: request.id,
                  message: illum.UTF8ToString(illum._illum_web_error()) });
    return;
  }
  const width = illum._illum_web_width(), height = illum._illum_web_height();
  const pixels = copyOut(illum._illum_web_pixels(), width * height * 4);
  const frame = { type: 'frame', id: request.id, width, height, pixels,
                  ms: illum._illum_web_frame_ms(), renderMs: illum._illum_web_render_ms(),
                  camera: JSON.parse(illum.UTF8ToString(illum._illum_web_camera())) };
  const transfer = [pixels.buffer];
  if (request.shadowLight >= 0 && illum._illum_web_shadow_map(request.shadowLight) > 0) {
    const w = illum._illum_web_shadow_width(), h = illum._illum_web_shadow_height();
    frame.shadow = { width: w, height: h, pixels: copyOut(illum._illum_web_shadow_pixels(), w * h * 4) };
    transfer.push(frame.shadow.pixels.buffer);
  }
  postMessage(frame, transfer);
}

function putFile(message) {
  const folder = message.path.substring(0, message.path.lastIndexOf('/'));
  if (folder) illum.FS.mkdirTree(folder);
  illum.FS.writeFile(message.path, new Uint8Array(message.bytes));
}

function handle(message) {
  if (message.type === 'render') renderScene(message);
  else if (message.type === 'file') putFile(message);
}

onmessage = (event) => (illum ? handle(event.data) : early.push(event.data));

// The module's pthread workers load illum.js by this URL: in a worker,
// Emscripten cannot find its own script's address (document.currentScript).
createIllum({ mainScriptUrlOrBlob: new URL(script, self.location.href).href }).then((module) => {
  illum = module;
  // At most the pool's pre-started workers (web/CMakeLists.txt) and this one.
  const threads = illum._illum_web_init(threaded ? Math.min(navigator.hardwareConcurrency || 1, 8) : 1);
  postMessage({ type: 'ready', threads, demo: illum.UTF8ToString(illum._illum_web_demo_scene()) });
  early.splice(0).forEach(handle);
}, (failure) => postMessage({ type: 'error', id: -1, message: 'the module failed to load: ' + failure }));
