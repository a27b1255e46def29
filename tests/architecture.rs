//! The crate's rooms as docs/architecture.md draws them: no two modules of `src/` import each
//! other in a cycle, every import from one room into another follows the "may import" column
//! of the document's layer table, every module belongs to a room of that table, and no Rust
//! function in `src/` is longer than 120 lines.
//!
//! Imports are read from the source text (`use crate::…`, `use super::…`, and inline
//! `crate::…` / `super::…` paths), with a parent's `pub use child::Name` followed to the
//! child that defines the name; comments and literals are blanked first.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

const MAX_FN_LINES: usize = 120;

/// A module path from the crate root (empty: the root).
type ModPath = Vec<String>;

struct Source {
    module: ModPath,
    file: PathBuf,
    text: String,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The module a file of `src/` defines (`a/b.rs` and `a/b/mod.rs` are `a::b`).
fn module_of(rel: &Path) -> ModPath {
    let mut parts: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into_owned()).collect();
    let last = parts.pop().unwrap();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_string());
    }
    parts
}

/// The source with comments, strings and character literals replaced by spaces (newlines
/// kept, so that line numbers stay).
fn blank(src: &str) -> String {
    let c: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    let keep = |ch: char| if ch == '\n' { '\n' } else { ' ' };
    while i < c.len() {
        let at = |j: usize| c.get(j).copied().unwrap_or('\0');
        if c[i] == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                out.push(' ');
                i += 1;
            }
        } else if c[i] == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if i >= c.len() {
                    break;
                }
                if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    out.push_str("  ");
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    out.push_str("  ");
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    out.push(keep(c[i]));
                    i += 1;
                }
            }
        } else if c[i] == 'r' && (at(i + 1) == '"' || (at(i + 1) == '#' && (at(i + 2) == '"' || at(i + 2) == '#'))) && !ident_char(i.checked_sub(1).map(|j| c[j])) {
            // A raw string r"…" or r#"…"#.
            let mut j = i + 1;
            let mut hashes = 0;
            while c[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1;
            while j < c.len() && !(c[j] == '"' && (0..hashes).all(|k| c.get(j + 1 + k) == Some(&'#'))) {
                j += 1;
            }
            let end = (j + 1 + hashes).min(c.len());
            for &ch in &c[i..end] {
                out.push(keep(ch));
            }
            i = end;
        } else if c[i] == '"' {
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                if i < c.len() {
                    out.push(keep(c[i]));
                    i += 1;
                }
            }
            out.push(' ');
            i += 1;
        } else if c[i] == '\'' && (at(i + 1) == '\\' || (at(i + 2) == '\'' && at(i + 1) != '\'')) {
            // A character literal ('x', '\n', '\u{…}'); a lifetime has no closing quote.
            out.push(' ');
            i += 1;
            while i < c.len() && c[i] != '\'' {
                if c[i] == '\\' {
                    out.push(' ');
                    i += 1;
                }
                out.push(' ');
                i += 1;
            }
            out.push(' ');
            i += 1;
        } else {
            out.push(c[i]);
            i += 1;
        }
    }
    out
}

fn ident_char(c: Option<char>) -> bool {
    c.is_some_and(|c| c.is_alphanumeric() || c == '_')
}

/// Expands a use tree (`a::{b, c::{d, e as f}, self}`) into its paths, each with the name
/// it binds (`f` for `e as f`; `a` for `a::{self}`).
fn expand(tree: &str) -> Vec<(Vec<String>, String)> {
    let mut out = Vec::new();
    expand_into(tree.trim(), &mut Vec::new(), &mut out);
    out
}

fn segments(path: &str) -> impl Iterator<Item = String> + '_ {
    path.split("::").map(str::trim).filter(|s| !s.is_empty() && *s != "self").map(String::from)
}

