//! The core's layers import downward only, and its files import without
//! cycles.
//!
//! `core/src` is one folder per layer (`arith`, `model`, `display`,
//! `trace`, `scan`). Each layer's `mod.rs` says which layers it may import,
//! on a line `//! May import: arith, model.` (or `nothing`). This test reads
//! every path in the core's code that starts at `crate::`, `super::` or
//! `self::` (comments and strings left out) and holds it to those lines:
//! - a path into another layer must be into one its layer may import;
//! - a path into the crate root must name a layer, or one of the root's
//!   own items (its `pub const` limits, the `fixed` types it re-exports,
//!   the test-only `xorshift`), not a re-export (`crate::Real`), which
//!   would hide the layer it comes from;
//! - the layers' "May import" lines must order them (no cycle), and the
//!   files (a layer's top-level file with its subfolder, e.g.
//!   `scan/render.rs` and `scan/render/`) must import each other without
//!   a cycle, within a layer too.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::Path;

/// The core's source, relative path (`scan/conic.rs`) to text.
type Sources = BTreeMap<String, String>;

/// A file's unit: its layer and its top-level file in the layer (`""` for
/// the layer's `mod.rs`; both `""` for `lib.rs`).
type Unit = (String, String);

/// The `fixed` types that the crate root re-exports: external, so open to
/// every layer.
const ROOT_EXTERNAL: [&str; 3] = ["I16F16", "I32F32", "U1F31"];
/// The crate root's test support, open to every layer's tests.
const ROOT_TEST_SUPPORT: [&str; 1] = ["xorshift"];

fn read_sources(dir: &Path, prefix: &str, out: &mut Sources) {
    let mut entries: Vec<_> = fs::read_dir(dir)
        .unwrap_or_else(|e| panic!("reading {}: {e}", dir.display()))
        .map(|entry| entry.unwrap().path())
        .collect();
    entries.sort();
    for path in entries {
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        if path.is_dir() {
            read_sources(&path, &format!("{prefix}{name}/"), out);
        } else if name.ends_with(".rs") {
            out.insert(
                format!("{prefix}{name}"),
                fs::read_to_string(&path).unwrap(),
            );
        }
    }
}

fn core_sources() -> Sources {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("../core/src");
    let mut sources = Sources::new();
    read_sources(&src, "", &mut sources);
    assert!(sources.contains_key("lib.rs"), "no core/src/lib.rs");
    sources
}

/// The module path of a file: `scan/render/row_walk.rs` is
/// `[scan, render, row_walk]`, `scan/mod.rs` is `[scan]`, `lib.rs` `[]`.
fn module_path(file: &str) -> Vec<String> {
    let mut parts: Vec<String> = file.split('/').map(str::to_owned).collect();
    let last = parts.pop().unwrap_or_default();
    let stem = last.trim_end_matches(".rs");
    if stem != "mod" && stem != "lib" {
        parts.push(stem.to_owned());
    }
    parts
}

/// The text with comments removed and string and char literals blanked
/// (line breaks kept).
fn code_only(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        let next = chars.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < chars.len() && chars[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < chars.len() {
                if chars[i] == '/' && chars.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if chars[i] == '*' && chars.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    if chars[i] == '\n' {
                        out.push('\n');
                    }
                    i += 1;
                }
            }
        } else if c == '"' {
            out.push(' ');
            i += 1;
            while i < chars.len() && chars[i] != '"' {
                if chars[i] == '\\' {
                    i += 1;
                }
                if chars.get(i) == Some(&'\n') {
                    out.push('\n');
                }
                i += 1;
            }
            i += 1;
        } else if c == '\'' && chars.get(i + 2) == Some(&'\'') {
            // A char literal such as 'x' (a lifetime has no closing quote).
            out.push(' ');
            i += 3;
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

/// Identifiers and punctuation (`::` as one token).
fn tokens(code: &str) -> Vec<String> {
    let chars: Vec<char> = code.chars().collect();
    let mut out = Vec::new();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_alphanumeric() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(chars[start..i].iter().collect());
        } else if c == ':' && chars.get(i + 1) == Some(&':') {
            out.push("::".to_owned());
            i += 2;
        } else {
            if !c.is_whitespace() {
                out.push(c.to_string());
            }
            i += 1;
        }
    }
    out
}

