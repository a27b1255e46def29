// The length of every function in www/js and its subfolders, views included (declarations,
// methods and arrow functions, nested ones included; not www/vendor, which is uPlot as
// shipped), so that each module stays readable top to bottom: prints each named function with
// its line count, the longest inline callback of each file, and exits non-zero when any
// function is longer than the limit (60 lines; `node view-lengths.mjs N` for another). Reads
// the files as text with a small tokenizer: no dependencies.
import { readdirSync, readFileSync, statSync } from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const HERE = path.dirname(fileURLToPath(import.meta.url));
const JS = path.resolve(HERE, '../../www/js');
const LIMIT = Number(process.argv[2] ?? 60);
const KEYWORDS = new Set(['if', 'for', 'while', 'switch', 'catch', 'function', 'return', 'typeof', 'new', 'await', 'in', 'of']);

/** Tokens {t: text, line, kind: 'id' | 'str' | 'punct' | 'num'}; comments dropped. */
function tokenize(src) {
  const out = [];
  let i = 0;
  let line = 1;
  const templateDepth = []; // brace depth at which each open `${` resumes its template
  let braces = 0;
  const prevSignificant = () => out[out.length - 1];
  const regexAllowed = () => {
    const p = prevSignificant();
    if (!p) return true;
    if (p.kind === 'id') return KEYWORDS.has(p.t);
    if (p.kind === 'num' || p.kind === 'str') return false;
    return !(p.t === ')' || p.t === ']' || p.t === '}');
  };
  const template = () => {
    // From just after ` (or after the } closing a ${…}) to the closing ` or the next ${.
    const start = line;
    while (i < src.length) {
      const c = src[i];
      if (c === '\\') { i += 2; continue; }
      if (c === '\n') line++;
      if (c === '`') { i++; out.push({ t: '`', line: start, kind: 'str' }); return; }
      if (c === '$' && src[i + 1] === '{') { i += 2; templateDepth.push(braces); braces++; out.push({ t: '`${', line: start, kind: 'punct' }); return; }
      i++;
    }
  };
  while (i < src.length) {
    const c = src[i];
    if (c === '\n') { line++; i++; continue; }
    if (/\s/.test(c)) { i++; continue; }
    if (c === '/' && src[i + 1] === '/') { while (i < src.length && src[i] !== '\n') i++; continue; }
    if (c === '/' && src[i + 1] === '*') {
      const end = src.indexOf('*/', i + 2);
      for (const ch of src.slice(i, end)) if (ch === '\n') line++;
      i = end + 2;
      continue;
    }
    if (c === '"' || c === "'") {
      let j = i + 1;
      while (src[j] !== c) j += src[j] === '\\' ? 2 : 1;
      out.push({ t: src.slice(i, j + 1), line, kind: 'str' });
      i = j + 1;
      continue;
    }
    if (c === '`') { i++; template(); continue; }
    if (c === '/' && regexAllowed()) {
      let j = i + 1;
      let cls = false;
      while (cls || src[j] !== '/') {
        if (src[j] === '\\') j++;
        else if (src[j] === '[') cls = true;
        else if (src[j] === ']') cls = false;
        j++;
      }
      j++;
      while (/[a-z]/.test(src[j])) j++;
      out.push({ t: src.slice(i, j), line, kind: 'str' });
      i = j;
      continue;
    }
    const id = /^[A-Za-z_$][\w$]*/.exec(src.slice(i, i + 200));
    if (id) { out.push({ t: id[0], line, kind: 'id' }); i += id[0].length; continue; }
    const num = /^\d[\w.]*/.exec(src.slice(i, i + 50));
    if (num) { out.push({ t: num[0], line, kind: 'num' }); i += num[0].length; continue; }
    const punct = ['=>', '...', '?.', '??', '===', '!==', '==', '!=', '&&', '||'].find((p) => src.startsWith(p, i)) ?? c;
    i += punct.length;
    if (punct === '{') braces++;
    if (punct === '}') {
      braces--;
      if (templateDepth.length && templateDepth[templateDepth.length - 1] === braces) {
        templateDepth.pop();
        out.push({ t: '}`', line, kind: 'punct' });
        template();
        continue;
      }
    }
    out.push({ t: punct, line, kind: 'punct' });
  }
  return out;
}

const OPEN = { '(': ')', '[': ']', '{': '}', '`${': '}`' };
const CLOSE = new Set([')', ']', '}', '}`']);

