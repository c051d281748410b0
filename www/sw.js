// GPS Noise Lab's service worker: after one visit the page works with no network.
//
// It caches every file of the built site (index.html, the modules, uPlot, the wasm package) in one
// cache per build and answers the site's own GET requests from it; anything else (other origins,
// other methods) it leaves alone. scripts/sw-manifest.mjs writes site/sw.js from this file with
// BUILD filled in: the site's files and a version hashed from their contents, so that a changed
// build is a changed worker. The browser fetches sw.js on every visit; a changed one installs the
// new build's cache beside the old, takes over at once and deletes the old caches, and the visit
// after that runs the new build (the page says so; see app.js).
const BUILD = { version: 'unbuilt', files: [] }; // written by scripts/sw-manifest.mjs
const PREFIX = 'gpsnoise-';
const CACHE = `${PREFIX}${BUILD.version}`;

self.addEventListener('install', (event) => {
  event.waitUntil((async () => {
    const cache = await caches.open(CACHE);
    // `reload`: the files from the server, not from the HTTP cache (which may hold the last build).
    await cache.addAll(BUILD.files.map((f) => new Request(f, { cache: 'reload' })));
    await self.skipWaiting();
  })());
});

self.addEventListener('activate', (event) => {
  event.waitUntil((async () => {
    for (const key of await caches.keys()) {
      if (key.startsWith(PREFIX) && key !== CACHE) await caches.delete(key);
    }
    await self.clients.claim();
  })());
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  const url = new URL(request.url);
  if (request.method !== 'GET' || url.origin !== self.location.origin) return;
  event.respondWith((async () => {
    url.search = '';
    url.hash = '';
    if (url.pathname.endsWith('/')) url.pathname += 'index.html';
    const cached = await (await caches.open(CACHE)).match(url.href);
    return cached ?? fetch(request);
  })());
});