fn expand_into(tree: &str, prefix: &mut Vec<String>, out: &mut Vec<(Vec<String>, String)>) {
    if let Some(open) = tree.find('{') {
        let close = tree.rfind('}').unwrap_or(tree.len());
        let n = prefix.len();
        prefix.extend(segments(&tree[..open]));
        for part in split_top(&tree[open + 1..close]) {
            expand_into(part.trim(), prefix, out);
        }
        prefix.truncate(n);
    } else if !tree.is_empty() {
        let mut parts = tree.splitn(2, " as ");
        let path = parts.next().unwrap();
        let mut p = prefix.clone();
        p.extend(segments(path));
        let name = parts.next().map(|a| a.trim().to_string()).or_else(|| p.last().cloned()).unwrap_or_default();
        out.push((p, name));
    }
}

/// The comma-separated parts of a brace group, at depth 0.
fn split_top(s: &str) -> Vec<&str> {
    let (mut parts, mut depth, mut start) = (Vec::new(), 0, 0);
    for (i, ch) in s.char_indices() {
        match ch {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                parts.push(&s[start..i]);
                start = i + 1;
            }
            _ => {}
        }
    }
    parts.push(&s[start..]);
    parts.into_iter().filter(|p| !p.is_empty()).collect()
}

/// Byte ranges of the inline `mod name { … }` blocks of a blanked file, each with whether it
/// is compiled for tests only (`#[cfg(test)]`).
fn inline_mods(text: &str) -> Vec<(usize, usize, bool)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    for (at, _) in text.match_indices("mod ") {
        if at > 0 && ident_char(Some(b[at - 1] as char)) {
            continue;
        }
        let rest = &text[at + 4..];
        let name_len = rest.find(|c: char| !(c.is_alphanumeric() || c == '_')).unwrap_or(0);
        let after = rest[name_len..].trim_start();
        if name_len > 0 && after.starts_with('{') {
            let open = at + 4 + name_len + (rest[name_len..].len() - after.len());
            let before = text[..at].trim_end().trim_end_matches("pub(crate)").trim_end_matches("pub").trim_end();
            out.push((open, matching(b, open), before.ends_with("#[cfg(test)]")));
        }
    }
    out
}

/// The index of the brace closing the one at `open`.
fn matching(b: &[u8], open: usize) -> usize {
    let mut depth = 0;
    for (i, &ch) in b.iter().enumerate().skip(open) {
        match ch {
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    return i;
                }
            }
            _ => {}
        }
    }
    b.len()
}

/// A path a file names: relative (`crate`/`super`/`self` or a name first), the name a `use`
/// binds (None for an inline path), the byte offset it starts at, and whether it is a public
/// re-export (`pub use`, `pub(crate) use`).
struct Named {
    path: Vec<String>,
    binds: Option<String>,
    at: usize,
    public: bool,
}

/// The `use` statements of a blanked file (anywhere: in functions and inline modules too),
/// then its inline `crate::…`/`super::…` paths, then the inline paths that start with one of
/// `aliases` (names a `use` bound to a module, as `spectrum` in `spectrum::order(…)`).
fn paths_of(text: &str, aliases: &BTreeSet<String>) -> Vec<Named> {
    let mut out = Vec::new();
    let b = text.as_bytes();
    let mut in_use = Vec::new();
    for (at, _) in text.match_indices("use ") {
        if at > 0 && ident_char(Some(b[at - 1] as char)) {
            continue;
        }
        let end = at + text[at..].find(';').unwrap_or(text.len() - at);
        let before = text[..at].trim_end();
        let public = before.ends_with("pub") || (before.ends_with(')') && before[..before.rfind('(').unwrap_or(0)].trim_end().ends_with("pub"));
        for (path, name) in expand(&text[at + 4..end]) {
            out.push(Named { path, binds: Some(name), at, public });
        }
        in_use.push((at, end));
    }
    let starts: Vec<String> = ["crate", "super"].iter().map(|s| s.to_string()).chain(aliases.iter().cloned()).collect();
    for kw in starts {
        let pat = format!("{kw}::");
        for (at, _) in text.match_indices(&pat) {
            if (at > 0 && (ident_char(Some(b[at - 1] as char)) || b[at - 1] == b':' || b[at - 1] == b'$')) || in_use.iter().any(|&(s, e)| at >= s && at < e) {
                continue;
            }
            let len = text[at..].find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':')).unwrap_or(text.len() - at);
            let path: Vec<String> = text[at..at + len].split("::").filter(|s| !s.is_empty()).map(String::from).collect();
            out.push(Named { path, binds: None, at, public: false });
        }
    }
    out
}

