// Which curves of a time response are drawn: every blade's β and ζ, one blade's, or the
// multiblade (Coleman) coordinates of docs/model.md §8, blade k at ψ_k = ψ + 2πk/n
// (k = 0 … n − 1): q0 = (1/n) Σ q_k, q_jc = (2/n) Σ q_k cos jψ_k, q_js = (2/n) Σ q_k sin jψ_k,
// q_d = (1/n) Σ q_k (−1)^k for even n. The dynamic-inflow states, fixed-frame already, follow.

/** [{label, values}] of response `r` for `choice` = {rc, rb} (rb 0: every blade). */
export function responseCurves(r, { rc, rb }) {
  const bs = r.blade_states / r.blades;
  const len = r.revolutions.length;
  const column = (i) => Array.from({ length: len }, (_, k) => r.states[k * r.n + i]);
  const inflow = r.labels.map((label, i) => ({ label, i })).filter(({ i }) => i >= r.blade_states).map(({ label, i }) => ({ label, values: column(i) }));
  const dofs = bs === 4 ? [['β', 0], ['ζ', 1]] : [['β', 0]];
  if (rc === 'multiblade' && r.blades > 1) return [...dofs.flatMap(([q, off]) => multiblade(r, q, off, bs)), ...inflow];
  const blades = rb >= 1 && rb <= r.blades ? [rb - 1] : Array.from({ length: r.blades }, (_, b) => b);
  return [...blades.flatMap((b) => dofs.map(([, off]) => ({ label: r.labels[b * bs + off], values: column(b * bs + off) }))), ...(blades.length === r.blades ? inflow : [])];
}

/** The multiblade coordinates of one degree of freedom (offset `off` in each blade's block). */
function multiblade(r, q, off, bs) {
  const n = r.blades;
  const harmonics = Math.floor((n - 1) / 2);
  const names = [`${q}0`, ...Array.from({ length: harmonics }, (_, j) => [`${q}${j + 1}c`, `${q}${j + 1}s`]).flat(), ...(n % 2 === 0 ? [`${q}d`] : [])];
  const out = names.map((label) => ({ label, values: new Array(r.revolutions.length) }));
  r.revolutions.forEach((rev, k) => {
    const qs = Array.from({ length: n }, (_, b) => r.states[k * r.n + b * bs + off]);
    const psi = (b) => 2 * Math.PI * rev + (2 * Math.PI * b) / n;
    let c = 0;
    out[c++].values[k] = qs.reduce((a, v) => a + v, 0) / n;
    for (let j = 1; j <= harmonics; j++) {
      out[c++].values[k] = (2 / n) * qs.reduce((a, v, b) => a + v * Math.cos(j * psi(b)), 0);
      out[c++].values[k] = (2 / n) * qs.reduce((a, v, b) => a + v * Math.sin(j * psi(b)), 0);
    }
    if (n % 2 === 0) out[c].values[k] = qs.reduce((a, v, b) => a + v * (b % 2 === 0 ? 1 : -1), 0) / n;
  });
  return out;
}
