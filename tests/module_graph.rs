//! No import circles between the files of the workspace's crates (issue 19, Build 4).
//!
//! For each crate (`src/`, `vehicle/src/`, `fmu/src/`, `fmu/fmi2/src/`, `fmu/curving/src/`) the
//! test walks the module tree from `lib.rs` (and `main.rs`) along the `mod name;` declarations,
//! reads every file's paths and builds the file-level dependency graph. It fails, naming the
//! files and one circle through them with line numbers, when a strongly connected component of
//! that graph holds more than one file (Tarjan's algorithm), unless the component is one of
//! [`KNOWN_CIRCLES`]. It also fails when a `.rs` file under a crate's `src/` is in no module tree
//! (so that no file escapes the check) and when a known circle no longer exists.
//!
//! The rule, file A depends on file B when:
//! * A's non-test code names a path that resolves into B: a `use` tree (braces, `self`, `as`,
//!   globs), or a path in the code beginning with `crate::`, `self::`, `super::` or with the name
//!   of a module declared in A (`dense::solve(..)` after `mod dense;`);
//! * a path resolves to the file of the longest module prefix it names; if the next segment is
//!   a name that module re-exports (`pub use`, `pub(crate) use`), the path is followed to the
//!   re-exported item, so a type reached through a parent's re-export counts for the file that
//!   defines it;
//! * a `pub use` is not a dependency of the file that writes it (it is the module's facade; who
//!   uses the item depends on the defining file instead);
//! * a reference from a file to one of its ancestors (`super::Type` in a child naming its
//!   parent's own item) is not an edge: the parent declares the child, and a module's parent
//!   file and the files below it are one unit, the parent its interface. A parent's use of its
//!   children is an edge, and so is every reference between siblings or cousins, which is where
//!   the circles this test guards against arise;
//! * items under `#[cfg(test)]` are skipped, as are comments, string and character literals.
//!
//! The analysis runs on sources in memory; `detector_finds_a_planted_circle` checks that it
//! finds a circle written into a small synthetic crate (through a re-export, a brace group and
//! a bare child path) and ignores the parent ↔ child and `#[cfg(test)]` references.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::path::{Path, PathBuf};

/// The crates' source folders, relative to the workspace root.
const CRATE_SOURCES: &[&str] = &[
    "src",
    "vehicle/src",
    "fmu/src",
    "fmu/fmi2/src",
    "fmu/curving/src",
];

/// Circles tolerated for now, each the set of files of one strongly connected component; the
/// test fails once an entry no longer matches a component, so a stale entry is noticed. Empty:
/// no file imports itself through others.
const KNOWN_CIRCLES: &[&[&str]] = &[];

#[derive(Debug, Clone, PartialEq)]
enum Tok {
    Ident(String),
    PathSep,
    Punct(char),
}

/// Rust source to tokens with line numbers: identifiers (keywords and number literals
/// included), `::` and single punctuation; comments, strings and characters are dropped.
fn lex(src: &str) -> Vec<(Tok, usize)> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let (mut i, mut line) = (0, 1);
    let ident_char = |ch: char| ch.is_alphanumeric() || ch == '_';
    while i < c.len() {
        let ch = c[i];
        let next = c.get(i + 1).copied().unwrap_or('\0');
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && next == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && next == '*' {
            let mut depth = 0;
            while i < c.len() {
                if c[i] == '/' && c.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && c.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    line += usize::from(c[i] == '\n');
                    i += 1;
                }
            }
        } else if (ch == 'r' || ch == 'b') && raw_string_start(&c, i).is_some() {
            let (hashes, body) = raw_string_start(&c, i).unwrap_or((0, i));
            i = body;
            loop {
                if i >= c.len() {
                    break;
                }
                if c[i] == '"' && (1..=hashes).all(|h| c.get(i + h) == Some(&'#')) {
                    i += 1 + hashes;
                    break;
                }
                line += usize::from(c[i] == '\n');
                i += 1;
            }
        } else if ch == '"' || (ch == 'b' && next == '"') {
            i += if ch == 'b' { 2 } else { 1 };
            while i < c.len() && c[i] != '"' {
                if c[i] == '\\' {
                    i += 1;
                }
                line += usize::from(c.get(i) == Some(&'\n'));
                i += 1;
            }
            i += 1;
        } else if ch == '\'' || (ch == 'b' && next == '\'') {
            let start = if ch == 'b' { i + 1 } else { i };
            if c.get(start + 1) == Some(&'\\') {
                i = start + 3;
                while i < c.len() && c[i] != '\'' {
                    i += 1;
                }
                i += 1;
            } else if c.get(start + 2) == Some(&'\'') {
                i = start + 3;
            } else {
                i = start + 1; // a lifetime: the name follows as an identifier
            }
        } else if ident_char(ch) {
            let start = i;
            while i < c.len() && ident_char(c[i]) {
                i += 1;
            }
            out.push((Tok::Ident(c[start..i].iter().collect()), line));
        } else if ch == ':' && next == ':' {
            out.push((Tok::PathSep, line));
            i += 2;
        } else {
            out.push((Tok::Punct(ch), line));
            i += 1;
        }
    }
    out
}

