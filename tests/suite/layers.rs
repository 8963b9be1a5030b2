//! The source files depend on each other one way: no file of `src/` or `reference/src/` reaches
//! itself through the files it uses, and each top-level module uses only the layers below it
//! (docs/architecture.md).
//!
//! The graph is read from the source text, without compiling it: the crate roots' `mod`
//! declarations give the module tree and the file of each module (`foo.rs` beside `foo/`, or
//! `foo/mod.rs`), and every path that starts with `crate::`, `super::`, `self::`, a child
//! module's name or one of the workspace's crate names (in `use` trees and in code) makes its
//! file depend on the file that defines the longest module that the path names. An item used
//! through a re-export depends on the file that re-exports it; that file in turn depends on the
//! item's own file. Comments and string literals are skipped.

use std::collections::{BTreeMap, BTreeSet, VecDeque};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// The workspace's crates: the name their paths use, and the root file, relative to the
/// workspace root. The library's `reference` is `pub use artrender_reference as reference`.
const CRATES: [(&str, &str); 3] = [
    ("artrender_reference", "reference/src/lib.rs"),
    ("artrender", "src/lib.rs"),
    ("main", "src/main.rs"),
];

/// Module paths that are another name of a module: the library's re-export of the reference.
const ALIASES: [(&[&str], &[&str]); 1] = [(&["artrender", "reference"], &["artrender_reference"])];

/// The folders whose every `.rs` file must be a module of one of [`CRATES`].
const SOURCE_DIRS: [&str; 2] = ["src", "reference/src"];

/// The layers, bottom first: a file of a layer may use its own layer's files and those of the
/// layers below it, never those above. A layer is a list of top-level modules; the library's
/// root `src/lib.rs` and the binary `src/main.rs` (the crate named `main` here) belong to no
/// layer and may use every module.
const LAYERS: [(&str, &[&str]); 11] = [
    ("reference crate", &["artrender_reference"]),
    ("error, files", &["artrender::error", "artrender::files"]),
    ("assets", &["artrender::assets"]),
    ("gpu", &["artrender::gpu"]),
    ("stages", &["artrender::stages"]),
    ("glsl", &["artrender::glsl"]),
    ("harness", &["artrender::harness"]),
    (
        "checks, summary, report",
        &[
            "artrender::checks",
            "artrender::summary",
            "artrender::report",
        ],
    ),
    ("verify", &["artrender::verify", "artrender::verify_webgl"]),
    ("grade", &["artrender::grade"]),
    ("viewer", &["artrender::viewer"]),
];

/// A lexical token of Rust source, with its line.
#[derive(Debug, Clone, PartialEq)]
struct Token {
    text: String,
    line: usize,
}

