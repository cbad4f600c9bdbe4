//! docs/architecture.md is true: its table of crates is the rule every crate's `Cargo.toml`
//! follows (the `fractrack-*` crates each one imports, its layer), and it names every crate of
//! the workspace.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// One row of the table: the crate's layer and the crates it may import (short names).
struct Row {
    path: PathBuf,
    layer: u32,
    imports: BTreeSet<String>,
}

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The table of docs/architecture.md, by crate name.
fn documented() -> BTreeMap<String, Row> {
    let text = std::fs::read_to_string(root().join("docs/architecture.md")).unwrap();
    let mut rows = BTreeMap::new();
    for line in text.lines() {
        let cells: Vec<&str> = line.split('|').map(str::trim).collect();
        // | `name` | `path` or root (`src/`) | layer | no_std | imports | why |
        if cells.len() < 7 || !cells[1].starts_with("`fractrack") {
            continue;
        }
        let name = cells[1].trim_matches('`').to_owned();
        let path = if cells[2].starts_with("root") {
            root()
        } else {
            root().join(cells[2].trim_matches('`'))
        };
        let layer: u32 = cells[3]
            .parse()
            .unwrap_or_else(|_| panic!("{name}: layer {:?} is not a number", cells[3]));
        let imports = if cells[5] == "–" {
            BTreeSet::new()
        } else {
            cells[5]
                .split(',')
                .map(|s| format!("fractrack-{}", s.trim()))
                .collect()
        };
        rows.insert(
            name,
            Row {
                path,
                layer,
                imports,
            },
        );
    }
    rows
}

/// The `fractrack-*` crates of `[dependencies]` (optional ones included) of a manifest.
fn dependencies(manifest: &Path) -> BTreeSet<String> {
    let text = std::fs::read_to_string(manifest).unwrap();
    let value: toml::Value = toml::from_str(&text).unwrap();
    value
        .get("dependencies")
        .and_then(toml::Value::as_table)
        .map(|t| {
            t.keys()
                .filter(|k| k.starts_with("fractrack-"))
                .cloned()
                .collect()
        })
        .unwrap_or_default()
}

#[test]
fn every_crate_imports_what_the_architecture_page_says_and_only_downwards() {
    let rows = documented();
    assert!(rows.len() >= 11, "the table lists {} crates", rows.len());
    for (name, row) in &rows {
        let deps = dependencies(&row.path.join("Cargo.toml"));
        assert_eq!(
            deps, row.imports,
            "{name}: Cargo.toml's fractrack dependencies (left) are not docs/architecture.md's (right)"
        );
        for dep in &deps {
            let lower = rows
                .get(dep)
                .unwrap_or_else(|| panic!("{name} imports {dep}, which the table does not list"));
            assert!(
                lower.layer < row.layer,
                "{name} (layer {}) imports {dep} (layer {}): imports point down only",
                row.layer,
                lower.layer
            );
        }
    }
}

#[test]
fn the_architecture_page_names_every_crate_of_the_workspace() {
    let rows = documented();
    let mut on_disk = vec!["fractrack".to_owned()];
    for entry in std::fs::read_dir(root().join("crates")).unwrap() {
        let manifest = entry.unwrap().path().join("Cargo.toml");
        if let Ok(text) = std::fs::read_to_string(&manifest) {
            let value: toml::Value = toml::from_str(&text).unwrap();
            if let Some(name) = value
                .get("package")
                .and_then(|p| p.get("name"))
                .and_then(toml::Value::as_str)
            {
                on_disk.push(name.to_owned());
            }
        }
    }
    for name in &on_disk {
        assert!(
            rows.contains_key(name),
            "{name} is missing from docs/architecture.md"
        );
    }
    assert_eq!(
        rows.len(),
        on_disk.len(),
        "the table lists a crate that does not exist"
    );
}

#[test]
fn the_report_never_depends_on_the_simulator_or_the_study() {
    let deps = dependencies(&root().join("crates/report/Cargo.toml"));
    for forbidden in ["fractrack-sim", "fractrack-study", "fractrack-control"] {
        assert!(
            !deps.contains(forbidden),
            "fractrack-report depends on {forbidden}"
        );
    }
}