/// At `r"`, `r#"`, `br"`, `br#"`: the number of `#` and the index after the opening quote.
fn raw_string_start(c: &[char], i: usize) -> Option<(usize, usize)> {
    let mut j = i;
    if c.get(j) == Some(&'b') {
        j += 1;
    }
    if c.get(j) != Some(&'r') {
        return None;
    }
    j += 1;
    let mut hashes = 0;
    while c.get(j) == Some(&'#') {
        hashes += 1;
        j += 1;
    }
    (c.get(j) == Some(&'"')).then_some((hashes, j + 1))
}

/// What one file says about the module tree and its paths.
#[derive(Default, Debug)]
struct FileFacts {
    /// `mod name;` (inline module path relative to the file's module, name).
    child_files: Vec<(Vec<String>, String)>,
    /// Inline `mod name { … }` modules, relative to the file's module.
    inline_modules: Vec<Vec<String>>,
    /// Paths as written: (inline module path, segments, is_use, is_pub_use, glob, alias, line).
    paths: Vec<RawPath>,
}

#[derive(Debug, Clone)]
struct RawPath {
    inline: Vec<String>,
    segments: Vec<String>,
    public_use: bool,
    alias: Option<String>,
    line: usize,
}

fn ident(t: Option<&(Tok, usize)>) -> Option<&str> {
    match t {
        Some((Tok::Ident(s), _)) => Some(s),
        _ => None,
    }
}

fn is_punct(t: Option<&(Tok, usize)>, p: char) -> bool {
    matches!(t, Some((Tok::Punct(q), _)) if *q == p)
}