/// The paths of the use tree or path at `tokens[at..]` (just after a
/// `::`): each as its segments, `prefix` first.
fn path_tree(tokens: &[String], at: &mut usize, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
    match tokens.get(*at).map(String::as_str) {
        Some("{") => {
            *at += 1;
            loop {
                match tokens.get(*at).map(String::as_str) {
                    None => return,
                    Some("}") => {
                        *at += 1;
                        return;
                    }
                    Some(",") => *at += 1,
                    Some(_) => path_tree(tokens, at, prefix.clone(), out),
                }
            }
        }
        Some("*") => {
            *at += 1;
            out.push(prefix);
        }
        Some(token) if token.chars().all(|c| c.is_alphanumeric() || c == '_') => {
            let mut path = prefix;
            path.push(token.to_owned());
            *at += 1;
            if tokens.get(*at).map(String::as_str) == Some("::") {
                *at += 1;
                path_tree(tokens, at, path, out);
            } else {
                // `as name` and whatever follows a path end it.
                if tokens.get(*at).map(String::as_str) == Some("as") {
                    *at += 2;
                }
                out.push(path);
            }
        }
        _ => out.push(prefix),
    }
}

/// Every path of `file` that starts at `crate::`, `super::` or `self::`,
/// made absolute (from the crate root).
fn crate_paths(file: &str, text: &str) -> Vec<Vec<String>> {
    let tokens = tokens(&code_only(text));
    let file_module = module_path(file);
    // Inline modules (`mod tests { … }`) and the brace depth they open at.
    let mut inline: Vec<(String, usize)> = Vec::new();
    let mut depth = 0;
    let mut paths = Vec::new();
    let mut i = 0;
    while i < tokens.len() {
        let token = tokens[i].as_str();
        match token {
            "{" => depth += 1,
            "}" => {
                depth -= 1;
                if inline.last().is_some_and(|&(_, at)| at == depth) {
                    inline.pop();
                }
            }
            "mod" if tokens.get(i + 2).map(String::as_str) == Some("{") => {
                inline.push((tokens[i + 1].clone(), depth));
            }
            _ => {}
        }
        let starts = matches!(token, "crate" | "super" | "self")
            && tokens.get(i + 1).map(String::as_str) == Some("::")
            && (i == 0 || tokens[i - 1] != "::");
        if !starts {
            i += 1;
            continue;
        }
        let mut module = file_module.clone();
        module.extend(inline.iter().map(|(name, _)| name.clone()));
        // The path's base, then its `super::` steps.
        let mut at = i;
        let mut base = match token {
            "crate" => Vec::new(),
            _ => module,
        };
        while let (Some(step), Some("::")) = (
            tokens.get(at).map(String::as_str),
            tokens.get(at + 1).map(String::as_str),
        ) {
            match step {
                "super" => {
                    base.pop();
                }
                "crate" | "self" => {}
                _ => break,
            }
            at += 2;
            if !matches!(tokens.get(at).map(String::as_str), Some("super")) {
                break;
            }
        }
        let mut found = Vec::new();
        path_tree(&tokens, &mut at, base, &mut found);
        paths.extend(found);
        i = at.max(i + 1);
    }
    paths
}

/// The layers: each folder of the source with a `mod.rs`, and the layers
/// its "May import" line names; `Err` for a layer without one.
fn layers(sources: &Sources) -> Result<BTreeMap<String, BTreeSet<String>>, String> {
    let names: BTreeSet<String> = sources
        .keys()
        .filter_map(|file| file.strip_suffix("/mod.rs"))
        .filter(|layer| !layer.contains('/'))
        .map(str::to_owned)
        .collect();
    let mut layers = BTreeMap::new();
    for name in &names {
        let text = &sources[&format!("{name}/mod.rs")];
        let line = text
            .lines()
            .find_map(|line| line.trim().strip_prefix("//! May import:"))
            .ok_or_else(|| format!("{name}/mod.rs has no `//! May import:` line"))?;
        let words = line.split(|c: char| !(c.is_alphanumeric() || c == '_'));
        let allowed: BTreeSet<String> = words
            .filter(|word| names.contains(*word))
            .map(str::to_owned)
            .collect();
        layers.insert(name.clone(), allowed);
    }
    Ok(layers)
}

