//! The module graph of the library runs one way (ARCHITECTURE.md, "Layers"): a module imports
//! only modules of its own layer or below, the graph of top-level modules has no cycle, and
//! no two files of one folder import each other (directly or around a loop).
//!
//! The graph is read from the source: every `crate::…` path (in `use` items and in code, not
//! in comments) and every `super::sibling` path. Names re-exported at the crate root
//! (`crate::Robot`, `crate::Pose`, …) count as imports of the module that defines them. A new
//! top-level module must be given a layer in [`LAYERS`].

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// Layer of every top-level module (higher layers may import lower ones).
const LAYERS: &[(&str, u32)] = &[
    ("error", 1),
    ("model", 1),
    ("vocab", 1),
    ("kinematics", 2),
    ("statics", 2),
    ("dynamics", 2),
    ("control", 2),
    ("tension", 3),
    ("cable", 4),
    ("sag", 5),
    ("pipeline", 6),
    ("trajectory", 7),
    ("workspace", 7),
    ("surrogate", 7),
    ("calibration", 7),
    ("simulation", 8),
    ("stream", 8),
];

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for entry in fs::read_dir(dir).unwrap() {
        let p = entry.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// The source without comments (line comments, doc comments and block comments) and
/// without the contents of string literals.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let (mut i, mut depth) = (0, 0usize);
    let mut in_str = false;
    while i < b.len() {
        if depth > 0 {
            if b[i..].starts_with(b"*/") {
                depth -= 1;
                i += 2;
            } else if b[i..].starts_with(b"/*") {
                depth += 1;
                i += 2;
            } else {
                i += 1;
            }
            continue;
        }
        if in_str {
            if b[i] == b'\\' {
                i += 2;
                continue;
            }
            if b[i] == b'"' {
                in_str = false;
                out.push('"');
            }
            i += 1;
            continue;
        }
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
            continue;
        }
        if b[i..].starts_with(b"/*") {
            depth = 1;
            i += 2;
            continue;
        }
        if b[i] == b'"' {
            in_str = true;
        } else if b[i] == b'\'' && i + 2 < b.len() && b[i + 2] == b'\'' {
            // A character literal such as '"'.
            out.push_str("' '");
            i += 3;
            continue;
        }
        out.push(b[i] as char);
        i += 1;
    }
    out
}

fn ident_at(s: &str) -> &str {
    let end = s
        .find(|c: char| !(c.is_alphanumeric() || c == '_'))
        .unwrap_or(s.len());
    &s[..end]
}

/// The first segments after every `crate::`: for `crate::{a::X, B}` both `a` and `B`.
fn crate_paths(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    for (pos, _) in code.match_indices("crate::") {
        if pos > 0 {
            let prev = code.as_bytes()[pos - 1] as char;
            if prev.is_alphanumeric() || prev == '_' || prev == '$' {
                continue;
            }
        }
        let rest = &code[pos + "crate::".len()..];
        if let Some(group) = rest.strip_prefix('{') {
            let mut depth = 0usize;
            let mut expect_name = true;
            for (k, c) in group.char_indices() {
                match c {
                    '{' => depth += 1,
                    '}' if depth == 0 => break,
                    '}' => depth -= 1,
                    ',' if depth == 0 => expect_name = true,
                    c if expect_name && (c.is_alphanumeric() || c == '_') => {
                        out.push(ident_at(&group[k..]).to_string());
                        expect_name = false;
                    }
                    _ => {}
                }
            }
        } else {
            out.push(ident_at(rest).to_string());
        }
    }
    out
}

/// Root re-exports of lib.rs: name → defining module.
fn root_names() -> BTreeMap<String, String> {
    let lib = code_of(&fs::read_to_string(src_dir().join("lib.rs")).unwrap());
    let mut map = BTreeMap::new();
    for line in lib.split(';') {
        let line = line.trim();
        let Some(rest) = line.strip_prefix("pub use ") else {
            continue;
        };
        let module = ident_at(rest).to_string();
        let names = rest[module.len()..].trim_start_matches("::");
        for name in names.trim_matches(|c| c == '{' || c == '}').split(',') {
            let name = name.trim().rsplit("::").next().unwrap().trim();
            if !name.is_empty() {
                map.insert(name.to_string(), module.clone());
            }
        }
    }
    map.insert("named_enum".into(), "vocab".into());
    map
}

struct Graph {
    /// Top-level module → modules it imports, with the file that does.
    modules: BTreeMap<String, BTreeMap<String, String>>,
    /// Folder → (file stem → sibling stems it imports).
    siblings: BTreeMap<PathBuf, BTreeMap<String, BTreeSet<String>>>,
}

