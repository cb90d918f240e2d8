//! The library's layers (docs/ARCHITECTURE.md): a layer uses only the
//! layers below it and the foundation. This reads the sources and fails on
//! any `crate::<higher layer>` path in a lower layer.

use std::path::Path;

/// Bottom to top; the foundation (`config`, `error`, `table`) is layer 0.
const LAYERS: &[&[&str]] = &[
    &["config", "error.rs", "table", "folder.rs", "plane"],
    &["model"],
    &["flight"],
    &["stability"],
    &["studies"],
    &["present"],
];

fn names(layer: &[&str]) -> Vec<String> {
    layer
        .iter()
        .map(|n| n.trim_end_matches(".rs").to_string())
        .collect()
}

fn sources(path: &Path, out: &mut Vec<(String, String)>) {
    if path.is_dir() {
        for e in std::fs::read_dir(path).unwrap() {
            sources(&e.unwrap().path(), out);
        }
    } else if path.extension().is_some_and(|e| e == "rs") {
        out.push((
            path.display().to_string(),
            std::fs::read_to_string(path).unwrap(),
        ));
    }
}

#[test]
fn no_layer_uses_a_layer_above_it() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut checked = 0;
    let mut bad = Vec::new();
    for (i, layer) in LAYERS.iter().enumerate() {
        let above: Vec<String> = LAYERS[i + 1..].iter().flat_map(|l| names(l)).collect();
        for entry in layer.iter() {
            let mut files = Vec::new();
            sources(&src.join(entry), &mut files);
            assert!(!files.is_empty(), "{entry} holds no source");
            for (path, text) in files {
                checked += 1;
                for (n, line) in text.lines().enumerate() {
                    for up in &above {
                        if line.contains(&format!("crate::{up}")) {
                            bad.push(format!("{path}:{}: {}", n + 1, line.trim()));
                        }
                    }
                }
            }
        }
    }
    assert!(checked > 20, "only {checked} files found");
    assert!(bad.is_empty(), "upward uses:\n{}", bad.join("\n"));
}
