// Links are untrusted input: 10^5 fragments, mutated from valid links and random, through
// the page's URL codec (www/js/state.js) with the library's own catalogue. The codec must
// never throw, every decoded field must be a value its schema allows, a refused field must
// be reported, and a decoded state must encode and decode to itself.
//
//   node tests/e2e/fuzz-url.mjs [CASES]      (the CLI must be built: target/release/floquet-lab)

import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '..', '..');
const { schema, decode, encode, defaults, MAX_FRAGMENT } = await import(pathToFileURL(path.join(ROOT, 'www/js/state.js')).href);
const cat = JSON.parse(execFileSync(path.join(ROOT, 'target/release/floquet-lab'), ['catalogue']));
const fields = schema(cat);
const CASES = Number(process.argv[2] ?? 100000);

// A small deterministic generator (xorshift), so a failure reproduces.
let seed = 0x9e3779b9;
const rnd = () => {
  seed ^= seed << 13; seed >>>= 0;
  seed ^= seed >>> 17;
  seed ^= seed << 5; seed >>>= 0;
  return seed / 4294967296;
};
const pick = (a) => a[Math.floor(rnd() * a.length)];
const ALPHABET = 'abcdefghijklmnopqrstuvwxyz0123456789=&%#.-+_,eE;:/?~ \u00e9\u2603\ud83d\ude00';
const randomText = (n) => Array.from({ length: n }, () => pick(ALPHABET)).join('');
const NUMBERS = ['0', '-0', '1e-14', '1e-15', '0.1', '0.11', '1e308', '1e309', 'NaN', 'Infinity', '-Infinity', '0x10', '1_000', ' 1', '1 ', '', '.', '-', '1e', '2.5', '32', '33', '-1', '4e3', '1,2', '0.4'];

function valid(f, v, state) {
  if (v === null) return true;
  if (f.kind === 'enum') return f.values.includes(v);
  if (f.kind === 'int' || f.kind === 'num') {
    if (typeof v !== 'number' || !Number.isFinite(v)) return false;
    if (f.kind === 'int' && !Number.isInteger(v)) return false;
    if (f.min !== undefined && !(v >= f.min && v <= f.max)) return false;
    const b = f.bounds ? f.bounds(state) : null;
    if (b && !(v >= b.min && v <= b.max)) return false;
    return true;
  }
  if (f.kind === 'list') return Array.isArray(v);
  if (f.kind === 'nums') return Array.isArray(v) && v.length <= f.max && v.every(Number.isFinite);
  return true;
}

function mutate(frag) {
  const parts = frag.slice(1).split('&');
  const k = Math.floor(rnd() * 5);
  if (k === 0) parts.push(`${pick(fields).key}=${pick(NUMBERS)}`);
  if (k === 1 && parts.length > 1) parts[1 + Math.floor(rnd() * (parts.length - 1))] = `${pick(fields).key}=${randomText(6)}`;
  if (k === 2) parts.push(`${pick(fields).key}=${encodeURIComponent(pick(NUMBERS))}`);
  if (k === 3) parts.push(randomText(1 + Math.floor(rnd() * 12)));
  if (k === 4) parts[0] = pick(['v=1', 'v=2', 'v=', 'v=1.0', 'x=1', 'v=%ZZ']);
  return `#${parts.join('&')}`;
}

let failures = 0;
const fail = (msg) => { failures += 1; if (failures <= 10) console.error(`FAIL ${msg}`); };
const base = encode(fields, { ...defaults(fields), view: 'sweep', preset: cat.presets[1].name, tol: 1e-6, acc: 'tol' });
for (let i = 0; i < CASES; i++) {
  let frag;
  const r = rnd();
  if (r < 0.6) frag = mutate(base);
  else if (r < 0.8) frag = mutate(mutate(base));
  else if (r < 0.95) frag = `#${randomText(Math.floor(rnd() * 80))}`;
  else frag = `#v=1&${'p.mu=0.1&'.repeat(Math.floor(rnd() * 600))}`;
  let out;
  try {
    out = decode(fields, frag);
  } catch (e) {
    fail(`decode threw on ${JSON.stringify(frag.slice(0, 120))}: ${e}`);
    continue;
  }
  for (const f of fields) {
    if (!valid(f, out.state[f.key], out.state)) fail(`${f.key} = ${JSON.stringify(out.state[f.key])} from ${JSON.stringify(frag.slice(0, 120))}`);
  }
  if (frag.length > MAX_FRAGMENT + 1 && out.messages.length === 0) fail(`an over-long link gave no message`);
  const again = decode(fields, encode(fields, out.state));
  for (const f of fields) {
    if (JSON.stringify(again.state[f.key]) !== JSON.stringify(out.state[f.key])) {
      fail(`round trip changed ${f.key}: ${JSON.stringify(out.state[f.key])} → ${JSON.stringify(again.state[f.key])}`);
      break;
    }
  }
}
// A tampered field falls back alone and says so.
const tampered = decode(fields, `${base}&blades=999`);
if (!tampered.messages.some((m) => m.includes('blades'))) fail('blades=999 gave no message naming blades');
if (tampered.state.tol !== 1e-6) fail('a tampered field changed another field');
console.log(`URL codec: ${CASES} fragments`);
console.log(`${failures === 0 ? 1 : 0} passed, ${failures === 0 ? 0 : 1} failed`);
process.exit(failures === 0 ? 0 : 1);