/// A cycle of `graph`, if it has one, as its nodes in order.
fn cycle<N: Ord + Clone>(graph: &BTreeMap<N, BTreeSet<N>>) -> Option<Vec<N>> {
    // Depth-first, with the path so far: a node met again on it closes a
    // cycle.
    fn visit<N: Ord + Clone>(
        node: &N,
        graph: &BTreeMap<N, BTreeSet<N>>,
        path: &mut Vec<N>,
        done: &mut BTreeSet<N>,
    ) -> Option<Vec<N>> {
        if let Some(start) = path.iter().position(|n| n == node) {
            let mut found = path[start..].to_vec();
            found.push(node.clone());
            return Some(found);
        }
        if done.contains(node) {
            return None;
        }
        path.push(node.clone());
        for next in graph.get(node).into_iter().flatten() {
            if let Some(found) = visit(next, graph, path, done) {
                return Some(found);
            }
        }
        path.pop();
        done.insert(node.clone());
        None
    }
    let mut done = BTreeSet::new();
    graph
        .keys()
        .find_map(|node| visit(node, graph, &mut Vec::new(), &mut done))
}

fn unit_of(module: &[String]) -> Unit {
    (
        module.first().cloned().unwrap_or_default(),
        module.get(1).cloned().unwrap_or_default(),
    )
}

fn show((layer, file): &Unit) -> String {
    match (layer.as_str(), file.as_str()) {
        ("", _) => "lib.rs".to_owned(),
        (layer, "") => format!("{layer}/mod.rs"),
        (layer, file) => format!("{layer}/{file}"),
    }
}

/// Everything wrong with the layering of `sources`, one line each.
fn problems(sources: &Sources) -> Vec<String> {
    let layers = match layers(sources) {
        Ok(layers) => layers,
        Err(problem) => return vec![problem],
    };
    let mut problems = Vec::new();
    if layers.is_empty() {
        problems.push("no layer folders (`core/src/<layer>/mod.rs`)".to_owned());
    }
    if let Some(found) = cycle(&layers) {
        problems.push(format!(
            "the layers' `May import` lines make a cycle: {found:?}"
        ));
    }
    // The root's own items: its `pub const`s, the `fixed` types, the test
    // support.
    let lib = sources.get("lib.rs").map_or("", String::as_str);
    let mut root_items: BTreeSet<String> = code_only(lib)
        .lines()
        .filter_map(|line| line.trim().strip_prefix("pub const "))
        .filter_map(|rest| rest.split(':').next())
        .map(|name| name.trim().to_owned())
        .collect();
    root_items.extend(
        ROOT_EXTERNAL
            .iter()
            .chain(&ROOT_TEST_SUPPORT)
            .map(|s| s.to_string()),
    );

    let mut units: BTreeMap<Unit, BTreeSet<Unit>> = BTreeMap::new();
    for (file, text) in sources {
        let module = module_path(file);
        if module.is_empty() {
            continue; // lib.rs: the root re-exports every layer
        }
        let from = unit_of(&module);
        if !layers.contains_key(&from.0) {
            if !(module.len() == 1 && root_items.contains(&from.0)) {
                problems.push(format!("{file} is in no layer folder"));
            }
            continue;
        }
        units.entry(from.clone()).or_default();
        for path in crate_paths(file, text) {
            let Some(first) = path.first() else {
                continue;
            };
            if !layers.contains_key(first) {
                if !root_items.contains(first) {
                    problems.push(format!(
                        "{file}: `crate::{}` goes through the crate root's re-exports; \
                         import it from its layer",
                        path.join("::")
                    ));
                }
                continue;
            }
            let to = unit_of(&path);
            if to == from {
                continue;
            }
            if to.0 != from.0 && !layers[&from.0].contains(&to.0) {
                problems.push(format!(
                    "{file}: `crate::{}`: layer `{}` may not import layer `{}` \
                     (its mod.rs: May import: {:?})",
                    path.join("::"),
                    from.0,
                    to.0,
                    layers[&from.0]
                ));
            }
            // A layer's own mod.rs declares its files; a file importing
            // its layer's root is no edge between files.
            if !to.1.is_empty() && !from.1.is_empty() {
                units.entry(from.clone()).or_default().insert(to);
            }
        }
    }
    if let Some(found) = cycle(&units) {
        let found: Vec<String> = found.iter().map(show).collect();
        problems.push(format!(
            "the files import in a cycle: {}",
            found.join(" → ")
        ));
    }
    problems
}