/// Splits Rust source into identifiers (keywords included), `::` and single punctuation
/// characters; comments, string, byte-string, raw-string and character literals, lifetimes and
/// numbers give no token.
fn tokens(src: &str) -> Vec<Token> {
    let c: Vec<char> = src.chars().collect();
    let mut out = Vec::new();
    let mut line = 1;
    let mut i = 0;
    let at = |i: usize| c.get(i).copied().unwrap_or('\0');
    // Skips a quoted literal whose opening quote is at `i`; returns the index after it.
    let skip_quoted = |mut i: usize, quote: char, line: &mut usize| {
        i += 1;
        while i < c.len() && c[i] != quote {
            if c[i] == '\\' {
                i += 1;
            }
            if at(i) == '\n' {
                *line += 1;
            }
            i += 1;
        }
        i + 1
    };
    while i < c.len() {
        let ch = c[i];
        if ch == '\n' {
            line += 1;
            i += 1;
        } else if ch.is_whitespace() {
            i += 1;
        } else if ch == '/' && at(i + 1) == '/' {
            while i < c.len() && c[i] != '\n' {
                i += 1;
            }
        } else if ch == '/' && at(i + 1) == '*' {
            let mut depth = 0;
            loop {
                if i >= c.len() {
                    break;
                } else if c[i] == '/' && at(i + 1) == '*' {
                    depth += 1;
                    i += 2;
                } else if c[i] == '*' && at(i + 1) == '/' {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if c[i] == '\n' {
                        line += 1;
                    }
                    i += 1;
                }
            }
        } else if ch == '"' {
            i = skip_quoted(i, '"', &mut line);
        } else if ch == '\'' {
            if at(i + 1) == '\\' || at(i + 2) == '\'' {
                i = skip_quoted(i, '\'', &mut line);
            } else {
                // A lifetime or label: its name is no path.
                i += 1;
                while at(i).is_alphanumeric() || at(i) == '_' {
                    i += 1;
                }
            }
        } else if ch.is_ascii_digit() {
            while at(i).is_alphanumeric() || at(i) == '_' {
                i += 1;
            }
        } else if ch.is_alphabetic() || ch == '_' {
            // A raw string r"…", r#"…"#, br"…" or a byte string b"…", b'…'.
            let mut j = i;
            if ch == 'b' || ch == 'c' {
                j += 1;
            }
            if at(j) == 'r' && (at(j + 1) == '"' || at(j + 1) == '#') {
                let mut hashes = 0;
                let mut k = j + 1;
                while at(k) == '#' {
                    hashes += 1;
                    k += 1;
                }
                if at(k) == '"' {
                    k += 1;
                    loop {
                        if k >= c.len() {
                            break;
                        }
                        if c[k] == '"' && (1..=hashes).all(|h| at(k + h) == '#') {
                            k += 1 + hashes;
                            break;
                        }
                        if c[k] == '\n' {
                            line += 1;
                        }
                        k += 1;
                    }
                    i = k;
                    continue;
                }
                // `r#ident`: a raw identifier.
                i = k;
                continue;
            }
            if j > i && (at(j) == '"' || at(j) == '\'') {
                i = skip_quoted(j, at(j), &mut line);
                continue;
            }
            let start = i;
            while at(i).is_alphanumeric() || at(i) == '_' {
                i += 1;
            }
            out.push(Token {
                text: c[start..i].iter().collect(),
                line,
            });
        } else if ch == ':' && at(i + 1) == ':' {
            out.push(Token {
                text: "::".into(),
                line,
            });
            i += 2;
        } else {
            out.push(Token {
                text: ch.to_string(),
                line,
            });
            i += 1;
        }
    }
    out
}

fn is_ident(t: &str) -> bool {
    t.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
}

/// What one file declares and names, before the module tree is known.
#[derive(Debug, Default)]
struct Scan {
    /// `mod` declarations: the inline modules around it, its name, and whether it has a body.
    mods: Vec<(Vec<String>, String, bool)>,
    /// Paths: line, the inline modules around it, and its segments.
    paths: Vec<(usize, Vec<String>, Vec<String>)>,
}

/// Expands a `use` tree that starts at `t[*i]` under `prefix` into full paths; leaves `*i` on the
/// token after the tree.
fn use_tree(t: &[Token], i: &mut usize, prefix: &[String], out: &mut Vec<Vec<String>>) {
    let mut path = prefix.to_vec();
    if t.get(*i).is_some_and(|x| x.text == "::") {
        *i += 1;
    }
    loop {
        let Some(tok) = t.get(*i) else { return };
        if tok.text == "{" {
            *i += 1;
            while t.get(*i).is_some_and(|x| x.text != "}") {
                use_tree(t, i, &path, out);
                if t.get(*i).is_some_and(|x| x.text == ",") {
                    *i += 1;
                }
            }
            *i += 1;
            return;
        } else if tok.text == "*" {
            *i += 1;
            out.push(path);
            return;
        } else if is_ident(&tok.text) {
            // `self` in a group names the group's own path.
            if tok.text != "self" || path.is_empty() {
                path.push(tok.text.clone());
            }
            *i += 1;
            if t.get(*i).is_some_and(|x| x.text == "::") {
                *i += 1;
                continue;
            }
            if t.get(*i).is_some_and(|x| x.text == "as") {
                *i += 2;
            }
            out.push(path);
            return;
        } else {
            return;
        }
    }
}

