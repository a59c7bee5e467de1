//! The crate's imports go one way: a module of `src/` names (`crate::X`, or `wecstudy::X` in
//! its doc examples) only modules below it in the layer order of docs/architecture.md, and
//! the module map in that file is the one the source has.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layer order, lowest first (docs/architecture.md).
const ORDER: &[&str] = &[
    "hydro",
    "waves",
    "geometry",
    "radiation",
    "body",
    "pto",
    "control",
    "integrator",
    "simulation",
    "study",
    "output",
    "reproduce",
    "figures",
    "report",
    "serve",
    "bench",
    "cli",
];
/// Leaves any module may use: they import nothing of the crate but `error`.
const LEAVES: &[&str] = &["error", "atomic", "input_file"];
/// Known upward edges, each with the reason it is still there. Empty is the goal.
const KNOWN: &[(&str, &str, &str)] = &[];

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).expect("src/ is readable").flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The crate modules a file names: `crate::X`, `wecstudy::X`, and each `X` of `crate::{X, …}`.
fn named(text: &str) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for prefix in ["crate::", "wecstudy::"] {
        for (i, _) in text.match_indices(prefix) {
            if i > 0 && text[..i].ends_with(|c: char| c.is_alphanumeric() || c == '_') {
                continue; // `my_crate::`, `$crate::`
            }
            let rest = &text[i + prefix.len()..];
            if let Some(group) = rest.strip_prefix('{') {
                let group = &group[..group.find('}').unwrap_or(group.len())];
                for item in group.split(',') {
                    let word: String = item
                        .trim()
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    out.insert(word);
                }
            } else {
                out.insert(
                    rest.chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect(),
                );
            }
        }
    }
    out
}

/// module → (module it imports → files that do).
fn module_map() -> BTreeMap<String, BTreeMap<String, BTreeSet<String>>> {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut map: BTreeMap<String, BTreeMap<String, BTreeSet<String>>> = BTreeMap::new();
    for f in files {
        let rel = f.strip_prefix(&src).expect("under src/");
        let first = rel.components().next().expect("a path");
        let m = first
            .as_os_str()
            .to_string_lossy()
            .trim_end_matches(".rs")
            .to_string();
        if m == "lib" || m == "main" {
            continue;
        }
        let text = std::fs::read_to_string(&f).expect("readable source");
        let entry = map.entry(m.clone()).or_default();
        for x in named(&text) {
            if x != m && (ORDER.contains(&x.as_str()) || LEAVES.contains(&x.as_str())) {
                entry
                    .entry(x)
                    .or_default()
                    .insert(format!("src/{}", rel.display()));
            }
        }
    }
    map
}

fn rank(m: &str) -> Option<usize> {
    ORDER.iter().position(|x| *x == m)
}

#[test]
fn no_module_imports_one_above_it_in_the_layer_order() {
    let map = module_map();
    let mut bad = Vec::new();
    for (m, deps) in &map {
        if rank(m).is_none() && !LEAVES.contains(&m.as_str()) {
            bad.push(format!(
                "src/{m}: not in the layer order (tests/suite/layers.rs, docs/architecture.md)"
            ));
        }
        for (x, files) in deps {
            let upward = match (rank(m), rank(x)) {
                (Some(a), Some(b)) => b > a,
                _ => LEAVES.contains(&m.as_str()) && x != "error",
            };
            if upward && !KNOWN.iter().any(|k| k.0 == m && k.1 == x) {
                bad.push(format!("{m} -> {x} is upward: {files:?}"));
            }
        }
    }
    for (m, x, why) in KNOWN {
        assert!(
            map.get(*m).is_some_and(|d| d.contains_key(*x)),
            "the known upward edge {m} -> {x} ({why}) is gone: remove it from KNOWN"
        );
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

/// The map as docs/architecture.md shows it: one row per module, what it imports, lowest first.
fn map_table() -> String {
    let map = module_map();
    let mut s = String::from("| module | imports |\n| --- | --- |\n");
    for m in LEAVES.iter().rev().chain(ORDER) {
        let deps = map.get(*m).cloned().unwrap_or_default();
        let list: Vec<String> = ORDER
            .iter()
            .chain(LEAVES)
            .filter(|x| deps.contains_key(**x))
            .map(|x| format!("`{x}`"))
            .collect();
        let list = if list.is_empty() {
            "—".to_string()
        } else {
            list.join(", ")
        };
        s.push_str(&format!("| `{m}` | {list} |\n"));
    }
    s
}

#[test]
fn the_documented_module_map_is_the_sources() {
    let doc =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md"))
            .expect("docs/architecture.md");
    let table = map_table();
    assert!(
        doc.contains(&table),
        "docs/architecture.md's module map differs from the source; the source's is:\n{table}"
    );
}