/// The index after the bracketed group opening at `i` (`(`, `[` or `{`).
fn skip_group(toks: &[(Tok, usize)], mut i: usize) -> usize {
    let mut depth = 0i32;
    while i < toks.len() {
        match toks[i].0 {
            Tok::Punct('(' | '[' | '{') => depth += 1,
            Tok::Punct(')' | ']' | '}') => {
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            _ => {}
        }
        i += 1;
    }
    i
}

/// The index after the item starting at `i` (its attributes, then up to its `;` or its body).
fn skip_item(toks: &[(Tok, usize)], mut i: usize) -> usize {
    while is_punct(toks.get(i), '#') {
        i = skip_group(toks, i + 1);
    }
    while i < toks.len() {
        match toks[i].0 {
            Tok::Punct(';') => return i + 1,
            Tok::Punct('{') => return skip_group(toks, i),
            Tok::Punct('(' | '[') => i = skip_group(toks, i),
            _ => i += 1,
        }
    }
    i
}

/// Reads a `use` tree at `i` into `out`; returns the index after it.
fn use_tree(
    toks: &[(Tok, usize)],
    mut i: usize,
    prefix: Vec<String>,
    base: &RawPath,
    out: &mut Vec<RawPath>,
) -> usize {
    let mut segments = prefix;
    loop {
        match toks.get(i) {
            Some((Tok::PathSep, _)) => i += 1,
            Some((Tok::Ident(s), line)) => {
                segments.push(s.clone());
                i += 1;
                if matches!(toks.get(i), Some((Tok::PathSep, _))) {
                    continue;
                }
                let mut alias = None;
                if ident(toks.get(i)) == Some("as") {
                    alias = ident(toks.get(i + 1)).map(str::to_string);
                    i += 2;
                }
                if segments.last().map(String::as_str) == Some("self") {
                    segments.pop();
                }
                let line = *line;
                out.push(RawPath {
                    segments,
                    alias,
                    line,
                    ..base.clone()
                });
                return i;
            }
            Some((Tok::Punct('*'), line)) => {
                out.push(RawPath {
                    segments,
                    line: *line,
                    ..base.clone()
                });
                return i + 1;
            }
            Some((Tok::Punct('{'), _)) => {
                i += 1;
                while i < toks.len() && !is_punct(toks.get(i), '}') {
                    i = use_tree(toks, i, segments.clone(), base, out);
                    if is_punct(toks.get(i), ',') {
                        i += 1;
                    }
                }
                return i + 1;
            }
            _ => return i + 1,
        }
    }
}

fn is_cfg_test(attr: &[(Tok, usize)]) -> bool {
    let words: Vec<&Tok> = attr.iter().map(|(t, _)| t).collect();
    words
        == [
            &Tok::Punct('#'),
            &Tok::Punct('['),
            &Tok::Ident("cfg".into()),
            &Tok::Punct('('),
            &Tok::Ident("test".into()),
            &Tok::Punct(')'),
            &Tok::Punct(']'),
        ]
}

fn scan(src: &str) -> FileFacts {
    let toks = lex(src);
    let mut facts = FileFacts::default();
    let mut inline: Vec<(i32, String)> = Vec::new();
    let mut depth = 0i32;
    let mut i = 0;
    let here = |inline: &[(i32, String)]| inline.iter().map(|(_, n)| n.clone()).collect();
    while i < toks.len() {
        let prev = if i > 0 { Some(&toks[i - 1].0) } else { None };
        match &toks[i].0 {
            Tok::Punct('#') if is_punct(toks.get(i + 1), '!') => i = skip_group(&toks, i + 2),
            Tok::Punct('#') => {
                let end = skip_group(&toks, i + 1);
                i = if is_cfg_test(&toks[i..end]) {
                    skip_item(&toks, end)
                } else {
                    end
                };
            }
            Tok::Punct('{') => {
                depth += 1;
                i += 1;
            }
            Tok::Punct('}') => {
                depth -= 1;
                while inline.last().is_some_and(|(d, _)| *d > depth) {
                    inline.pop();
                }
                i += 1;
            }
            Tok::Ident(k) if k == "mod" => {
                let Some(name) = ident(toks.get(i + 1)).map(str::to_string) else {
                    i += 1;
                    continue;
                };
                if is_punct(toks.get(i + 2), ';') {
                    facts.child_files.push((here(&inline), name));
                    i += 3;
                } else if is_punct(toks.get(i + 2), '{') {
                    depth += 1;
                    inline.push((depth, name));
                    facts.inline_modules.push(here(&inline));
                    i += 3;
                } else {
                    i += 2;
                }
            }
            Tok::Ident(k) if k == "use" => {
                let back = |n: usize| i.checked_sub(n).and_then(|j| ident(toks.get(j)));
                let public = back(1) == Some("pub")
                    || (is_punct(toks.get(i.wrapping_sub(1)), ')')
                        && (back(3) == Some("pub") || back(4) == Some("pub")));
                let base = RawPath {
                    inline: here(&inline),
                    segments: Vec::new(),
                    public_use: public,
                    alias: None,
                    line: toks[i].1,
                };
                i = use_tree(&toks, i + 1, Vec::new(), &base, &mut facts.paths);
            }
            Tok::Ident(first)
                if matches!(toks.get(i + 1), Some((Tok::PathSep, _)))
                    && !matches!(prev, Some(Tok::PathSep | Tok::Punct('.'))) =>
            {
                let line = toks[i].1;
                let mut segments = vec![first.clone()];
                i += 1;
                while matches!(toks.get(i), Some((Tok::PathSep, _))) {
                    match ident(toks.get(i + 1)) {
                        Some(s) => segments.push(s.to_string()),
                        None => break,
                    }
                    i += 2;
                }
                facts.paths.push(RawPath {
                    inline: here(&inline),
                    segments,
                    public_use: false,
                    alias: None,
                    line,
                });
            }
            _ => i += 1,
        }
    }
    facts
}

/// One crate's file graph.
struct CrateGraph {
    /// Files, relative to the workspace root, in module-tree order.
    files: Vec<String>,
    /// Module path of each file.
    modules: Vec<Vec<String>>,
    /// edges[a] = {b: line in a of the first reference}.
    edges: Vec<BTreeMap<usize, usize>>,
}

/// The graphs of the library (`lib.rs`) and the binary (`main.rs`) whose files are `sources`,
/// and the files neither reaches.
fn crate_graphs(
    sources: &BTreeMap<String, String>,
    prefix: &str,
) -> (Vec<CrateGraph>, Vec<String>) {
    let graphs: Vec<CrateGraph> = ["lib.rs", "main.rs"]
        .iter()
        .filter(|r| sources.contains_key(**r))
        .map(|r| crate_graph(sources, r, prefix))
        .collect();
    let reached: BTreeSet<&String> = graphs.iter().flat_map(|g| &g.files).collect();
    let unreached = sources
        .keys()
        .map(|k| format!("{prefix}{k}"))
        .filter(|k| !reached.contains(k))
        .collect();
    (graphs, unreached)
}

/// Builds the graph of the crate whose root is `root` among `sources` (path relative to the
/// source folder → text); `prefix` is prepended to the paths in the result.
fn crate_graph(sources: &BTreeMap<String, String>, root: &str, prefix: &str) -> CrateGraph {
    let mut files = Vec::new();
    let mut modules: Vec<Vec<String>> = Vec::new();
    let mut facts = Vec::new();
    // module path → file index, inline modules included
    let mut module_file: BTreeMap<Vec<String>, usize> = BTreeMap::new();
    let mut children: BTreeMap<Vec<String>, BTreeSet<String>> = BTreeMap::new();
    let mut queue = VecDeque::from([(root.to_string(), Vec::<String>::new())]);
    while let Some((path, module)) = queue.pop_front() {
        let f = scan(&sources[&path]);
        let index = files.len();
        module_file.insert(module.clone(), index);
        for m in &f.inline_modules {
            let full = [module.clone(), m.clone()].concat();
            module_file.insert(full.clone(), index);
            if let Some((last, parent)) = full.split_last() {
                children
                    .entry(parent.to_vec())
                    .or_default()
                    .insert(last.clone());
            }
        }
        let stem = path.trim_end_matches(".rs");
        let dir = if ["lib", "main", "mod"]
            .iter()
            .any(|s| stem == *s || stem.ends_with(&format!("/{s}")))
        {
            stem.rsplit_once('/')
                .map_or(String::new(), |(d, _)| d.to_string())
        } else {
            stem.to_string()
        };
        for (inline_path, name) in &f.child_files {
            let sub = [vec![dir.clone()], inline_path.clone(), vec![name.clone()]]
                .concat()
                .into_iter()
                .filter(|s| !s.is_empty())
                .collect::<Vec<_>>()
                .join("/");
            let child = [module.clone(), inline_path.clone(), vec![name.clone()]].concat();
            children
                .entry(child[..child.len() - 1].to_vec())
                .or_default()
                .insert(name.clone());
            for candidate in [format!("{sub}.rs"), format!("{sub}/mod.rs")] {
                if sources.contains_key(&candidate) {
                    queue.push_back((candidate, child.clone()));
                    break;
                }
            }
        }
        files.push(path);
        modules.push(module);
        facts.push(f);
    }
    // re-exports: module path → name → absolute target path
    let mut reexports: BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>> = BTreeMap::new();
    let mut resolved: Vec<Vec<(Vec<String>, usize)>> = Vec::new();
    for (index, f) in facts.iter().enumerate() {
        let mut list = Vec::new();
        for p in &f.paths {
            let here = [modules[index].clone(), p.inline.clone()].concat();
            let Some(abs) = absolute(&here, &p.segments, &children) else {
                continue;
            };
            if p.public_use {
                if let Some(name) = p.alias.clone().or_else(|| abs.last().cloned()) {
                    reexports.entry(here).or_default().insert(name, abs);
                }
            } else {
                list.push((abs, p.line));
            }
        }
        resolved.push(list);
    }
    let mut edges = vec![BTreeMap::new(); files.len()];
    for (a, list) in resolved.iter().enumerate() {
        for (abs, line) in list {
            let Some(b) = target(abs, &module_file, &reexports, 0) else {
                continue;
            };
            let ancestor =
                modules[b].len() < modules[a].len() && modules[a].starts_with(&modules[b]);
            if b != a && !ancestor {
                edges[a].entry(b).or_insert(*line);
            }
        }
    }
    CrateGraph {
        files: files.iter().map(|f| format!("{prefix}{f}")).collect(),
        modules,
        edges,
    }
}

/// A path as written in module `here`, made absolute from the crate root; `None` for paths into
/// other crates, the prelude or local items.
fn absolute(
    here: &[String],
    segments: &[String],
    children: &BTreeMap<Vec<String>, BTreeSet<String>>,
) -> Option<Vec<String>> {
    let first = segments.first()?;
    match first.as_str() {
        "crate" => Some(segments[1..].to_vec()),
        "self" => Some([here, &segments[1..]].concat()),
        "super" => {
            let mut base = here.to_vec();
            let mut rest = segments;
            while rest.first().map(String::as_str) == Some("super") {
                base.pop()?;
                rest = &rest[1..];
            }
            Some([base.as_slice(), rest].concat())
        }
        name if children.get(here).is_some_and(|c| c.contains(name)) => {
            Some([here, segments].concat())
        }
        _ => None,
    }
}

/// The file an absolute path lands in, following re-exports.
fn target(
    abs: &[String],
    module_file: &BTreeMap<Vec<String>, usize>,
    reexports: &BTreeMap<Vec<String>, BTreeMap<String, Vec<String>>>,
    depth: usize,
) -> Option<usize> {
    let k = (0..=abs.len())
        .rev()
        .find(|k| module_file.contains_key(&abs[..*k]))?;
    let (module, rest) = abs.split_at(k);
    if let (Some(name), true) = (rest.first(), depth < 16) {
        if let Some(to) = reexports.get(module).and_then(|m| m.get(name)) {
            let next = [to.as_slice(), &rest[1..]].concat();
            if next != abs {
                return target(&next, module_file, reexports, depth + 1)
                    .or(module_file.get(module).copied());
            }
        }
    }
    module_file.get(module).copied()
}

/// Strongly connected components with more than one file (Tarjan).
fn circles(edges: &[BTreeMap<usize, usize>]) -> Vec<Vec<usize>> {
    struct State<'a> {
        edges: &'a [BTreeMap<usize, usize>],
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        stack: Vec<usize>,
        on_stack: Vec<bool>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(s: &mut State, v: usize) {
        s.index[v] = Some(s.next);
        s.low[v] = s.next;
        s.next += 1;
        s.stack.push(v);
        s.on_stack[v] = true;
        for &w in s.edges[v].keys() {
            match s.index[w] {
                None => {
                    visit(s, w);
                    s.low[v] = s.low[v].min(s.low[w]);
                }
                Some(iw) if s.on_stack[w] => s.low[v] = s.low[v].min(iw),
                _ => {}
            }
        }
        if Some(s.low[v]) == s.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = s.stack.pop() {
                s.on_stack[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort_unstable();
                s.out.push(comp);
            }
        }
    }
    let n = edges.len();
    let mut s = State {
        edges,
        index: vec![None; n],
        low: vec![0; n],
        stack: Vec::new(),
        on_stack: vec![false; n],
        next: 0,
        out: Vec::new(),
    };
    for v in 0..n {
        if s.index[v].is_none() {
            visit(&mut s, v);
        }
    }
    s.out
}

/// One circle through the component's first file, as "a.rs:12 → b.rs:40 → a.rs".
fn describe(g: &CrateGraph, comp: &[usize]) -> String {
    let inside: BTreeSet<usize> = comp.iter().copied().collect();
    let start = comp[0];
    let mut came_from: BTreeMap<usize, usize> = BTreeMap::new();
    let mut queue = VecDeque::from([start]);
    'search: while let Some(v) = queue.pop_front() {
        for &w in g.edges[v].keys() {
            if !inside.contains(&w) || came_from.contains_key(&w) {
                continue;
            }
            came_from.insert(w, v);
            if w == start {
                break 'search;
            }
            queue.push_back(w);
        }
    }
    let mut path = vec![start];
    let mut v = start;
    while let Some(&u) = came_from.get(&v) {
        path.push(u);
        v = u;
        if u == start {
            break;
        }
    }
    path.reverse();
    let steps: Vec<String> = path
        .windows(2)
        .map(|w| format!("{}:{}", g.files[w[0]], g.edges[w[0]][&w[1]]))
        .collect();
    format!("{} → {}", steps.join(" → "), g.files[start])
}

