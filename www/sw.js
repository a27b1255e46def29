// Service worker: keeps the page, its workers, the WebAssembly module and the vendored
// libraries for use offline, so that a reload or a shared link opens with no network.
// The list of files and its version come from build.sh (pkg/offline.js, the digest of every
// file's contents): a release that changes any file has a new version, whose cache replaces
// the old one the next time the page is opened online.
importScripts('pkg/offline.js');

const PREFIX = 'floquet-lab-';
const CACHE = `${PREFIX}${self.OFFLINE.version}`;

self.addEventListener('install', (event) => {
  // cache: 'reload' so that the copy is the server's, not an older one the HTTP cache holds.
  const requests = ['./', ...self.OFFLINE.files].map((f) => new Request(f, { cache: 'reload' }));
  event.waitUntil(caches.open(CACHE).then((c) => c.addAll(requests)).then(() => self.skipWaiting()));
});

self.addEventListener('activate', (event) => {
  event.waitUntil(caches.keys().then((keys) => Promise.all(keys.filter((k) => k.startsWith(PREFIX) && k !== CACHE).map((k) => caches.delete(k)))));
});

// Network first, so that a page served anew is what runs; the copy when the network fails.
// What the network gives is kept too: the copy is then the last one that ran online.
async function fromNetwork(request) {
  const response = await fetch(request);
  if (response.ok && response.status === 200 && response.type === 'basic') {
    const copy = response.clone();
    caches.open(CACHE).then((c) => c.put(request, copy)).catch(() => {});
  }
  return response;
}

async function fromCache(request) {
  const cache = await caches.open(CACHE);
  // A link's state is in its fragment, which never reaches here: any navigation is the page.
  const hit = await cache.match(request, { ignoreSearch: true }) ?? (request.mode === 'navigate' ? await cache.match('./') : undefined);
  return hit ?? Response.error();
}

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || new URL(request.url).origin !== self.location.origin) return;
  event.respondWith(fromNetwork(request).catch(() => fromCache(request)));
});
