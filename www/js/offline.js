// Offline use: registers the service worker (sw.js), which keeps every file of the page so
// that a reload or a shared link opens with no network. Registered once the page is ready,
// after its own loading. A browser without
// service workers, or a page opened from a file, simply needs the network.
export function keepOffline() {
  if (!('serviceWorker' in navigator) || !window.isSecureContext) return;
  // updateViaCache 'none': a new release's list is fetched from the server, never from the HTTP cache.
  navigator.serviceWorker.register('sw.js', { updateViaCache: 'none' }).catch(() => {
    // Not kept for offline (a server without pkg/offline.js, say): the page works as before.
  });
}
