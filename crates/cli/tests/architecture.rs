//! The house rules ARCHITECTURE.md states, checked on the source tree: no import circle between
//! the modules of any crate (a module's `crate::...` paths, outside comments and its test
//! module, name the modules it depends on), and the crate graph is the documented star.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

fn crates_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every `.rs` file under `src`, keyed by its module path (`world::fire_world`; the crate root
/// is the empty path).
fn modules(src: &Path) -> BTreeMap<String, String> {
    fn walk(dir: &Path, src: &Path, out: &mut BTreeMap<String, String>) {
        let mut entries: Vec<_> = std::fs::read_dir(dir)
            .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
            .map(|e| e.expect("dir entry").path())
            .collect();
        entries.sort();
        for p in entries {
            if p.is_dir() {
                walk(&p, src, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(src).expect("under src").with_extension("");
                let mut parts: Vec<String> = rel
                    .components()
                    .map(|c| c.as_os_str().to_string_lossy().into_owned())
                    .collect();
                if parts
                    .last()
                    .is_some_and(|l| l == "mod" || l == "lib" || l == "main")
                {
                    parts.pop();
                }
                let text = std::fs::read_to_string(&p).expect("readable source");
                out.insert(parts.join("::"), text);
            }
        }
    }
    let mut out = BTreeMap::new();
    walk(src, src, &mut out);
    out
}

/// Module -> the other modules its code names through `crate::` paths.
fn edges(mods: &BTreeMap<String, String>) -> BTreeMap<String, BTreeSet<String>> {
    let mut g = BTreeMap::new();
    for (m, text) in mods {
        let code: String = text
            .split("#[cfg(test)]")
            .next()
            .unwrap_or("")
            .lines()
            .filter(|l| !l.trim_start().starts_with("//"))
            .collect::<Vec<_>>()
            .join("\n");
        let mut deps = BTreeSet::new();
        for (pos, _) in code.match_indices("crate::") {
            let rest = &code[pos + 7..];
            let path: String = rest
                .chars()
                .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
                .collect();
            let parts: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
            // The longest prefix that is a module.
            let target = (1..=parts.len())
                .rev()
                .map(|n| parts[..n].join("::"))
                .find(|p| mods.contains_key(p));
            if let Some(t) = target {
                if &t != m {
                    deps.insert(t);
                }
            }
        }
        g.insert(m.clone(), deps);
    }
    g
}

/// A circle in `g`, if there is one.
fn circle(g: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        g: &BTreeMap<String, BTreeSet<String>>,
        stack: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(i) = stack.iter().position(|s| s == n) {
            let mut c = stack[i..].to_vec();
            c.push(n.to_string());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        stack.push(n.to_string());
        for m in g.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, g, stack, done) {
                return Some(c);
            }
        }
        stack.pop();
        done.insert(n.to_string());
        None
    }
    let mut done = BTreeSet::new();
    for n in g.keys() {
        if let Some(c) = visit(n, g, &mut Vec::new(), &mut done) {
            return Some(c);
        }
    }
    None
}

#[test]
fn no_crate_has_an_import_circle_between_its_modules() {
    let mut checked = 0;
    for krate in ["core", "fire", "air", "aircraft", "io", "sim", "cli"] {
        let mods = modules(&crates_dir().join(krate).join("src"));
        assert!(!mods.is_empty(), "crates/{krate}/src has no module");
        let g = edges(&mods);
        if let Some(c) = circle(&g) {
            panic!("crates/{krate}: import circle {}", c.join(" -> "));
        }
        checked += mods.len();
    }
    assert!(checked > 60, "only {checked} modules found");
}

#[test]
fn the_circle_check_finds_a_planted_circle() {
    let mut mods = BTreeMap::new();
    mods.insert("a".to_string(), "use crate::b::X;".to_string());
    mods.insert("b".to_string(), "fn f() { crate::c::g() }".to_string());
    mods.insert(
        "c".to_string(),
        "// crate::a in a comment\nuse crate::a::Y;".to_string(),
    );
    mods.insert("d".to_string(), "use crate::a::Y;".to_string());
    let c = circle(&edges(&mods)).expect("a -> b -> c -> a");
    assert_eq!(c.len(), 4, "{c:?}");
    mods.insert(
        "c".to_string(),
        "// crate::a::Y only in a comment".to_string(),
    );
    assert_eq!(circle(&edges(&mods)), None);
}

#[test]
fn physics_crates_depend_only_on_core() {
    for krate in ["fire", "air", "aircraft"] {
        let toml = std::fs::read_to_string(crates_dir().join(krate).join("Cargo.toml"))
            .expect("Cargo.toml");
        let deps = toml
            .split("[dependencies]")
            .nth(1)
            .unwrap_or("")
            .split("\n[")
            .next()
            .unwrap_or("");
        for other in ["fire", "air", "aircraft", "sim", "io", "cli"] {
            if other == krate {
                continue;
            }
            let key = format!("airattack-{other}");
            assert!(
                !deps.lines().any(|l| l.trim_start().starts_with(&key)),
                "crates/{krate} depends on {key}: fire, air and aircraft meet only in sim"
            );
        }
    }
}
