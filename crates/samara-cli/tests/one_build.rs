//! Issue 40, item 15: `./scripts/test.sh` right after `cargo build
//! --release` recompiles none of the dependencies. Cargo builds a crate
//! again whenever it is asked for another set of its features, and the
//! test build asks for more (dev-dependencies, the Python crate's
//! dependencies, their proc-macros); the `workspace-hack` crate, written
//! by `cargo hakari generate`, asks for the union in every build.
//!
//! This test compares the features `cargo tree` resolves for the release
//! build of the binary (normal and build dependencies of `samara-cli`)
//! with those of the whole workspace's test build, crate by crate: a new
//! dependency or feature that splits them fails here, with the command
//! that mends it.

use std::collections::BTreeMap;
use std::process::Command;

/// `package version -> features` of `cargo tree` with `args`.
fn features(args: &[&str]) -> BTreeMap<String, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args(["tree", "--offline", "--locked", "--prefix", "none"])
        .args(["-f", "{p} {f}"])
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(
        out.status.success(),
        "cargo tree {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let mut m = BTreeMap::new();
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let line = line.trim_end_matches(" (*)");
        let mut parts = line.splitn(3, ' ');
        let (Some(name), Some(version)) = (parts.next(), parts.next()) else {
            continue;
        };
        // A workspace crate's line carries its path in parentheses.
        let rest = parts.next().unwrap_or("");
        let feats = rest
            .rsplit_once(") ")
            .map_or(rest, |(_, f)| f)
            .trim_start_matches('(');
        m.insert(format!("{name} {version}"), feats.to_string());
    }
    m
}

#[test]
fn the_test_build_asks_no_dependency_for_other_features_than_the_release_build() {
    let release = features(&["-e", "normal,build", "-p", "samara-cli"]);
    let tests = features(&["--workspace"]);
    assert!(release.len() > 50, "{} crates", release.len());
    // The features are read (serde is asked for its derive macros).
    let serde = release
        .iter()
        .find(|(k, _)| k.starts_with("serde v"))
        .expect("serde is a dependency");
    assert!(serde.1.split(',').any(|f| f == "derive"), "{serde:?}");
    let split: Vec<String> = release
        .iter()
        .filter_map(|(k, f)| {
            let t = tests.get(k)?;
            (t != f).then(|| format!("{k}: release [{f}], tests [{t}]"))
        })
        .collect();
    assert!(
        split.is_empty(),
        "the test build would compile these again with other features; run `cargo hakari \
         generate` (cargo install cargo-hakari) and commit crates/workspace-hack:\n{}",
        split.join("\n")
    );
}
