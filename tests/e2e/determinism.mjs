// The same configuration in the WebAssembly build (run here in Node) and in the native CLI:
// the same step sequence and FTMs equal to within 1e-12 of max|Φ|. They are not always
// bit-identical: the native build takes sin, cos, exp and pow from the C library, the
// WebAssembly build from Rust's own port of musl's libm, and the two differ in the last bit
// for some arguments (measured: 4e-16 to 2e-15 on these cases). Runs of one build are
// bit-identical (tests/reliability.rs).
//
//   node tests/e2e/determinism.mjs      (needs www/pkg from ./build.sh wasm and the release CLI)

import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const ROOT = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..');
const CLI = process.env.FLOQUET_CLI ?? path.join(ROOT, 'target/release/floquet-lab');
const mod = await import(pathToFileURL(path.join(ROOT, 'www/pkg/floquet_lab.js')).href);
await mod.default({ module_or_path: fs.readFileSync(path.join(ROOT, 'www/pkg/floquet_lab_bg.wasm')) });

const cases = [
  { preset: 'paper-nearest', tol: 1e-10 },
  { preset: 'paper-3-blade', method: 'hamming', tol: 1e-6 },
  { preset: 'propulsive-trim', method: 'magnus6', steps: 40 },
  { preset: 'paper-fitted', method: 'dop853', scheme: 'n-pass', tol: 1e-9 },
  { preset: 'paper-5-blade', method: 'shampine-gordon', eval: 'full', tol: 1e-7 },
];
let failed = 0;
for (const c of cases) {
  const page = mod.compute_ftm(c);
  const args = ['ftm', '--json'];
  for (const [k, v] of Object.entries(c)) args.push(`--${k}`, String(v));
  const cli = JSON.parse(execFileSync(CLI, args));
  const a = Array.from(page.ftm);
  const b = cli.ftm;
  const scale = Math.max(...b.map(Math.abs));
  let maxd = 0;
  let same = 0;
  for (let i = 0; i < b.length; i++) {
    maxd = Math.max(maxd, Math.abs(a[i] - b[i]));
    if (Object.is(a[i], b[i])) same++;
  }
  const ok = a.length === b.length && page.stats.steps === cli.stats.steps
    && page.stats.rhs_evaluations === cli.stats.rhs_evaluations && maxd <= 1e-12 * scale;
  if (!ok) failed++;
  console.log(`${ok ? 'ok  ' : 'FAIL'}  ${JSON.stringify(c)}: steps ${page.stats.steps}/${cli.stats.steps}, ${same}/${b.length} entries bit-identical, max |Δ| = ${maxd.toExponential(2)} (max |Φ| = ${scale.toFixed(3)})`);
}
console.log(`${cases.length - failed} passed, ${failed} failed`);
process.exit(failed === 0 ? 0 : 1);
