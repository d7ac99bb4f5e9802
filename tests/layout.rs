//! Issue 12: the layout of `src/` has no import cycle. Every `crate::…` and `super::…` path in a
//! file (in `use` lines and written inline) is resolved to the file that defines the module it
//! names; the files and these edges must form no loop. A folder's `mod.rs` (and `lib.rs`) only
//! declares and re-exports its modules, so edges into and out of it are not counted: the rule is
//! about the files that hold code. Test modules (`#[cfg(test)]` onwards, `tests.rs`) are left
//! out.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

mod common;

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The module path of a file under `src/` (`src/engine/world.rs` → `["engine", "world"]`).
fn module_of(src: &Path, f: &Path) -> Vec<String> {
    let rel = f.strip_prefix(src).unwrap().with_extension("");
    let mut m: Vec<String> = rel
        .iter()
        .map(|c| c.to_string_lossy().into_owned())
        .collect();
    if m.last().is_some_and(|l| l == "mod" || l == "lib") {
        m.pop();
    }
    m
}

/// The longest prefix of `path` that is a file of `files`, if that file is not a module root.
fn resolve(files: &BTreeMap<Vec<String>, PathBuf>, path: &[String]) -> Option<PathBuf> {
    (1..=path.len())
        .rev()
        .find_map(|n| files.get(&path[..n]))
        .filter(|p| !is_root(p))
        .cloned()
}

fn is_root(p: &Path) -> bool {
    p.file_name()
        .is_some_and(|n| n == "mod.rs" || n == "lib.rs" || n == "main.rs")
}

/// The `crate::a::b` and `super::a` paths a file's code names (each expanded for `{…}` lists
/// only as far as the prefix before the brace: the prefix names the module).
fn paths_in(text: &str) -> Vec<(bool, Vec<String>)> {
    let code = text.split("#[cfg(test)]").next().unwrap_or("");
    let mut out = Vec::new();
    for line in code.lines() {
        let l = line.trim_start();
        if l.starts_with("//") {
            continue;
        }
        for (start, is_super) in [("crate::", false), ("super::", true)] {
            let mut rest = l;
            while let Some(i) = rest.find(start) {
                let before = rest[..i].chars().last();
                let tail = &rest[i + start.len()..];
                rest = tail;
                if before.is_some_and(|c| c.is_alphanumeric() || c == '_') {
                    continue;
                }
                let mut segs = Vec::new();
                for s in tail.split("::") {
                    let name: String = s
                        .chars()
                        .take_while(|c| c.is_alphanumeric() || *c == '_')
                        .collect();
                    if name.is_empty() || name == "super" {
                        break;
                    }
                    let whole = name.len() == s.len();
                    segs.push(name);
                    if !whole {
                        break;
                    }
                }
                if !segs.is_empty() {
                    out.push((is_super, segs));
                }
            }
        }
    }
    out
}

#[test]
fn src_has_no_import_cycle() {
    let src = common::root().join("src");
    let mut all = Vec::new();
    rust_files(&src, &mut all);
    all.retain(|f| f.file_name().is_none_or(|n| n != "tests.rs"));
    let files: BTreeMap<Vec<String>, PathBuf> = all
        .iter()
        .map(|f| (module_of(&src, f), f.clone()))
        .collect();
    let mut edges: BTreeMap<PathBuf, BTreeSet<PathBuf>> = BTreeMap::new();
    for f in &all {
        if is_root(f) {
            continue;
        }
        let me = module_of(&src, f);
        let text = std::fs::read_to_string(f).unwrap();
        for (is_super, segs) in paths_in(&text) {
            let mut full = if is_super {
                me[..me.len().saturating_sub(1)].to_vec()
            } else {
                Vec::new()
            };
            full.extend(segs);
            if let Some(to) = resolve(&files, &full)
                && &to != f
            {
                edges.entry(f.clone()).or_default().insert(to);
            }
        }
    }
    // Depth-first search for a back edge; the loop found is printed file by file.
    fn visit(
        f: &PathBuf,
        edges: &BTreeMap<PathBuf, BTreeSet<PathBuf>>,
        state: &mut BTreeMap<PathBuf, u8>,
        stack: &mut Vec<PathBuf>,
    ) -> Option<Vec<PathBuf>> {
        state.insert(f.clone(), 1);
        stack.push(f.clone());
        for t in edges.get(f).into_iter().flatten() {
            match state.get(t) {
                Some(1) => {
                    let i = stack.iter().position(|s| s == t).unwrap();
                    return Some(stack[i..].to_vec());
                }
                Some(_) => {}
                None => {
                    if let Some(c) = visit(t, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(f.clone(), 2);
        None
    }
    let mut state = BTreeMap::new();
    let n_edges: usize = edges.values().map(BTreeSet::len).sum();
    assert!(
        n_edges > 100,
        "only {n_edges} imports found: the scan is broken"
    );
    for f in edges.keys() {
        if !state.contains_key(f)
            && let Some(cycle) = visit(f, &edges, &mut state, &mut Vec::new())
        {
            let names: Vec<String> = cycle
                .iter()
                .map(|p| p.strip_prefix(&src).unwrap().display().to_string())
                .collect();
            panic!("import cycle: {} → back to the first", names.join(" → "));
        }
    }
}

/// Issue 12: every public function of the engine has a caller in the program (not only in
/// tests), or is compiled for tests only (`#[cfg(any(test, feature = "testkit"))]` on the line
/// above it). A call site is the name followed by `(`, `::` or `<` anywhere in `src/` outside
/// test modules, other than its own definition.
#[test]
fn every_engine_function_has_a_caller_in_the_program() {
    let src = common::root().join("src");
    let mut all = Vec::new();
    rust_files(&src, &mut all);
    let code = |f: &PathBuf| {
        let t = std::fs::read_to_string(f).unwrap();
        t.split("#[cfg(test)]").next().unwrap_or("").to_string()
    };
    let program: String = all
        .iter()
        .filter(|f| f.file_name().is_none_or(|n| n != "tests.rs"))
        .map(code)
        .collect::<Vec<_>>()
        .join("\n");
    let mut unused = Vec::new();
    let engine: Vec<&PathBuf> = all
        .iter()
        .filter(|f| f.starts_with(src.join("engine")))
        .collect();
    for f in engine {
        let text = code(f);
        let lines: Vec<&str> = text.lines().collect();
        for (i, l) in lines.iter().enumerate() {
            let t = l.trim_start();
            let Some(rest) = t
                .strip_prefix("pub fn ")
                .or_else(|| t.strip_prefix("pub(super) fn "))
                .or_else(|| t.strip_prefix("pub(crate) fn "))
            else {
                continue;
            };
            let name: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_')
                .collect();
            let gated = i > 0 && lines[i - 1].contains("feature = \"testkit\"");
            if gated {
                continue;
            }
            let calls = ["(", "::", "<"]
                .iter()
                .map(|end| program.matches(&format!("{name}{end}")).count())
                .sum::<usize>();
            let defs = program.matches(&format!("fn {name}(")).count()
                + program.matches(&format!("fn {name}<")).count();
            if calls <= defs {
                unused.push(format!(
                    "{}: {name}",
                    f.strip_prefix(&src).unwrap().display()
                ));
            }
        }
    }
    assert!(
        unused.is_empty(),
        "engine functions without a caller: {unused:?}"
    );
}