/// Finds the `mod` declarations and the paths of one file's source.
fn scan(src: &str) -> Scan {
    let t = tokens(src);
    let mut scan = Scan::default();
    // The inline modules open at this point, each with the brace depth inside its body.
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0;
    let names = |inline: &[(String, usize)]| inline.iter().map(|m| m.0.clone()).collect();
    let mut i = 0;
    while i < t.len() {
        let text = t[i].text.as_str();
        let prev = if i > 0 { t[i - 1].text.as_str() } else { "" };
        match text {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if inline.last().is_some_and(|m| m.1 > depth) {
                    inline.pop();
                }
            }
            "mod" if t.get(i + 1).is_some_and(|x| is_ident(&x.text)) => {
                let name = t[i + 1].text.clone();
                let body = t.get(i + 2).is_some_and(|x| x.text == "{");
                scan.mods.push((names(&inline), name.clone(), body));
                if body {
                    depth += 1;
                    inline.push((name, depth));
                    i += 3;
                    continue;
                }
            }
            "use" if prev != "::" => {
                let line = t[i].line;
                i += 1;
                let mut paths = Vec::new();
                use_tree(&t, &mut i, &[], &mut paths);
                for p in paths {
                    scan.paths.push((line, names(&inline), p));
                }
                continue;
            }
            _ if is_ident(text)
                && prev != "::"
                && prev != "."
                && t.get(i + 1).is_some_and(|x| x.text == "::") =>
            {
                let line = t[i].line;
                let mut path = vec![text.to_string()];
                i += 1;
                while t.get(i).is_some_and(|x| x.text == "::")
                    && t.get(i + 1).is_some_and(|x| is_ident(&x.text))
                {
                    path.push(t[i + 1].text.clone());
                    i += 2;
                }
                scan.paths.push((line, names(&inline), path));
                continue;
            }
            _ => {}
        }
        i += 1;
    }
    scan
}

/// The file-level dependency graph of a set of crates.
#[derive(Debug, Default)]
struct Graph {
    /// Files by path relative to the workspace root, as `/`-separated text.
    files: Vec<String>,
    /// Each file's module path (crate name first) for the module it is the file of.
    module_of: Vec<Vec<String>>,
    /// `from → to → (line, path)`: the first place where `from` names a module of `to`.
    edges: BTreeMap<usize, BTreeMap<usize, (usize, String)>>,
}

/// Whether `file` holds its module's children in its own folder (a crate root or `mod.rs`).
fn owns_folder(file: &str) -> bool {
    file.ends_with("/mod.rs") || file.ends_with("/lib.rs") || file.ends_with("/main.rs")
}

/// The folder of `file`'s child modules: `a/` for `a/mod.rs` and `a/lib.rs`, `a/b/` for `a/b.rs`.
fn child_folder(file: &str) -> String {
    let dir = file.rsplit_once('/').map(|(d, _)| d).unwrap_or("");
    if owns_folder(file) {
        dir.to_string()
    } else {
        let stem = file.trim_end_matches(".rs");
        stem.to_string()
    }
}

