// The page's service worker: it works offline once loaded. Network first,
// so a rebuilt build/web is never hidden behind old copies while the server
// is up; the cache (filled when installed, refreshed on every fetch) only
// when the network fails. Cached responses keep their COOP/COEP headers,
// so an offline page is still cross-origin isolated.
'use strict';

const CACHE = 'illum-web';
const FILES = ['./', 'index.html', 'style.css', 'equation.js', 'presets.js', 'page.js', 'render_worker.js', 'illum.js',
               'illum.wasm', 'illum.worker.js', 'illum_single.js', 'illum_single.wasm',
               'textures/bricks.png', 'scenes/index.json'];

async function precache() {
  const cache = await caches.open(CACHE);
  // One by one: a build without threads has no illum.js.
  await Promise.all(FILES.map((f) => cache.add(f).catch(() => {})));
  try {
    const scenes = await (await fetch('scenes/index.json')).json();
    await Promise.all(scenes.map((s) => cache.add('scenes/' + s).catch(() => {})));
  } catch (_) { /* no scene list */ }
}

self.addEventListener('install', (event) => event.waitUntil(precache().then(() => self.skipWaiting())));
self.addEventListener('activate', (event) => event.waitUntil(self.clients.claim()));
self.addEventListener('fetch', (event) => {
  if (event.request.method !== 'GET') return;
  event.respondWith(fetch(event.request).then((response) => {
    if (response.ok) {
      const copy = response.clone();
      caches.open(CACHE).then((cache) => cache.put(event.request, copy));
    }
    return response;
  }).catch(() => caches.match(event.request, { ignoreSearch: true })));
});
