//! The crate's modules must not import each other in a loop: at every folder level, the
//! modules under one folder form a graph without cycles, so each one can be read knowing only
//! what it imports. The graph is read from the code's own paths (`use crate::…`,
//! `crate::a::b` in expressions, `super::…`); a module using its own folder's items (or the
//! folder using its children) is not an arrow, and test code is left out.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// A module path, e.g. `["results", "staging"]`; the crate root is empty.
type Module = Vec<String>;

/// The module a source file defines, from its path relative to `src/`.
fn module_of(rel: &Path) -> Module {
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    let file = parts.pop().unwrap_or_default();
    let stem = file.strip_suffix(".rs").unwrap_or(&file);
    if !matches!(stem, "mod" | "lib" | "main") {
        parts.push(stem.to_string());
    }
    parts
}

/// The code of a file without its comments and its `#[cfg(test)]` modules.
fn code_of(text: &str) -> String {
    let mut out = String::new();
    let mut lines = text.lines().peekable();
    while let Some(line) = lines.next() {
        let t = line.trim_start();
        if t.starts_with("#[cfg(test)]") && lines.peek().is_some_and(|n| n.trim_start().starts_with("mod ")) {
            break;
        }
        if !t.starts_with("//") {
            out.push_str(line.split(" //").next().unwrap_or(line));
            out.push('\n');
        }
    }
    out
}

/// Every path the code names from `crate::`, `super::` or `self::`, as module segments
/// resolved against `module` (the file's module); groups `a::{b, c::d}` give one path each.
fn paths_in(code: &str, module: &Module) -> Vec<Vec<String>> {
    let mut out = Vec::new();
    let bytes = code.as_bytes();
    for (start, _) in code.match_indices("::") {
        // The path's first segment ends at `start`; find where it begins.
        let mut b = start;
        while b > 0 && (bytes[b - 1].is_ascii_alphanumeric() || bytes[b - 1] == b'_') {
            b -= 1;
        }
        if b > 0 && (bytes[b - 1] == b':' || bytes[b - 1].is_ascii_alphanumeric()) {
            continue; // not the first segment of a path
        }
        let base: Module = match &code[b..start] {
            "crate" => Vec::new(),
            "super" => module[..module.len().saturating_sub(1)].to_vec(),
            "self" => module.clone(),
            _ => continue,
        };
        let rest = &code[start + 2..];
        let end = rest.find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':')).unwrap_or(rest.len());
        let mut prefix = base;
        for seg in rest[..end].split("::").filter(|s| !s.is_empty()) {
            match seg {
                "super" => _ = prefix.pop(),
                _ => prefix.push(seg.to_string()),
            }
        }
        if rest[end..].starts_with('{') {
            let group = &rest[end + 1..rest[end..].find('}').map_or(rest.len(), |k| end + k)];
            for item in group.split(',') {
                let mut p = prefix.clone();
                p.extend(item.trim().split("::").map(str::trim).filter(|s| !s.is_empty() && *s != "self").map(String::from));
                out.push(p);
            }
        } else {
            out.push(prefix);
        }
    }
    out
}

/// The longest prefix of `path` that is one of `modules`.
fn resolve(path: &[String], modules: &BTreeSet<Module>) -> Module {
    (0..=path.len()).rev().map(|n| path[..n].to_vec()).find(|p| modules.contains(p)).unwrap_or_default()
}