#[test]
fn the_core_imports_downward_only_without_cycles() {
    let sources = core_sources();
    let layers = layers(&sources).unwrap();
    assert!(layers.len() >= 4, "layers: {layers:?}");
    let problems = problems(&sources);
    assert!(problems.is_empty(), "\n{}", problems.join("\n"));
}

/// The checker itself, on small made-up sources: what it must refuse.
fn made_up(files: &[(&str, &str)]) -> Sources {
    let mut sources: Sources = [
        ("lib.rs", "mod low;\nmod high;\npub const LIMIT: u32 = 1;\n"),
        (
            "low/mod.rs",
            "//! Low.\n//!\n//! May import: nothing.\nmod a;\nmod b;\n",
        ),
        ("low/a.rs", "use fixed::types::I32F32;\nuse crate::LIMIT;\n"),
        ("low/b.rs", "use crate::low::a::f;\n"),
        (
            "high/mod.rs",
            "//! High.\n//!\n//! May import: low.\nmod c;\n",
        ),
        (
            "high/c.rs",
            "use crate::low::{a::f, b::g};\n// use crate::high::d; (a comment)\n\
             mod tests {\n    use super::h;\n    use crate::xorshift::xorshift64;\n}\n",
        ),
        ("high/c/d.rs", "use super::super::c::h;\nuse super::e::k;\n"),
    ]
    .into_iter()
    .map(|(file, text)| (file.to_owned(), text.to_owned()))
    .collect();
    for (file, text) in files {
        sources.insert(file.to_string(), text.to_string());
    }
    sources
}

#[test]
fn the_checker_passes_downward_imports() {
    assert_eq!(problems(&made_up(&[])), Vec::<String>::new());
}

#[test]
fn the_checker_refuses_an_upward_import() {
    for text in [
        "use crate::high::c::h;\n",
        "use crate::{high::c::h, low::b::g};\n",
        "fn f() { crate::high::c::h(); }\n",
    ] {
        let found = problems(&made_up(&[("low/a.rs", text)]));
        assert!(
            found
                .iter()
                .any(|p| p.contains("may not import layer `high`")),
            "{text:?}: {found:?}"
        );
    }
    // `super::super` out of a layer's file reaches the crate root.
    let found = problems(&made_up(&[("low/a.rs", "use super::super::high::c::h;\n")]));
    assert!(
        found.iter().any(|p| p.contains("may not import")),
        "{found:?}"
    );
}

#[test]
fn the_checker_refuses_a_root_re_export_and_a_cycle() {
    let found = problems(&made_up(&[("low/a.rs", "use crate::Real;\n")]));
    assert!(found.iter().any(|p| p.contains("re-exports")), "{found:?}");

    let found = problems(&made_up(&[("low/a.rs", "use crate::low::b::g;\n")]));
    assert!(
        found
            .iter()
            .any(|p| p.contains("cycle") && p.contains("low/a")),
        "{found:?}"
    );

    let found = problems(&made_up(&[(
        "low/mod.rs",
        "//! May import: high.\nmod a;\nmod b;\n",
    )]));
    assert!(
        found
            .iter()
            .any(|p| p.contains("`May import` lines make a cycle")),
        "{found:?}"
    );

    let found = problems(&made_up(&[("loose.rs", "pub fn f() {}\n")]));
    assert!(found.iter().any(|p| p.contains("in no layer")), "{found:?}");

    let found = problems(&made_up(&[("low/mod.rs", "//! Low.\nmod a;\n")]));
    assert!(found.iter().any(|p| p.contains("May import")), "{found:?}");
}