fn read_sources(dir: &Path) -> BTreeMap<String, String> {
    fn walk(root: &Path, dir: &Path, out: &mut BTreeMap<String, String>) {
        let mut entries: Vec<PathBuf> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
            .map(|e| e.expect("directory entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(root, &p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(root).expect("below the root");
                let text = std::fs::read_to_string(&p)
                    .unwrap_or_else(|e| panic!("cannot read {}: {e}", p.display()));
                out.insert(rel.to_string_lossy().replace('\\', "/"), text);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(dir, dir, &mut out);
    out
}

#[test]
fn no_file_imports_itself_through_others() {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut failures = Vec::new();
    let mut known_found = vec![false; KNOWN_CIRCLES.len()];
    let mut file_count = 0;
    for dir in CRATE_SOURCES {
        let sources = read_sources(&workspace.join(dir));
        let (graphs, unreached) = crate_graphs(&sources, &format!("{dir}/"));
        for f in &unreached {
            failures.push(format!("{f} is in no module tree of {dir}"));
        }
        for g in &graphs {
            file_count += g.files.len();
            for comp in circles(&g.edges) {
                let names: BTreeSet<&str> = comp.iter().map(|&i| g.files[i].as_str()).collect();
                let known = KNOWN_CIRCLES
                    .iter()
                    .position(|k| k.iter().copied().collect::<BTreeSet<_>>() == names);
                match known {
                    Some(k) => known_found[k] = true,
                    None => failures.push(format!(
                        "import circle among {}: {}",
                        names.into_iter().collect::<Vec<_>>().join(", "),
                        describe(g, &comp)
                    )),
                }
            }
        }
    }
    for (k, found) in KNOWN_CIRCLES.iter().zip(&known_found) {
        if !found {
            failures.push(format!(
                "the known circle {} is gone: remove it from KNOWN_CIRCLES",
                k.join(", ")
            ));
        }
    }
    assert!(file_count > 100, "only {file_count} files were read");
    if let Ok(prefix) = std::env::var("MODULE_GRAPH_EDGES") {
        dump_edges(workspace, &prefix);
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// Prints the edges of the files whose path starts with `prefix` (to find a circle's cause).
fn dump_edges(workspace: &Path, prefix: &str) {
    for dir in CRATE_SOURCES {
        let (graphs, _) = crate_graphs(&read_sources(&workspace.join(dir)), &format!("{dir}/"));
        for g in &graphs {
            for (a, edges) in g.edges.iter().enumerate() {
                if g.files[a].starts_with(prefix) {
                    for (b, line) in edges {
                        eprintln!("{}:{line} -> {}", g.files[a], g.files[*b]);
                    }
                }
            }
        }
    }
}

/// The library graph of a synthetic crate, and its unreached files.
fn synthetic(files: &[(&str, &str)]) -> (CrateGraph, Vec<String>) {
    let sources = files
        .iter()
        .map(|(p, s)| (p.to_string(), s.to_string()))
        .collect();
    let (mut graphs, unreached) = crate_graphs(&sources, "");
    (graphs.remove(0), unreached)
}

fn circle_names(g: &CrateGraph) -> Vec<Vec<String>> {
    circles(&g.edges)
        .iter()
        .map(|c| {
            let mut names: Vec<String> = c.iter().map(|&i| g.files[i].clone()).collect();
            names.sort();
            names
        })
        .collect()
}

#[test]
fn detector_finds_a_planted_circle() {
    let lib = "pub mod a;\npub mod b;\npub mod c;\n";
    let a = "//! a, the parent\nmod inner;\npub use inner::Thing;\npub struct Base;\n\
             pub fn f() { inner::g(); }\n";
    // the child names its parent's own item: not an edge
    let inner = "use super::Base;\npub struct Thing(Base);\npub fn g() {}\n";
    // b reaches a::inner through a's re-export, inside a brace group
    let b = "use crate::{a::Thing, c};\npub fn h(_: Thing) { c::k(); }\n";
    // "crate::b" in a string or a comment and under cfg(test) is no edge
    let c_clean = "pub fn k() { let _ = \"crate::b::h\"; } // crate::b\n\
                   #[cfg(test)]\nmod tests { use crate::b::h; }\n";
    let (g, unreached) = synthetic(&[
        ("lib.rs", lib),
        ("a.rs", a),
        ("a/inner.rs", inner),
        ("b.rs", b),
        ("c.rs", c_clean),
    ]);
    assert!(unreached.is_empty(), "{unreached:?}");
    assert_eq!(g.modules.len(), 5);
    assert!(circle_names(&g).is_empty(), "{:?}", circle_names(&g));

    // now c calls back into b, and a::inner into b through a bare `crate::` path in the code
    let c_back = "pub fn k() { crate::b::h(todo()); }\n";
    let inner_back = "use super::Base;\npub struct Thing(Base);\npub fn g() {}\n\
                      pub fn uses_b() { let _ = crate::b::h; }\n";
    let (g, _) = synthetic(&[
        ("lib.rs", lib),
        ("a.rs", a),
        ("a/inner.rs", inner_back),
        ("b.rs", b),
        ("c.rs", c_back),
    ]);
    let found = circle_names(&g);
    assert_eq!(
        found,
        vec![vec![
            "a/inner.rs".to_string(),
            "b.rs".to_string(),
            "c.rs".to_string()
        ]],
        "{found:?}"
    );
    let comp = &circles(&g.edges)[0];
    let text = describe(&g, comp);
    assert!(
        text.starts_with("b.rs:1 → ") && text.ends_with(" → b.rs"),
        "{text}"
    );

    // a file no `mod` declares is reported
    let (_, unreached) = synthetic(&[("lib.rs", "pub mod a;\n"), ("a.rs", ""), ("stray.rs", "")]);
    assert_eq!(unreached, vec!["stray.rs".to_string()]);
}

#[test]
fn lexer_drops_comments_strings_and_characters() {
    let toks = lex(
        "let s = r#\"crate::x\"#; /* crate::y /* nested */ */ let c = '\"'; 'a: loop {}\n\
                    let b = b\"crate::z\"; // crate::w\ncrate::v",
    );
    let idents: Vec<&str> = toks
        .iter()
        .filter_map(|(t, _)| match t {
            Tok::Ident(s) => Some(s.as_str()),
            _ => None,
        })
        .collect();
    assert_eq!(
        idents,
        ["let", "s", "let", "c", "a", "loop", "let", "b", "crate", "v"]
    );
    assert_eq!(toks.last().map(|t| t.1), Some(3));
}
