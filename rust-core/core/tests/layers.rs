//! The core's layers, checked on its sources (docs/architecture.md): every module refers only
//! to modules of its own layer or below, and no loop of references spans more than one folder.
//!
//! Layers, bottom to top: 1 `geometry`, `scene` and `io`'s documents; 2 `motion` and `io`'s
//! character files (which build motion's types); 3 `planner` and `policy`; 4 `sim`. A
//! reference is any `crate::a::b` path or `super::x` path outside comments (a `use`, a path in
//! code); `test_support` (the tests' helpers) and the crate root are left out.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn layer(module: &str) -> Option<u32> {
    let mut parts = module.split("::");
    let top = parts.next()?;
    let second = parts.next().unwrap_or("");
    Some(match top {
        "geometry" | "scene" => 1,
        "io" if matches!(second, "import" | "gltf_import" | "bvh" | "glb_writer") => 2,
        "io" => 1,
        "motion" => 2,
        "planner" | "policy" => 3,
        "sim" => 4,
        _ => return None,
    })
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in std::fs::read_dir(dir).unwrap() {
        let path = entry.unwrap().path();
        if path.is_dir() {
            sources(&path, out);
        } else if path.extension().is_some_and(|e| e == "rs") {
            out.push(path);
        }
    }
}

/// `motion/database.rs` -> `motion::database`; `sim/mod.rs` -> `sim`.
fn module_of(root: &Path, file: &Path) -> String {
    let rel = file.strip_prefix(root).unwrap().with_extension("");
    let mut parts: Vec<String> = rel.iter().map(|p| p.to_string_lossy().into_owned()).collect();
    if parts.last().is_some_and(|p| p == "mod") {
        parts.pop();
    }
    parts.join("::")
}

/// The longest known module that `path` (`a::b::Item`) starts with.
fn resolve(modules: &BTreeSet<String>, path: &str) -> Option<String> {
    let parts: Vec<&str> = path.split("::").collect();
    (1..=parts.len())
        .rev()
        .map(|k| parts[..k].join("::"))
        .find(|m| modules.contains(m))
}

/// Every `prefix` path in `code`, with `{a, b::c}` groups expanded.
fn paths_after(code: &str, prefix: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(at) = rest.find(prefix) {
        let before = rest[..at].chars().last();
        rest = &rest[at + prefix.len()..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue;
        }
        let end = rest
            .find(|c: char| !(c.is_alphanumeric() || c == '_' || c == ':'))
            .unwrap_or(rest.len());
        let head = rest[..end].trim_end_matches(':');
        if rest[end..].starts_with('{') && rest[..end].ends_with("::") {
            let close = rest[end..].find('}').map_or(rest.len(), |c| end + c);
            for item in rest[end + 1..close].split(',') {
                let item = item.trim().split([' ', ':']).next().unwrap_or("");
                if !item.is_empty() {
                    out.push(format!("{head}::{item}"));
                }
            }
        } else {
            out.push(head.to_string());
        }
    }
    out
}

fn references() -> (BTreeMap<String, BTreeSet<String>>, BTreeMap<String, PathBuf>) {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    sources(&root, &mut files);
    files.sort();
    let by_module: BTreeMap<String, PathBuf> =
        files.iter().map(|f| (module_of(&root, f), f.clone())).collect();
    let modules: BTreeSet<String> = by_module.keys().cloned().collect();
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    for (module, file) in &by_module {
        let text = std::fs::read_to_string(file).unwrap();
        let code: String = text
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        // `super::` from `a::b` (a file `a/b.rs` or a folder `a/b/mod.rs`) is `a`.
        let mut parent: Vec<&str> = module.split("::").collect();
        parent.pop();
        let mut targets = BTreeSet::new();
        for path in paths_after(&code, "crate::") {
            targets.extend(resolve(&modules, &path));
        }
        for path in paths_after(&code, "super::") {
            let full = parent
                .iter()
                .copied()
                .chain(path.split("::"))
                .collect::<Vec<_>>()
                .join("::");
            targets.extend(resolve(&modules, &full));
        }
        targets.retain(|t| t != module && t != "test_support" && t != "lib" && !t.is_empty());
        edges.insert(module.clone(), targets);
    }
    (edges, by_module)
}

#[test]
fn every_module_refers_only_to_its_own_layer_or_below() {
    let (edges, _) = references();
    assert!(
        edges.len() > 100,
        "the core's sources were not found ({} modules)",
        edges.len()
    );
    let mut wrong = Vec::new();
    for (from, targets) in &edges {
        let Some(lf) = layer(from) else { continue };
        for to in targets {
            if let Some(lt) = layer(to) {
                if lt > lf {
                    wrong.push(format!("{from} (layer {lf}) -> {to} (layer {lt})"));
                }
            }
        }
    }
    assert!(
        wrong.is_empty(),
        "references up the layers:\n{}",
        wrong.join("\n")
    );
}

#[test]
fn no_loop_of_references_spans_more_than_one_folder() {
    let (edges, files) = references();
    // Tarjan's strongly connected components, iteratively over the sorted modules.
    let names: Vec<&String> = edges.keys().collect();
    let index_of: BTreeMap<&String, usize> = names.iter().enumerate().map(|(i, n)| (*n, i)).collect();
    let n = names.len();
    let (mut index, mut low, mut on_stack) = (vec![usize::MAX; n], vec![0; n], vec![false; n]);
    let (mut stack, mut next, mut loops) = (Vec::new(), 0, Vec::new());
    let succ = |v: usize| -> Vec<usize> {
        edges[names[v]]
            .iter()
            .filter_map(|t| index_of.get(t).copied())
            .collect()
    };
    for start in 0..n {
        if index[start] != usize::MAX {
            continue;
        }
        let mut work = vec![(start, 0usize)];
        while let Some(&mut (v, ref mut k)) = work.last_mut() {
            if *k == 0 {
                index[v] = next;
                low[v] = next;
                next += 1;
                stack.push(v);
                on_stack[v] = true;
            }
            let s = succ(v);
            if *k < s.len() {
                let w = s[*k];
                *k += 1;
                if index[w] == usize::MAX {
                    work.push((w, 0));
                } else if on_stack[w] {
                    low[v] = low[v].min(index[w]);
                }
                continue;
            }
            work.pop();
            if let Some(&(u, _)) = work.last() {
                low[u] = low[u].min(low[v]);
            }
            if low[v] == index[v] {
                let mut component = Vec::new();
                while let Some(w) = stack.pop() {
                    on_stack[w] = false;
                    component.push(names[w].clone());
                    if w == v {
                        break;
                    }
                }
                let folders: BTreeSet<_> = component
                    .iter()
                    .map(|m| files[m].parent().unwrap().to_path_buf())
                    .collect();
                if folders.len() > 1 {
                    component.sort();
                    loops.push(component.join(" <-> "));
                }
            }
        }
    }
    assert!(loops.is_empty(), "loops across folders:\n{}", loops.join("\n"));
}