fn graph() -> Graph {
    let src = src_dir();
    let roots = root_names();
    let mut files = Vec::new();
    rust_files(&src, &mut files);
    let mut g = Graph {
        modules: BTreeMap::new(),
        siblings: BTreeMap::new(),
    };
    for file in files {
        let rel = file.strip_prefix(&src).unwrap().to_path_buf();
        if rel == Path::new("lib.rs") {
            continue;
        }
        let first = rel
            .components()
            .next()
            .unwrap()
            .as_os_str()
            .to_string_lossy();
        let module = first.trim_end_matches(".rs").to_string();
        let code = code_of(&fs::read_to_string(&file).unwrap());
        let deps = g.modules.entry(module.clone()).or_default();
        for seg in crate_paths(&code) {
            let target = roots.get(&seg).cloned().unwrap_or(seg);
            if target != module {
                deps.entry(target)
                    .or_insert_with(|| rel.display().to_string());
            }
        }
        // `super::x` from a file that is not a folder's mod.rs: x is a sibling file.
        let stem = file.file_stem().unwrap().to_string_lossy().to_string();
        if stem != "mod" {
            let dir = file.parent().unwrap().to_path_buf();
            let present: BTreeSet<String> = fs::read_dir(&dir)
                .unwrap()
                .filter_map(|e| {
                    let p = e.unwrap().path();
                    let s = p.file_stem()?.to_string_lossy().to_string();
                    (s != "mod" && s != "lib").then_some(s)
                })
                .collect();
            let mut imports = BTreeSet::new();
            for (pos, _) in code.match_indices("super::") {
                let name = ident_at(&code[pos + "super::".len()..]);
                if present.contains(name) && name != stem {
                    imports.insert(name.to_string());
                }
            }
            g.siblings.entry(dir).or_default().insert(stem, imports);
        }
    }
    g
}

fn find_cycle(edges: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        edges: &BTreeMap<String, BTreeSet<String>>,
        state: &mut BTreeMap<String, u8>,
        stack: &mut Vec<String>,
    ) -> Option<Vec<String>> {
        state.insert(n.to_string(), 1);
        stack.push(n.to_string());
        for m in edges.get(n).into_iter().flatten() {
            match state.get(m.as_str()).copied().unwrap_or(0) {
                1 => {
                    let start = stack.iter().position(|s| s == m).unwrap();
                    let mut cycle = stack[start..].to_vec();
                    cycle.push(m.clone());
                    return Some(cycle);
                }
                0 => {
                    if let Some(c) = visit(m, edges, state, stack) {
                        return Some(c);
                    }
                }
                _ => {}
            }
        }
        stack.pop();
        state.insert(n.to_string(), 2);
        None
    }
    let mut state = BTreeMap::new();
    for n in edges.keys() {
        if state.get(n.as_str()).copied().unwrap_or(0) == 0 {
            if let Some(c) = visit(n, edges, &mut state, &mut Vec::new()) {
                return Some(c);
            }
        }
    }
    None
}

#[test]
fn every_module_has_a_layer() {
    let layers: BTreeMap<&str, u32> = LAYERS.iter().copied().collect();
    for m in graph().modules.keys() {
        assert!(
            layers.contains_key(m.as_str()),
            "module `{m}` has no layer: add it to LAYERS in tests/layers.rs and ARCHITECTURE.md"
        );
    }
}

#[test]
fn imports_run_from_higher_layers_to_lower_ones() {
    let layers: BTreeMap<&str, u32> = LAYERS.iter().copied().collect();
    let mut back = Vec::new();
    for (from, deps) in &graph().modules {
        let Some(&lf) = layers.get(from.as_str()) else {
            continue;
        };
        for (to, file) in deps {
            match layers.get(to.as_str()) {
                Some(&lt) if lt > lf => back.push(format!(
                    "{file}: `{from}` (layer {lf}) imports `{to}` (layer {lt})"
                )),
                None if !layers.contains_key(to.as_str()) => {
                    // `crate::X` where X is neither a module nor a root re-export: an item of
                    // lib.rs itself, nothing to check.
                }
                _ => {}
            }
        }
    }
    assert!(
        back.is_empty(),
        "imports against the layers:\n{}",
        back.join("\n")
    );
}

#[test]
fn top_level_modules_form_no_cycle() {
    let layers: BTreeSet<&str> = LAYERS.iter().map(|(m, _)| *m).collect();
    let edges: BTreeMap<String, BTreeSet<String>> = graph()
        .modules
        .into_iter()
        .map(|(m, deps)| {
            let d = deps
                .into_keys()
                .filter(|t| layers.contains(t.as_str()))
                .collect();
            (m, d)
        })
        .collect();
    if let Some(c) = find_cycle(&edges) {
        panic!("module cycle: {}", c.join(" → "));
    }
}

#[test]
fn files_of_a_folder_form_no_cycle() {
    for (dir, edges) in graph().siblings {
        if let Some(c) = find_cycle(&edges) {
            panic!("file cycle in {}: {}", dir.display(), c.join(" → "));
        }
    }
}

#[test]
fn the_reader_sees_imports_and_ignores_comments() {
    let code = code_of("use crate::{cable::X, Robot};\n// crate::stream\nlet s = \"crate::sag\";");
    assert_eq!(crate_paths(&code), vec!["cable", "Robot"]);
}
