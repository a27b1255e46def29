// A stability map's grid, and the order and chunks in which it is computed (views/sweep.js),
// apart from the page so that the benchmark page (bench.js) computes the same chunks.

/** Evenly spaced values from a to b, n of them (n ≥ 2), endpoints exact. */
export function linspace(a, b, n) {
  return Array.from({ length: n }, (_, i) => (i === n - 1 ? b : a + ((b - a) * i) / (n - 1)));
}

/** Points a map task computes while the map's first picture is made: short, so that the
 *  first picture comes soon. */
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

/**
 * The grid nodes `ks` (row-major indices into xs × ys) in chunks, one worker task each, in
 * that order: MAP_CHUNK points a chunk for as many points as the grid has nodes every 4th
 * of both axes (coarse to fine: the first pictures), then a chunk ends only where the next
 * node is on another grid row, so that each trim starts from its neighbour on the row and
 * fewer chunks start cold. {chunks: [{part, values (x then y a point), start (its first
 * position in ks)}], chunkAt: the chunk of each position in ks}.
 */
export function mapChunks(xs, ys, ks) {
  const nx = xs.length;
  const first = Math.ceil(nx / 4) * Math.ceil(ys.length / 4);
  const chunks = [];
  const chunkAt = new Int32Array(ks.length);
  let start = 0;
  for (let t = 0; t <= ks.length; t++) {
    const size = t - start;
    const end = t === ks.length || (t <= first ? size === MAP_CHUNK : Math.floor(ks[t] / nx) !== Math.floor(ks[t - 1] / nx));
    if (!end || size === 0) continue;
    const part = ks.slice(start, t);
    chunkAt.fill(chunks.length, start, t);
    chunks.push({ part, start, values: part.flatMap((k) => [xs[k % nx], ys[Math.floor(k / nx)]]) });
    start = t;
  }
  return { chunks, chunkAt };
}