impl Graph {
    /// Builds the graph of `crates` (name, root file) from `sources` (file → text). Fails when a
    /// `mod` declaration has no file or two, or when a source file is no module.
    fn build(crates: &[(&str, &str)], sources: &BTreeMap<String, String>) -> Result<Graph, String> {
        let mut g = Graph::default();
        let mut modules: BTreeMap<Vec<String>, usize> = BTreeMap::new();
        let mut scans: Vec<Scan> = Vec::new();
        // The module tree, crate by crate, from the roots' `mod` declarations.
        let mut queue: VecDeque<(String, Vec<String>)> = crates
            .iter()
            .map(|(name, root)| (root.to_string(), vec![name.to_string()]))
            .collect();
        while let Some((file, module)) = queue.pop_front() {
            let src = sources
                .get(&file)
                .ok_or_else(|| format!("{file}: no such source file"))?;
            let id = g.files.len();
            g.files.push(file.clone());
            g.module_of.push(module.clone());
            modules.insert(module.clone(), id);
            let s = scan(src);
            for (inline, name, body) in &s.mods {
                let mut m = module.clone();
                m.extend(inline.iter().cloned());
                m.push(name.clone());
                if *body {
                    modules.insert(m, id);
                    continue;
                }
                let mut dir = child_folder(&file);
                for part in inline {
                    dir = format!("{dir}/{part}");
                }
                let flat = format!("{dir}/{name}.rs");
                let nested = format!("{dir}/{name}/mod.rs");
                let child = match (sources.contains_key(&flat), sources.contains_key(&nested)) {
                    (true, false) => flat,
                    (false, true) => nested,
                    (true, true) => {
                        return Err(format!("{file}: `mod {name}` is both {flat} and {nested}"))
                    }
                    (false, false) => {
                        return Err(format!(
                            "{file}: `mod {name}` has no file {flat} or {nested}"
                        ))
                    }
                };
                queue.push_back((child, m));
            }
            scans.push(s);
        }
        let unreached: Vec<&String> = sources.keys().filter(|f| !g.files.contains(f)).collect();
        if !unreached.is_empty() {
            return Err(format!(
                "files that are no module of the crates: {unreached:?}"
            ));
        }
        let crate_names: Vec<&str> = crates.iter().map(|c| c.0).collect();
        for (from, s) in scans.iter().enumerate() {
            let own = &g.module_of[from];
            for (line, inline, path) in &s.paths {
                let mut here = own.clone();
                here.extend(inline.iter().cloned());
                let Some(full) = resolve(&here, path, &crate_names, &modules) else {
                    continue;
                };
                let full = alias(full);
                let to = (1..=full.len()).rev().find_map(|n| modules.get(&full[..n]));
                if let Some(&to) = to {
                    if to != from {
                        g.edges
                            .entry(from)
                            .or_default()
                            .entry(to)
                            .or_insert((*line, path.join("::")));
                    }
                }
            }
        }
        Ok(g)
    }

    /// A graph of made-up files and edges, for the tests of the graph code.
    fn from_edges(edges: &[(&str, &str)]) -> Graph {
        let mut g = Graph::default();
        let id = |g: &mut Graph, f: &str| match g.files.iter().position(|x| x == f) {
            Some(i) => i,
            None => {
                g.files.push(f.to_string());
                g.module_of.push(vec![f.to_string()]);
                g.files.len() - 1
            }
        };
        for (a, b) in edges {
            let (a, b) = (id(&mut g, a), id(&mut g, b));
            g.edges.entry(a).or_default().insert(b, (0, String::new()));
        }
        g
    }

