// The page offline: every file of the page that was fetched once is kept, and when the network
// fails the kept copy is served. Only this site's own files are ever requested.
const CACHE = 'carausius-v1';

self.addEventListener('install', () => self.skipWaiting());
self.addEventListener('activate', (e) => e.waitUntil(self.clients.claim()));

self.addEventListener('fetch', (e) => {
  const url = new URL(e.request.url);
  if (e.request.method !== 'GET' || url.origin !== self.location.origin) return;
  e.respondWith((async () => {
    const cache = await caches.open(CACHE);
    try {
      const response = await fetch(e.request);
      if (response.ok) cache.put(e.request, response.clone());
      return response;
    } catch (err) {
      const kept = await cache.match(e.request, { ignoreSearch: e.request.mode === 'navigate' });
      if (kept) return kept;
      throw err;
    }
  })());
});

// The page names the files it loaded before this worker took over; those not kept yet are kept
// (a file fetched through this worker is kept already and not fetched again).
self.addEventListener('message', (e) => {
  const urls = (e.data?.keep ?? []).filter((u) => new URL(u).origin === self.location.origin);
  e.waitUntil(caches.open(CACHE).then(async (c) => {
    for (const u of urls) if (!(await c.match(u))) await c.add(u).catch(() => {});
  }));
});