/** Index of the token closing the bracket opened at tokens[k]. */
function matching(tokens, k) {
  const stack = [];
  for (let j = k; j < tokens.length; j++) {
    const t = tokens[j].t;
    if (OPEN[t]) stack.push(OPEN[t]);
    else if (CLOSE.has(t)) { stack.pop(); if (stack.length === 0) return j; }
  }
  return tokens.length - 1;
}

/** Last token of an arrow's expression body starting at tokens[k]. */
function expressionEnd(tokens, k) {
  let depth = 0;
  for (let j = k; j < tokens.length; j++) {
    const t = tokens[j].t;
    if (OPEN[t]) depth++;
    else if (CLOSE.has(t)) { if (depth === 0) return j - 1; depth--; } else if (depth === 0 && (t === ',' || t === ';')) return j - 1;
  }
  return tokens.length - 1;
}

/** The name a function is given: `function f`, `const f =`, `f:` or `f(…) {` (a method). */
function nameBefore(tokens, k) {
  const a = tokens[k - 1];
  const b = tokens[k - 2];
  if (a?.t === '=' && b?.kind === 'id') return b.t;
  if (a?.t === ':' && (b?.kind === 'id' || b?.kind === 'str')) return b.t;
  if (a?.t === 'async') return nameBefore(tokens, k - 1);
  return null;
}

function functionsOf(src) {
  const tokens = tokenize(src);
  const found = [];
  for (let k = 0; k < tokens.length; k++) {
    const tok = tokens[k];
    if (tok.t === 'function') {
      const name = tokens[k + 1].kind === 'id' ? tokens[k + 1].t : nameBefore(tokens, tokens[k - 1]?.t === 'async' ? k - 1 : k);
      const params = tokens.findIndex((t, j) => j > k && t.t === '(');
      const body = matching(tokens, params) + 1;
      found.push({ name, start: tok.line, end: tokens[matching(tokens, body)].line });
    } else if (tok.t === '=>') {
      // The parameters: one identifier, or the bracket before the arrow.
      let p = k - 1;
      if (tokens[p].t === ')') { let depth = 0; for (; p >= 0; p--) { if (tokens[p].t === ')') depth++; else if (tokens[p].t === '(') { depth--; if (depth === 0) break; } } }
      if (tokens[p - 1]?.t === 'async') p--;
      const end = tokens[k + 1].t === '{' ? matching(tokens, k + 1) : expressionEnd(tokens, k + 1);
      found.push({ name: nameBefore(tokens, p), start: tokens[p].line, end: tokens[end].line });
    } else if (tok.kind === 'id' && !KEYWORDS.has(tok.t) && tokens[k + 1]?.t === '(' && [',', '{', '}', ';', 'async'].includes(tokens[k - 1]?.t)) {
      const close = matching(tokens, k + 1);
      if (tokens[close + 1]?.t !== '{') continue;
      found.push({ name: tok.t, start: tok.line, end: tokens[matching(tokens, close + 1)].line });
    }
  }
  return found.map((f) => ({ ...f, lines: f.end - f.start + 1 }));
}

/** Every .js file under dir, as paths relative to it, in sorted order. */
function jsFiles(dir, rel = '') {
  return readdirSync(path.join(dir, rel)).sort().flatMap((name) => {
    const sub = path.join(rel, name);
    if (statSync(path.join(dir, sub)).isDirectory()) return jsFiles(dir, sub);
    return name.endsWith('.js') ? [sub] : [];
  });
}

let over = 0;
for (const file of jsFiles(JS)) {
  const fns = functionsOf(readFileSync(path.join(JS, file), 'utf8'));
  const named = fns.filter((f) => f.name);
  const inline = fns.filter((f) => !f.name).sort((a, b) => b.lines - a.lines);
  console.log(`${file}`);
  for (const f of named) console.log(`  ${String(f.lines).padStart(4)}  ${f.name} (line ${f.start})${f.lines > LIMIT ? '  OVER' : ''}`);
  if (inline.length) {
    const f = inline[0];
    console.log(`  ${String(f.lines).padStart(4)}  longest of ${inline.length} inline callbacks (line ${f.start})${f.lines > LIMIT ? '  OVER' : ''}`);
  }
  over += fns.filter((f) => f.lines > LIMIT).length;
}
console.log(over === 0 ? `every function is at most ${LIMIT} lines` : `${over} functions are longer than ${LIMIT} lines`);
process.exit(over === 0 ? 0 : 1);
