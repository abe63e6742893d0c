//! The library's layers hold: every module refers only to modules of its
//! own layer or below, in the order that ARCHITECTURE.md lists (the block
//! between `<!-- layers -->` and `<!-- /layers -->`, top layer first, the
//! modules of one layer on one line).
//!
//! The test reads every source file under `src/` up to its test module
//! (`#[cfg(test)]`), takes each `crate::NAME` it names — in `use` lines and
//! in paths — and fails on an arrow pointing up, naming the file, the line
//! and both layers. A module missing from the list fails too, so that a new
//! module is placed before it is used.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The layers of ARCHITECTURE.md, top first: module -> layer index.
fn layers() -> BTreeMap<String, usize> {
    let doc = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../ARCHITECTURE.md");
    let text = std::fs::read_to_string(&doc).expect("ARCHITECTURE.md at the repository root");
    let start = text
        .find("<!-- layers -->")
        .expect("a <!-- layers --> block");
    let end = text
        .find("<!-- /layers -->")
        .expect("a <!-- /layers --> end");
    let mut out = BTreeMap::new();
    let lines = text[start..end]
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty() && !l.trim_start().starts_with("```"));
    for (i, line) in lines.enumerate() {
        for m in line.split_whitespace() {
            assert!(out.insert(m.to_string(), i).is_none(), "{m} listed twice");
        }
    }
    out
}

fn sources(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

/// The top-level module a source file belongs to (`src/observe/pdf.rs` is
/// `observe`), or `None` for `lib.rs`.
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).unwrap();
    let first = rel
        .components()
        .next()?
        .as_os_str()
        .to_string_lossy()
        .to_string();
    let name = first.trim_end_matches(".rs").to_string();
    (name != "lib").then_some(name)
}

/// Every `crate::NAME` in `code`, with its line number (1-based).
fn references(code: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    for (i, line) in code.lines().enumerate() {
        let code_part = line.split("//").next().unwrap_or("");
        let mut rest = code_part;
        while let Some(k) = rest.find("crate::") {
            let after = &rest[k + "crate::".len()..];
            let name: String = after
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
                .collect();
            // `$crate::` in macros names the crate from outside, and
            // `crate::name!` a macro at the crate's root: not arrows.
            let dollar = k > 0 && rest.as_bytes()[k - 1] == b'$';
            let is_macro = after[name.len()..].starts_with('!');
            if !name.is_empty() && !dollar && !is_macro {
                out.push((i + 1, name.clone()));
            }
            // `crate::{a, b}` groups several modules.
            if name.is_empty() && after.starts_with('{') {
                let group: String = after[1..].chars().take_while(|&c| c != '}').collect();
                for part in group.split(',') {
                    let m = part.trim().split("::").next().unwrap_or("").trim();
                    if !m.is_empty() {
                        out.push((i + 1, m.to_string()));
                    }
                }
            }
            rest = &after[name.len()..];
        }
    }
    out
}

/// The arrows against the layer order, as messages.
fn violations(src: &Path, layers: &BTreeMap<String, usize>) -> Vec<String> {
    let mut files = Vec::new();
    sources(src, &mut files);
    files.sort();
    let mut bad = Vec::new();
    for file in &files {
        let Some(module) = module_of(src, file) else {
            continue;
        };
        let Some(&from) = layers.get(&module) else {
            bad.push(format!(
                "{}: module `{module}` is in no layer of ARCHITECTURE.md",
                file.display()
            ));
            continue;
        };
        let text = std::fs::read_to_string(file).unwrap();
        let code = text.split("#[cfg(test)]").next().unwrap();
        for (line, to) in references(code) {
            match layers.get(&to) {
                Some(&layer) if layer < from => bad.push(format!(
                    "{}:{line}: `{module}` (layer {from}) uses `crate::{to}` (layer {layer}, above it)",
                    file.display()
                )),
                Some(_) => {}
                None => bad.push(format!(
                    "{}:{line}: `crate::{to}` is in no layer of ARCHITECTURE.md",
                    file.display()
                )),
            }
        }
    }
    bad
}

#[test]
fn every_arrow_points_down() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let bad = violations(&src, &layers());
    assert!(
        bad.is_empty(),
        "arrows against the layers:\n{}",
        bad.join("\n")
    );
}

/// The test sees an arrow added on purpose: the engine naming the run
/// loop, and a group import of an upper module.
#[test]
fn an_upward_arrow_is_caught() {
    let layers = layers();
    let dir = std::env::temp_dir().join(format!("rodgas-layers-{}", std::process::id()));
    let src = dir.join("src");
    std::fs::create_dir_all(src.join("engine")).unwrap();
    std::fs::write(
        src.join("engine/mod.rs"),
        "use crate::kinematics::collide;\nuse crate::run::Layout;\n",
    )
    .unwrap();
    std::fs::write(
        src.join("state.rs"),
        "use crate::{noise::Noise, observe::Thermo};\n",
    )
    .unwrap();
    let bad = violations(&src, &layers);
    std::fs::remove_dir_all(&dir).unwrap();
    assert_eq!(bad.len(), 2, "{bad:#?}");
    assert!(
        bad[0].contains("`engine`") && bad[0].contains("crate::run"),
        "{}",
        bad[0]
    );
    assert!(
        bad[1].contains("`state`") && bad[1].contains("crate::observe"),
        "{}",
        bad[1]
    );
}