    fn out(&self, n: usize) -> impl Iterator<Item = usize> + '_ {
        self.edges
            .get(&n)
            .into_iter()
            .flat_map(|m| m.keys().copied())
    }

    /// The strongly connected components of more than one file (Tarjan's algorithm).
    fn loops(&self) -> Vec<Vec<usize>> {
        struct T<'a> {
            g: &'a Graph,
            index: Vec<Option<usize>>,
            low: Vec<usize>,
            on: Vec<bool>,
            stack: Vec<usize>,
            next: usize,
            found: Vec<Vec<usize>>,
        }
        fn visit(t: &mut T, v: usize) {
            t.index[v] = Some(t.next);
            t.low[v] = t.next;
            t.next += 1;
            t.stack.push(v);
            t.on[v] = true;
            for w in t.g.out(v).collect::<Vec<_>>() {
                match t.index[w] {
                    None => {
                        visit(t, w);
                        t.low[v] = t.low[v].min(t.low[w]);
                    }
                    Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                    Some(_) => {}
                }
            }
            if Some(t.low[v]) == t.index[v] {
                let mut scc = Vec::new();
                loop {
                    let w = t.stack.pop().expect("on the stack");
                    t.on[w] = false;
                    scc.push(w);
                    if w == v {
                        break;
                    }
                }
                if scc.len() > 1 {
                    scc.sort_by(|a, b| t.g.files[*a].cmp(&t.g.files[*b]));
                    t.found.push(scc);
                }
            }
        }
        let n = self.files.len();
        let mut t = T {
            g: self,
            index: vec![None; n],
            low: vec![0; n],
            on: vec![false; n],
            stack: Vec::new(),
            next: 0,
            found: Vec::new(),
        };
        for v in 0..n {
            if t.index[v].is_none() {
                visit(&mut t, v);
            }
        }
        t.found
            .sort_by(|a, b| self.files[a[0]].cmp(&self.files[b[0]]));
        t.found
    }

    /// A shortest loop through the first file of a component, first file repeated at the end.
    fn cycle(&self, scc: &[usize]) -> Vec<usize> {
        let start = scc[0];
        let mut before: BTreeMap<usize, usize> = BTreeMap::new();
        let mut queue = VecDeque::from([start]);
        while let Some(v) = queue.pop_front() {
            for w in self.out(v) {
                if !scc.contains(&w) {
                    continue;
                }
                if w == start {
                    let mut path = vec![start, v];
                    let mut x = v;
                    while x != start {
                        x = before[&x];
                        path.push(x);
                    }
                    path.reverse();
                    return path;
                }
                if let std::collections::btree_map::Entry::Vacant(e) = before.entry(w) {
                    e.insert(v);
                    queue.push_back(w);
                }
            }
        }
        unreachable!("a strongly connected component has a loop through each of its files")
    }

    /// Says each loop: its files in order, with the line of each step, and the component's
    /// other files. Empty when there is none.
    fn describe_loops(&self) -> String {
        let mut text = String::new();
        for scc in self.loops() {
            let cycle = self.cycle(&scc);
            let names: Vec<&str> = cycle.iter().map(|&f| self.files[f].as_str()).collect();
            writeln!(text, "loop: {}", names.join(" → ")).unwrap();
            for step in cycle.windows(2) {
                let (line, path) = &self.edges[&step[0]][&step[1]];
                writeln!(text, "  {}:{line} uses {path}", self.files[step[0]]).unwrap();
            }
            let rest: Vec<&str> = scc
                .iter()
                .filter(|f| !cycle.contains(f))
                .map(|&f| self.files[f].as_str())
                .collect();
            if !rest.is_empty() {
                writeln!(text, "  and in the same knot: {}", rest.join(", ")).unwrap();
            }
        }
        text
    }

    /// The layer of a file: the index in `layers` of the module it belongs to, if any.
    fn layer(&self, f: usize, layers: &[(&str, &[&str])]) -> Option<usize> {
        let m = self.module_of[f].join("::");
        layers.iter().position(|(_, mods)| {
            mods.iter()
                .any(|l| m == *l || m.starts_with(&format!("{l}::")))
        })
    }

    /// Says each use of a file of a higher layer. Empty when there is none.
    fn describe_climbs(&self, layers: &[(&str, &[&str])]) -> String {
        let mut text = String::new();
        for (&from, tos) in &self.edges {
            for (&to, (line, path)) in tos {
                if let (Some(a), Some(b)) = (self.layer(from, layers), self.layer(to, layers)) {
                    if b > a {
                        writeln!(
                            text,
                            "{}:{line} ({}) uses {path} of {} ({}), a higher layer",
                            self.files[from], layers[a].0, self.files[to], layers[b].0
                        )
                        .unwrap();
                    }
                }
            }
        }
        text
    }
}

