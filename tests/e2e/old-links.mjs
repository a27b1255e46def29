// Links made before the inflow parameters existed open with the same state, encode to the
// same link and send the same request; the new fields (from the catalogue's `choices`) are
// unset in them. The old catalogue is the new one without `choices` and the new presets.
//
//   node tests/e2e/old-links.mjs      (the CLI must be built: target/release/floquet-lab)

import { execFileSync } from 'node:child_process';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const ROOT = path.resolve(HERE, '..', '..');
const { schema, decode, encode, request } = await import(pathToFileURL(path.join(ROOT, 'www/js/state.js')).href);
const cat = JSON.parse(execFileSync(path.join(ROOT, 'target/release/floquet-lab'), ['catalogue']));
const old = { ...cat, presets: cat.presets.filter((p) => !p.name.startsWith('inflow-')) };
delete old.choices;
const [fieldsNew, fieldsOld] = [schema(cat), schema(old)];

const LINKS = [
  '#v=1',
  '#v=1&view=result&preset=paper-3-blade',
  '#v=1&view=result&preset=paper-fitted&blades=4&variant=small&trim=moment-propulsive&method=hamming&scheme=n-pass&eval=full&acc=tol&tol=1e-10&p.mu=0.3&p.sigma=0.07',
  '#v=1&view=sweep&preset=hover&s1=gamma&s1a=2&s1b=9&s1n=12&sv=line&acc=steps&steps=400&method=rk4',
  '#v=1&view=compare&preset=paper-5-blade&cm=dopri5,dop853,hamming&acc=digits&digits=5',
  '#v=1&view=paper&pm=drebs8&pr=4&p.wz=0.7&p.th0=0.15',
];

let failures = 0;
const fail = (msg) => { failures += 1; console.error(`FAIL ${msg}`); };
for (const link of LINKS) {
  const a = decode(fieldsOld, link);
  const b = decode(fieldsNew, link);
  if (b.messages.length) fail(`${link}: messages ${b.messages.join(' | ')}`);
  for (const f of fieldsOld) {
    if (JSON.stringify(a.state[f.key]) !== JSON.stringify(b.state[f.key])) fail(`${link}: ${f.key} ${JSON.stringify(a.state[f.key])} → ${JSON.stringify(b.state[f.key])}`);
  }
  for (const c of cat.choices) if (b.state[c.name] !== null) fail(`${link}: ${c.name} = ${b.state[c.name]}, not unset`);
  if (encode(fieldsNew, b.state) !== encode(fieldsOld, a.state)) fail(`${link}: encodes to ${encode(fieldsNew, b.state)}`);
  if (JSON.stringify(request(b.state, cat)) !== JSON.stringify(request(a.state, old))) fail(`${link}: the request changed`);
}
// A new link with the inflow fields round-trips and reaches the request.
const fresh = '#v=1&view=result&preset=inflow-4-blade-mu0.3&inflow=quasi-steady&inflow_massflow=ha-quang';
const d = decode(fieldsNew, fresh);
if (d.messages.length || encode(fieldsNew, d.state) !== fresh) fail(`${fresh}: ${d.messages} ${encode(fieldsNew, d.state)}`);
const req = request(d.state, cat);
if (req.inflow !== 'quasi-steady' || req.inflow_massflow !== 'ha-quang' || 'inflow_mass' in req) fail(`request ${JSON.stringify(req)}`);
if (!decode(fieldsNew, '#v=1&inflow=wake').messages.some((m) => m.includes('inflow'))) fail('inflow=wake gave no message naming inflow');
console.log(`old links: ${LINKS.length} links, ${failures === 0 ? 1 : 0} passed, ${failures === 0 ? 0 : 1} failed`);
process.exit(failures === 0 ? 0 : 1);