/// An absolute path from a relative one, seen from module `m` inside `depth` inline modules;
/// None for a path outside the crate.
fn absolute(p: &[String], m: &ModPath, depth: usize) -> Option<Vec<String>> {
    let mut here: Vec<String> = m.clone();
    let mut i = 0;
    match p.first().map(String::as_str) {
        Some("crate") => {
            here.clear();
            i = 1;
        }
        Some("super") | Some("self") => {
            let mut inner = depth;
            while let Some(s) = p.get(i).map(String::as_str) {
                match s {
                    "self" => {}
                    "super" if inner > 0 => inner -= 1,
                    "super" => {
                        here.pop()?;
                    }
                    _ => break,
                }
                i += 1;
            }
            if inner > 0 {
                // Inside an inline module: a path to it or below is the file's own.
                return Some(here);
            }
        }
        _ => return None,
    }
    here.extend(p[i..].iter().cloned());
    Some(here)
}

struct Crate {
    modules: BTreeSet<ModPath>,
    /// (module, name) → the absolute path a `pub use` binds it to.
    reexports: BTreeMap<(ModPath, String), Vec<String>>,
}

impl Crate {
    /// The module that defines what an absolute path names, and whether the path names that
    /// module itself (every segment a module, or a re-export of one).
    fn resolve(&self, path: &[String], hops: usize) -> (ModPath, bool) {
        let mut cur: ModPath = Vec::new();
        for (k, seg) in path.iter().enumerate() {
            let mut next = cur.clone();
            next.push(seg.clone());
            if self.modules.contains(&next) {
                cur = next;
            } else if let Some(target) = self.reexports.get(&(cur.clone(), seg.clone())).filter(|_| hops < 16) {
                let mut t = target.clone();
                t.extend(path[k + 1..].iter().cloned());
                return self.resolve(&t, hops + 1);
            } else {
                return (cur, false);
            }
        }
        (cur, true)
    }
}

fn sources() -> Vec<Source> {
    let src = root().join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    files
        .into_iter()
        .map(|f| {
            let rel = f.strip_prefix(&src).unwrap().to_path_buf();
            let text = blank(&std::fs::read_to_string(&f).unwrap());
            Source { module: module_of(&rel), file: rel, text }
        })
        .collect()
}

/// The library's modules (the CLI under `src/bin/` is a crate of its own) and their imports.
fn import_graph() -> BTreeMap<ModPath, BTreeMap<ModPath, String>> {
    graph_of(&sources().into_iter().filter(|s| !s.file.starts_with("bin")).collect::<Vec<_>>())
}

