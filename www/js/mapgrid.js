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

/** Most points of a chunk after the first pictures: a priority Compute waits for one
 *  running chunk at most (about 0.6 s at the tightest trim of a coupled rotor). */
export const ROW_CHUNK = 48;

/**
 * The grid nodes `ks` (row-major indices into xs × ys) in chunks, one worker task each, in
 * that order: at most MAP_CHUNK points a chunk for the first `first` positions (by default as many as
 * the grid has nodes every 4th of both axes: coarse to fine, the first pictures), then each
 * run of nodes on one grid row in nearly equal chunks of at most ROW_CHUNK, so that each
 * trim starts from its neighbour on the row. {chunks: [{part, values (x then y a point),
 * start (its first position in ks)}], chunkAt: the chunk of each position in ks}.
 */
export function mapChunks(xs, ys, ks, first = Math.ceil(xs.length / 4) * Math.ceil(ys.length / 4)) {
  const nx = xs.length;
  const chunks = [];
  const chunkAt = new Int32Array(ks.length);
  // Built with plain loops: a 201 × 201 map has 40 401 points to place in the click's task.
  const push = (start, end) => {
    const part = ks.slice(start, end);
    chunkAt.fill(chunks.length, start, end);
    const values = new Array(2 * part.length);
    for (let i = 0; i < part.length; i++) {
      values[2 * i] = xs[part[i] % nx];
      values[2 * i + 1] = ys[Math.floor(part[i] / nx)];
    }
    chunks.push({ part, start, values });
  };
  // Positions start to end in nearly equal chunks of at most `most`.
  const split = (start, end, most) => {
    const parts = Math.ceil((end - start) / most);
    for (let p = 0; p < parts; p++) push(start + Math.floor(((end - start) * p) / parts), start + Math.floor(((end - start) * (p + 1)) / parts));
  };
  const head = Math.min(first, ks.length);
  split(0, head, MAP_CHUNK);
  for (let t = head; t < ks.length;) {
    const row = Math.floor(ks[t] / nx);
    let end = t;
    while (end < ks.length && Math.floor(ks[end] / nx) === row) end++;
    split(t, end, ROW_CHUNK);
    t = end;
  }
  return { chunks, chunkAt };
}