/// The import arrows between the modules of `files` ((path relative to `src/`, text)).
fn arrows(files: &[(std::path::PathBuf, String)]) -> BTreeMap<Module, BTreeSet<Module>> {
    let modules: BTreeSet<Module> = files.iter().map(|(p, _)| module_of(p)).collect();
    let mut graph: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (rel, text) in files {
        let from = module_of(rel);
        for path in paths_in(&code_of(text), &from) {
            let to = resolve(&path, &modules);
            if to != from {
                graph.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    graph
}

/// A cycle among the modules collapsed to their first `depth` segments (arrows between a
/// module and its own ancestors left out), if there is one.
fn cycle_at(graph: &BTreeMap<Module, BTreeSet<Module>>, depth: usize) -> Option<Vec<Module>> {
    let cut = |m: &Module| m[..m.len().min(depth)].to_vec();
    let mut collapsed: BTreeMap<Module, BTreeSet<Module>> = BTreeMap::new();
    for (from, tos) in graph {
        for to in tos {
            let (a, b) = (cut(from), cut(to));
            if !a.starts_with(&b) && !b.starts_with(&a) {
                collapsed.entry(a).or_default().insert(b);
            }
        }
    }
    // Depth-first search; `stack` is the current path.
    fn visit(
        node: &Module,
        g: &BTreeMap<Module, BTreeSet<Module>>,
        done: &mut BTreeSet<Module>,
        stack: &mut Vec<Module>,
    ) -> Option<Vec<Module>> {
        if let Some(k) = stack.iter().position(|m| m == node) {
            let mut c = stack[k..].to_vec();
            c.push(node.clone());
            return Some(c);
        }
        if !done.insert(node.clone()) {
            return None;
        }
        stack.push(node.clone());
        for next in g.get(node).into_iter().flatten() {
            if let Some(c) = visit(next, g, done, stack) {
                return Some(c);
            }
        }
        stack.pop();
        None
    }
    let mut done = BTreeSet::new();
    collapsed.keys().find_map(|n| visit(n, &collapsed, &mut done, &mut Vec::new()))
}

/// The first cycle at any folder level, written `a -> b -> a`.
fn first_cycle(files: &[(std::path::PathBuf, String)]) -> Option<String> {
    let graph = arrows(files);
    let deepest = files.iter().map(|(p, _)| module_of(p).len()).max().unwrap_or(0);
    (1..=deepest)
        .find_map(|d| cycle_at(&graph, d))
        .map(|c| c.iter().map(|m| if m.is_empty() { "crate".into() } else { m.join("::") }).collect::<Vec<_>>().join(" -> "))
}

/// The crate's source files (relative path, text), without test-only files.
fn sources(root: &Path) -> Vec<(std::path::PathBuf, String)> {
    let mut out = Vec::new();
    let mut dirs = vec![root.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap_or_else(|e| panic!("reading {}: {e}", dir.display())) {
            let path = entry.expect("directory entry").path();
            if path.is_dir() {
                dirs.push(path);
            } else if path.extension().is_some_and(|e| e == "rs") && !path.ends_with("tests.rs") && !path.ends_with("module_graph.rs") {
                let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("reading {}: {e}", path.display()));
                out.push((path.strip_prefix(root).expect("under src").to_path_buf(), text));
            }
        }
    }
    out
}

#[test]
fn harness_modules_import_each_other_without_cycles() {
    let files = sources(&Path::new(env!("CARGO_MANIFEST_DIR")).join("src"));
    assert!(files.len() > 50, "read only {} files", files.len());
    let graph = arrows(&files);
    // The reader sees the pipeline's arrows (a broken reader would see none and pass).
    let m = |s: &str| s.split("::").map(String::from).collect::<Module>();
    assert!(graph[&m("execute")].contains(&m("results::staging")), "{graph:?}");
    assert!(graph[&m("results::merge")].contains(&m("results::shard")), "{graph:?}");
    if let Some(c) = first_cycle(&files) {
        panic!("harness modules import each other in a loop: {c}");
    }
}

#[test]
fn a_cycle_is_found_at_file_and_folder_level() {
    let f = |p: &str, t: &str| (std::path::PathBuf::from(p), t.to_string());
    let files = [
        f("lib.rs", "pub mod a;\npub mod b;\n"),
        f("a/mod.rs", "pub mod x;\nuse self::x::X;\n"),
        f("a/x.rs", "use super::super::b::y::Y;\n// use crate::nothing::Here;\n"),
        f("b/mod.rs", "pub mod y;\n"),
        f("b/y.rs", "pub struct Y;\nfn f() { crate::a::x::g(); }\n#[cfg(test)]\nmod tests {\n    use crate::a::Z;\n}\n"),
    ];
    assert_eq!(first_cycle(&files).as_deref(), Some("a -> b -> a"));
    // Without b's call back into a there is none; a module using its folder's items is fine.
    let mut acyclic = files.clone();
    acyclic[4] = f("b/y.rs", "use super::{Y, Z};\n");
    assert_eq!(first_cycle(&acyclic), None);
    let grouped = [f("lib.rs", ""), f("a.rs", "use crate::{b::B, c};\n"), f("b.rs", ""), f("c.rs", "use crate::a::A;\n")];
    assert_eq!(first_cycle(&grouped).as_deref(), Some("a -> c -> a"));
}
