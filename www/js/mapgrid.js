// A stability map's grid, and the order and chunks in which it is computed (views/sweep.js),
// apart from the page so that the benchmark page (bench.js) computes the same chunks.

/** Evenly spaced values from a to b, n of them (n ≥ 2), endpoints exact. */
export function linspace(a, b, n) {
  return Array.from({ length: n }, (_, i) => (i === n - 1 ? b : a + ((b - a) * i) / (n - 1)));
}

/** Points a map task computes: short enough to cancel at once and to give a first picture soon. */
export const MAP_CHUNK = 24;

/** Grid indices (row-major) coarse to fine: every 16th node of both axes, then every 8th, … */
export function coarseToFine(nx, ny) {
  const order = [];
  const seen = new Uint8Array(nx * ny);
  for (let st = 16; st >= 1; st /= 2) {
    for (let j = 0; j < ny; j += st) for (let i = 0; i < nx; i += st) if (!seen[j * nx + i]) { seen[j * nx + i] = 1; order.push(j * nx + i); }
  }
  return order;
}

/** The grid nodes `ks` (row-major indices into xs × ys) in chunks of MAP_CHUNK: each
 *  chunk's points (kept) and its values, x then y a point. */
export function mapChunks(xs, ys, ks) {
  const out = [];
  for (let c = 0; c < ks.length; c += MAP_CHUNK) {
    const part = ks.slice(c, c + MAP_CHUNK);
    out.push({ part, values: part.flatMap((k) => [xs[k % xs.length], ys[Math.floor(k / xs.length)]]) });
  }
  return out;
}