/// Module → modules it imports, each with one line that does, for the modules `lib`.
fn graph_of(lib: &[Source]) -> BTreeMap<ModPath, BTreeMap<ModPath, String>> {
    type Found = (Vec<String>, Option<String>, bool, String);
    let mut krate = Crate { modules: lib.iter().map(|s| s.module.clone()).collect(), reexports: BTreeMap::new() };
    // A file's paths in absolute form; `aliases`: the names its `use`s bind to modules.
    let read = |s: &Source, aliases: &BTreeMap<String, ModPath>, krate: &Crate| -> Vec<Found> {
        let mods = inline_mods(&s.text);
        let names: BTreeSet<String> = aliases.keys().cloned().collect();
        let mut out = Vec::new();
        for n in paths_of(&s.text, &names) {
            // A unit-test module's imports are not the module's: they build only for tests.
            if mods.iter().any(|&(a, b, test)| test && n.at > a && n.at < b) {
                continue;
            }
            let depth = mods.iter().filter(|&&(a, b, _)| n.at > a && n.at < b).count();
            let line = s.text[..n.at].matches('\n').count() + 1;
            let mut p = n.path;
            let first = p.first().cloned().unwrap_or_default();
            let abs = if first == "crate" || first == "super" || first == "self" {
                absolute(&p, &s.module, depth)
            } else if krate.modules.contains(&[s.module.clone(), vec![first.clone()]].concat()) {
                // `use child::…` (2018 paths) names a child module of this one.
                p.insert(0, "self".into());
                absolute(&p, &s.module, depth)
            } else if let Some(m) = aliases.get(&first).filter(|_| n.binds.is_none()) {
                Some([m.clone(), p[1..].to_vec()].concat())
            } else {
                None
            };
            if let Some(abs) = abs {
                out.push((abs, n.binds.filter(|_| depth == 0), n.public, format!("src/{}:{line}", s.file.display())));
            }
        }
        out
    };
    // Pass 1: the uses and the re-exports; pass 2: with the names bound to modules, the
    // inline paths through them.
    let first: Vec<Vec<Found>> = lib.iter().map(|s| read(s, &BTreeMap::new(), &krate)).collect();
    for (s, paths) in lib.iter().zip(&first) {
        for (abs, binds, public, _) in paths {
            if let (true, Some(name)) = (*public, binds) {
                krate.reexports.insert((s.module.clone(), name.clone()), abs.clone());
            }
        }
    }
    let mut graph: BTreeMap<ModPath, BTreeMap<ModPath, String>> = krate.modules.iter().map(|m| (m.clone(), BTreeMap::new())).collect();
    for s in lib {
        let mut aliases = BTreeMap::new();
        for (abs, binds, _, _) in read(s, &BTreeMap::new(), &krate) {
            if let (Some(name), (to, true)) = (binds, krate.resolve(&abs, 0)) {
                aliases.insert(name, to);
            }
        }
        for (abs, _, _, at) in read(s, &aliases, &krate) {
            let (to, _) = krate.resolve(&abs, 0);
            if to != s.module && !to.is_empty() {
                graph.get_mut(&s.module).unwrap().entry(to).or_insert(at);
            }
        }
    }
    graph
}

fn name(m: &ModPath) -> String {
    if m.is_empty() {
        "crate".into()
    } else {
        m.join("::")
    }
}

/// Strongly connected components of more than one module (Tarjan).
fn cycles(graph: &BTreeMap<ModPath, BTreeMap<ModPath, String>>) -> Vec<Vec<ModPath>> {
    struct T<'g> {
        g: &'g BTreeMap<ModPath, BTreeMap<ModPath, String>>,
        index: BTreeMap<&'g ModPath, usize>,
        low: BTreeMap<&'g ModPath, usize>,
        stack: Vec<&'g ModPath>,
        on: BTreeSet<&'g ModPath>,
        out: Vec<Vec<ModPath>>,
    }
    fn visit<'g>(t: &mut T<'g>, v: &'g ModPath) {
        let i = t.index.len();
        t.index.insert(v, i);
        t.low.insert(v, i);
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g[v].keys() {
            let Some((w, _)) = t.g.get_key_value(w) else { continue };
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.clone());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                t.out.push(comp);
            }
        }
    }
    let mut t = T { g: graph, index: BTreeMap::new(), low: BTreeMap::new(), stack: Vec::new(), on: BTreeSet::new(), out: Vec::new() };
    for v in graph.keys() {
        if !t.index.contains_key(v) {
            visit(&mut t, v);
        }
    }
    t.out
}