/// The absolute module path that `path`, named in module `here`, starts from, joined to the
/// rest of it; `None` when it starts at no module of the workspace (std, an outside crate, an
/// item, a variable).
fn resolve(
    here: &[String],
    path: &[String],
    crates: &[&str],
    modules: &BTreeMap<Vec<String>, usize>,
) -> Option<Vec<String>> {
    let first = path.first()?;
    let (mut base, rest) = match first.as_str() {
        "crate" => (vec![here[0].clone()], &path[1..]),
        "self" => (here.to_vec(), &path[1..]),
        "super" => {
            let mut base = here.to_vec();
            let mut n = 0;
            while path.get(n).is_some_and(|s| s == "super") {
                base.pop()?;
                n += 1;
            }
            (base, &path[n..])
        }
        name if crates.contains(&name) && name != here[0] => (vec![name.to_string()], &path[1..]),
        name => {
            let mut child = here.to_vec();
            child.push(name.to_string());
            if !modules.contains_key(&child) {
                return None;
            }
            (here.to_vec(), path)
        }
    };
    base.extend(rest.iter().cloned());
    Some(base)
}

/// `path` with an aliased module's prefix replaced by the module it names.
fn alias(path: Vec<String>) -> Vec<String> {
    for (from, to) in ALIASES {
        if path.len() >= from.len() && path.iter().zip(from).all(|(a, b)| a == b) {
            let mut p: Vec<String> = to.iter().map(|s| s.to_string()).collect();
            p.extend(path[from.len()..].iter().cloned());
            return p;
        }
    }
    path
}

/// Every `.rs` file under `dir` (relative to `root`), by its `/`-separated relative path.
fn read_sources(root: &Path, dir: &str, out: &mut BTreeMap<String, String>) {
    let mut stack = vec![PathBuf::from(dir)];
    while let Some(rel) = stack.pop() {
        for entry in std::fs::read_dir(root.join(&rel)).expect("source folder") {
            let entry = entry.expect("folder entry");
            let name = rel.join(entry.file_name());
            if entry.file_type().expect("file type").is_dir() {
                stack.push(name);
            } else if name.extension().is_some_and(|e| e == "rs") {
                let text = std::fs::read_to_string(root.join(&name)).expect("source file");
                out.insert(name.to_string_lossy().replace('\\', "/"), text);
            }
        }
    }
}

