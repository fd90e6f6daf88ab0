//! The crate's layers (`docs/ARCHITECTURE.md`, "Layers and code layout"): every `crate::NAME`
//! path in `crates/seafrost/src` is an import edge from the file's top-level module to `NAME`.
//! No module may import one of a higher layer, and the edges have no cycle. The same scan as
//! `scripts/module_cycles.py`, which prints the graph.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

/// Each top-level module's layer, bottom up. Same-layer imports are allowed (the water uses
/// the sky), cycles are not.
const LAYERS: &[(&str, u32)] = &[
    ("gpu", 1),
    ("limits", 1),
    ("shaders", 1),
    ("camera", 1),
    ("schema", 1),
    ("noise", 4),
    ("scene", 2),
    ("testbed", 2),
    ("frame", 3),
    ("frozen", 4),
    ("sky", 4),
    ("skin", 4),
    ("shadow", 4),
    ("scene_pass", 4),
    ("water", 4),
    ("post", 4),
    ("particles", 4),
    ("render", 5),
    ("settings", 5),
    ("scene_file", 6),
];

/// Code without comments and string literals.
fn code_of(src: &str) -> String {
    let mut out = String::with_capacity(src.len());
    for line in src.lines() {
        let mut in_str = false;
        let mut escaped = false;
        let mut prev = '\0';
        for c in line.chars() {
            if in_str {
                if escaped {
                    escaped = false;
                } else if c == '\\' {
                    escaped = true;
                } else if c == '"' {
                    in_str = false;
                }
                prev = c;
                continue;
            }
            if c == '/' && prev == '/' {
                out.pop();
                break;
            }
            if c == '"' {
                in_str = true;
            } else {
                out.push(c);
            }
            prev = c;
        }
        out.push('\n');
    }
    out
}

/// `crate::NAME` targets in `code`, macros (`crate::settings_struct!`) left out.
fn targets(code: &str) -> BTreeSet<String> {
    let mut t = BTreeSet::new();
    let mut rest = code;
    while let Some(i) = rest.find("crate::") {
        let before = rest[..i].chars().last();
        rest = &rest[i + 7..];
        if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
            continue; // `seafrost_crate::` and the like
        }
        let name: String = rest
            .chars()
            .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
            .collect();
        let after = rest[name.len()..].trim_start();
        if !name.is_empty() && !after.starts_with('!') {
            t.insert(name);
        }
    }
    t
}

fn edges() -> BTreeMap<String, BTreeSet<String>> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut edges: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
    let mut stack = vec![root.clone()];
    while let Some(dir) = stack.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let path = e.unwrap().path();
            if path.is_dir() {
                stack.push(path);
                continue;
            }
            if path.extension().is_none_or(|x| x != "rs") {
                continue;
            }
            let rel = path.strip_prefix(&root).unwrap();
            let first = rel
                .components()
                .next()
                .unwrap()
                .as_os_str()
                .to_string_lossy();
            if rel.components().count() == 1 && first == "lib.rs" {
                continue;
            }
            let module = first.trim_end_matches(".rs").to_string();
            let code = code_of(&std::fs::read_to_string(&path).unwrap());
            for t in targets(&code) {
                if t != module {
                    edges.entry(module.clone()).or_default().insert(t);
                }
            }
        }
    }
    edges
}

#[test]
fn the_scanner_reads_paths_not_comments() {
    let code = code_of(
        "use crate::gpu::Gpu; // crate::render\nlet s = \"crate::post\";\ncrate::settings_struct! {}\nmy_crate::y",
    );
    assert_eq!(targets(&code), BTreeSet::from(["gpu".to_string()]));
}

#[test]
fn no_module_imports_a_higher_layer() {
    let layer = |m: &str| {
        LAYERS
            .iter()
            .find(|(n, _)| *n == m)
            .map(|(_, l)| *l)
            .unwrap_or_else(|| panic!("module {m} has no layer in LAYERS (tests/render/layers.rs)"))
    };
    let mut bad = Vec::new();
    for (from, tos) in edges() {
        for to in tos {
            if layer(&to) > layer(&from) {
                bad.push(format!(
                    "{from} (layer {}) -> {to} (layer {})",
                    layer(&from),
                    layer(&to)
                ));
            }
        }
    }
    assert!(
        bad.is_empty(),
        "imports from a higher layer:\n{}",
        bad.join("\n")
    );
}

#[test]
fn no_import_cycles_between_modules() {
    let edges = edges();
    // Depth-first search for a back edge; report one cycle.
    fn visit(
        v: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        path: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(v.to_string(), 1);
        path.push(v.to_string());
        for w in edges.get(v).into_iter().flatten() {
            match state.get(w.as_str()).copied().unwrap_or(0) {
                1 => {
                    let at = path.iter().position(|p| p == w).unwrap();
                    let mut cycle = path[at..].to_vec();
                    cycle.push(w.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(w, edges, state, path) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        path.pop();
        state.insert(v.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for v in edges.keys() {
        if state.get(v.as_str()).copied().unwrap_or(0) == 0
            && let Some(c) = visit(v, &edges, &mut state, &mut Vec::new())
        {
            panic!("import cycle: {}", c.join(" -> "));
        }
    }
}