/// The layer table of docs/architecture.md: room → (layer, rooms it may import).
fn layers() -> BTreeMap<String, (usize, BTreeSet<String>)> {
    let doc = std::fs::read_to_string(root().join("docs/architecture.md")).unwrap();
    let table = doc.split("## Layers").nth(1).expect("docs/architecture.md has a '## Layers' section");
    let mut out = BTreeMap::new();
    for row in table.lines().skip_while(|l| !l.starts_with('|')).take_while(|l| l.starts_with('|')) {
        let cells: Vec<&str> = row.trim_matches('|').split('|').map(str::trim).collect();
        let Ok(layer) = cells[0].parse::<usize>() else { continue };
        let ticked = |s: &str| s.split('`').skip(1).step_by(2).map(String::from).collect::<Vec<_>>();
        let room = ticked(cells[1]).into_iter().next().expect("a room in backticks");
        out.insert(room, (layer, ticked(cells[2]).into_iter().collect()));
    }
    assert!(out.len() >= 5, "docs/architecture.md's layer table has {} rooms", out.len());
    out
}

#[test]
fn no_module_imports_in_a_cycle() {
    let graph = &import_graph();
    assert!(graph.len() > 40, "only {} modules found", graph.len());
    // The reading finds the imports it must: direct, through a facade's `pub use`, and
    // inline paths.
    let has = |a: &str, b: &str| graph.get(&a.split("::").map(String::from).collect::<Vec<_>>()).is_some_and(|t| t.contains_key(&b.split("::").map(String::from).collect::<Vec<_>>()));
    for (a, b) in [("model::rotor", "model::series"), ("api::build", "bound::need"), ("analysis::study::map", "api::config"), ("floquet::schemes", "integrators::catalogue"), ("integrators::multistep::abm4", "integrators::driver")] {
        assert!(has(a, b), "{a} → {b} not found");
    }
    let found = cycles(graph);
    let described: Vec<String> = found
        .iter()
        .map(|c| {
            let edges: Vec<String> = c.iter().flat_map(|a| c.iter().filter_map(move |b| graph[a].get(b).map(|at| format!("{} → {} ({at})", name(a), name(b))))).collect();
            edges.join("; ")
        })
        .collect();
    assert!(found.is_empty(), "import cycles:\n{}", described.join("\n"));
}

#[test]
fn every_import_follows_the_layer_table() {
    let table = layers();
    for (room, (layer, may)) in &table {
        for m in may {
            let (l, _) = table.get(m).unwrap_or_else(|| panic!("{room} may import {m}, which is not a room of the table"));
            assert!(l < layer, "{room} (layer {layer}) may import {m} (layer {l}): the table must point down");
        }
    }
    let mut wrong = Vec::new();
    // The crate root (lib.rs) only declares the rooms.
    for (from, to) in import_graph().into_iter().filter(|(m, _)| !m.is_empty()) {
        let room = &from[0];
        let (_, may) = table.get(room).unwrap_or_else(|| panic!("module {} is in room '{room}', which docs/architecture.md's layer table lacks", name(&from)));
        for (m, at) in to {
            if &m[0] != room && !may.contains(&m[0]) {
                wrong.push(format!("{} imports {} ({at}): '{room}' may import only {may:?}", name(&from), name(&m)));
            }
        }
    }
    assert!(wrong.is_empty(), "imports against docs/architecture.md:\n{}", wrong.join("\n"));
}

/// Each function of a blanked file: (name, first line, lines from `fn` to its closing brace).
fn functions(text: &str) -> Vec<(String, usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    for (at, _) in text.match_indices("fn ") {
        if at > 0 && ident_char(Some(b[at - 1] as char)) {
            continue;
        }
        let rest = &text[at + 3..];
        let name: String = rest.trim_start().chars().take_while(|&c| c.is_alphanumeric() || c == '_').collect();
        if name.is_empty() {
            continue;
        }
        let (mut depth, mut body) = (0i32, None);
        for (i, ch) in rest.char_indices() {
            match ch {
                '(' | '[' => depth += 1,
                ')' | ']' => depth -= 1,
                ';' if depth == 0 => break,
                '{' if depth == 0 => {
                    body = Some(at + 3 + i);
                    break;
                }
                _ => {}
            }
        }
        if let Some(open) = body {
            let close = matching(b, open);
            let first = text[..at].matches('\n').count() + 1;
            let last = text[..close].matches('\n').count() + 1;
            out.push((name, first, last - first + 1));
        }
    }
    out
}