fn workspace() -> Graph {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut sources = BTreeMap::new();
    for dir in SOURCE_DIRS {
        read_sources(root, dir, &mut sources);
    }
    Graph::build(&CRATES, &sources).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn no_file_reaches_itself() {
    let g = workspace();
    let loops = g.describe_loops();
    assert!(
        loops.is_empty(),
        "files that import each other in a loop:\n{loops}"
    );
}

#[test]
fn no_file_uses_a_higher_layer() {
    let g = workspace();
    let climbs = g.describe_climbs(&LAYERS);
    assert!(
        climbs.is_empty(),
        "uses against the layers of docs/architecture.md:\n{climbs}"
    );
}

/// Every layer names modules that exist, so that a renamed module does not leave its files
/// outside every layer unnoticed.
#[test]
fn every_layer_names_a_module() {
    let g = workspace();
    for (name, mods) in LAYERS {
        for m in mods {
            assert!(
                g.module_of.iter().any(|x| x.join("::") == *m),
                "layer {name}: no module {m}"
            );
        }
    }
    let top: BTreeSet<String> = g
        .module_of
        .iter()
        .filter(|m| m.len() == 2 && m[0] == "artrender")
        .map(|m| m.join("::"))
        .collect();
    let layered: BTreeSet<String> = LAYERS
        .iter()
        .flat_map(|(_, mods)| mods.iter().map(|m| m.to_string()))
        .collect();
    let missing: Vec<&String> = top.difference(&layered).collect();
    assert!(
        missing.is_empty(),
        "top-level modules in no layer: {missing:?}"
    );
}

#[test]
fn a_made_up_loop_is_found_and_named() {
    let g = Graph::from_edges(&[
        ("a", "b"),
        ("b", "c"),
        ("c", "a"),
        ("c", "d"),
        ("d", "e"),
        ("e", "d"),
        ("f", "a"),
    ]);
    let loops: Vec<Vec<&str>> = g
        .loops()
        .iter()
        .map(|scc| scc.iter().map(|&f| g.files[f].as_str()).collect())
        .collect();
    assert_eq!(loops, [vec!["a", "b", "c"], vec!["d", "e"]]);
    let text = g.describe_loops();
    assert!(text.contains("loop: a → b → c → a"), "{text}");
    assert!(text.contains("loop: d → e → d"), "{text}");
}

#[test]
fn a_made_up_chain_has_no_loop() {
    let g = Graph::from_edges(&[("a", "b"), ("b", "c"), ("a", "c"), ("d", "c")]);
    assert!(g.loops().is_empty());
    assert_eq!(g.describe_loops(), "");
}

/// The module layouts `foo.rs` beside `foo/` and `foo/mod.rs`, `super::`, `self::`, child names,
/// use trees, inline test modules and comments, on a made-up crate with one loop.
#[test]
fn a_made_up_crate_is_read_file_by_file() {
    let sources: BTreeMap<String, String> = [
        (
            "x/lib.rs",
            "pub mod a;\nmod b;\n/// crate::b::never is a comment\npub use a::Thing;\n",
        ),
        (
            "x/a/mod.rs",
            "mod inner;\npub struct Thing;\nfn f() { self::inner::g(); }\n",
        ),
        (
            "x/a/inner.rs",
            "use crate::{b::{self, Other}, a::Thing as T};\npub fn g() {}\n",
        ),
        (
            "x/b.rs",
            "mod deep;\npub struct Other;\n#[cfg(test)]\nmod tests {\n    use super::*;\n    \
             fn t() { let _ = \"crate::a::Thing\"; }\n}\n",
        ),
        (
            "x/b/deep.rs",
            "pub fn h() -> super::super::a::Thing { crate::a::Thing }\n",
        ),
    ]
    .into_iter()
    .map(|(a, b)| (a.to_string(), b.to_string()))
    .collect();
    let g = Graph::build(&[("x", "x/lib.rs")], &sources).unwrap();
    let files = &g.files;
    let edges: BTreeSet<(&str, &str)> = g
        .edges
        .iter()
        .flat_map(|(a, tos)| {
            tos.keys()
                .map(move |b| (files[*a].as_str(), files[*b].as_str()))
        })
        .collect();
    let want: BTreeSet<(&str, &str)> = [
        ("x/lib.rs", "x/a/mod.rs"),
        ("x/a/mod.rs", "x/a/inner.rs"),
        ("x/a/inner.rs", "x/b.rs"),
        ("x/a/inner.rs", "x/a/mod.rs"),
        ("x/b/deep.rs", "x/a/mod.rs"),
    ]
    .into_iter()
    .collect();
    assert_eq!(edges, want);
    let text = g.describe_loops();
    assert!(
        text.contains("loop: x/a/inner.rs → x/a/mod.rs → x/a/inner.rs"),
        "{text}"
    );
    assert!(text.contains("x/a/mod.rs:3 uses self::inner::g"), "{text}");

    let mut orphan = sources.clone();
    orphan.insert("x/c.rs".into(), String::new());
    let err = Graph::build(&[("x", "x/lib.rs")], &orphan).unwrap_err();
    assert!(err.contains("x/c.rs"), "{err}");
    let mut both = sources;
    both.insert("x/b/mod.rs".into(), String::new());
    let err = Graph::build(&[("x", "x/lib.rs")], &both).unwrap_err();
    assert!(err.contains("both"), "{err}");
}