#[test]
fn the_function_counter_counts_what_it_should() {
    let src = "fn a() {\n    let s = \"}\";\n}\ntrait T { fn b(&self) -> [f64; 2]; }\nfn c<F: Fn(f64) -> f64>(f: F) -> f64 where F: Copy {\n    // }\n    let x = '}';\n    f(1.0)\n}\n";
    let f = functions(&blank(src));
    assert_eq!(f, vec![("a".to_string(), 1, 3), ("c".to_string(), 5, 5)]);
    let v = |p: &[&str], n: &str| (p.iter().map(|s| s.to_string()).collect::<Vec<_>>(), n.to_string());
    assert_eq!(expand("crate::a::{b, c::{d, e as f}, self}"), vec![v(&["crate", "a", "b"], "b"), v(&["crate", "a", "c", "d"], "d"), v(&["crate", "a", "c", "e"], "f"), v(&["crate", "a"], "a")]);
}

#[test]
fn no_function_is_longer_than_120_lines() {
    let mut long = Vec::new();
    for s in sources() {
        for (f, line, n) in functions(&s.text) {
            if n > MAX_FN_LINES {
                long.push(format!("src/{}:{line} {f}: {n} lines", s.file.display()));
            }
        }
    }
    assert!(long.is_empty(), "functions over {MAX_FN_LINES} lines:\n{}", long.join("\n"));
}

#[test]
fn the_import_reader_follows_every_kind_of_path_and_finds_a_cycle() {
    let src = |file: &str, text: &str| Source { module: module_of(Path::new(file)), file: PathBuf::from(file), text: blank(text) };
    let lib = vec![
        src("lib.rs", "pub mod a;\npub mod b;\npub mod c;\n"),
        src("a/mod.rs", "pub mod x;\npub mod y;\npub use x::Thing as Renamed;\n"),
        // An inline path up two levels into b's own item.
        src("a/x.rs", "pub struct Thing;\npub fn f() -> u8 { super::super::b::g() }\n"),
        // A re-export under another name, followed to the module that defines it.
        src("a/y.rs", "use crate::a::Renamed;\npub fn q() {}\n"),
        // A facade re-exporting its child: b → b::z.
        src("b/mod.rs", "pub mod w;\npub mod z;\npub use z::h;\npub fn g() -> u8 { 1 }\n"),
        // A module bound by `use`, then used through its name, inside a function.
        src("b/z.rs", "use crate::a::y;\npub fn h() { y::q(); }\n"),
        // A unit-test module's imports do not count; a `use` inside a function does.
        src("b/w.rs", "pub fn k() { use crate::c::Other; }\n#[cfg(test)]\nmod tests {\n    use crate::a::x::Thing;\n}\n"),
        // pub(crate) re-exports; an inline module's super::super reaches the crate.
        src("c.rs", "pub struct Other;\npub(crate) use crate::b::z as zed;\nmod inner {\n    fn m() { let _ = super::super::a::x::f(); }\n}\n"),
    ];
    let g = graph_of(&lib);
    let edges: BTreeSet<(String, String)> = g.iter().flat_map(|(a, t)| t.keys().map(move |b| (name(a), name(b)))).collect();
    let want: BTreeSet<(String, String)> = [("a", "a::x"), ("a::x", "b"), ("a::y", "a::x"), ("b", "b::z"), ("b::z", "a::y"), ("b::w", "c"), ("c", "b::z"), ("c", "a::x")].iter().map(|(a, b)| (a.to_string(), b.to_string())).collect();
    assert_eq!(edges, want);
    let found = cycles(&g);
    let names: Vec<Vec<String>> = found.iter().map(|c| c.iter().map(name).collect()).collect();
    assert_eq!(names, vec![vec!["a::x".to_string(), "a::y".into(), "b".into(), "b::z".into()]]);
}
