//! The README's examples, run. Every ```` ```console ```` block of
//! README.md is a script: lines starting with `$ samara` are commands, the
//! lines after each one the output it must print (stdout, trailing spaces
//! ignored). In the expected text `[..]` stands for any part of a line (a
//! timing, a path) and a line `...` for any number of lines the README
//! leaves out. Each block runs in its own empty folder (with a copy of
//! `examples/seeds/`), so its `out/` folders go there; a block indented
//! in a list item counts as well. A change that alters an example's
//! output fails here until the README shows the new output.

use std::path::Path;
use std::process::Command;

struct Step {
    line: usize,
    args: Vec<String>,
    expected: Vec<String>,
}

fn console_blocks(readme: &str) -> Vec<Vec<Step>> {
    let mut blocks = Vec::new();
    let mut current: Option<Vec<Step>> = None;
    // A block inside a list item is indented: its fence's indentation is
    // taken off every line of it.
    let mut indent = 0;
    for (i, line) in readme.lines().enumerate() {
        let line = line.trim_end();
        let fence = line.trim_start();
        match (&mut current, fence) {
            (None, "```console") => {
                indent = line.len() - fence.len();
                current = Some(Vec::new());
            }
            (Some(_), "```") => blocks.push(current.take().unwrap()),
            (Some(steps), _) => {
                let l = match line.get(..indent) {
                    Some(lead) if lead.trim().is_empty() => &line[indent..],
                    _ => line.trim_start(),
                };
                if let Some(cmd) = l.strip_prefix("$ ") {
                    let mut words = cmd.split_whitespace().map(str::to_string);
                    assert_eq!(
                        words.next().as_deref(),
                        Some("samara"),
                        "README line {}",
                        i + 1
                    );
                    steps.push(Step {
                        line: i + 1,
                        args: words.collect(),
                        expected: Vec::new(),
                    });
                } else if let Some(step) = steps.last_mut() {
                    if !(l.is_empty() && step.expected.is_empty()) {
                        step.expected.push(l.to_string());
                    }
                } else {
                    panic!("README line {}: output before any command", i + 1);
                }
            }
            (None, _) => {}
        }
    }
    assert!(current.is_none(), "an unclosed console block");
    // A blank line that separates two commands is not output.
    for step in blocks.iter_mut().flatten() {
        while step.expected.last().is_some_and(|l| l.is_empty()) {
            step.expected.pop();
        }
    }
    blocks
}

/// One line against a pattern with `[..]` wildcards.
fn line_matches(pattern: &str, line: &str) -> bool {
    let parts: Vec<&str> = pattern.split("[..]").collect();
    if parts.len() == 1 {
        return pattern == line;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !line.starts_with(first) || !line[first.len()..].ends_with(last) {
        return false;
    }
    let mut rest = &line[first.len()..line.len() - last.len()];
    for part in &parts[1..parts.len() - 1] {
        match rest.find(part) {
            Some(at) => rest = &rest[at + part.len()..],
            None => return false,
        }
    }
    true
}

/// Lines against patterns, where a pattern line `...` takes any lines.
fn lines_match(pattern: &[String], lines: &[&str]) -> bool {
    match pattern.split_first() {
        None => lines.is_empty(),
        Some((p, rest)) if p == "..." => (0..=lines.len()).any(|k| lines_match(rest, &lines[k..])),
        Some((p, rest)) => {
            !lines.is_empty() && line_matches(p, lines[0]) && lines_match(rest, &lines[1..])
        }
    }
}

#[test]
fn readme_examples_print_what_the_readme_shows() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let readme = std::fs::read_to_string(root.join("README.md")).unwrap();
    let blocks = console_blocks(&readme);
    let steps: usize = blocks.iter().map(Vec::len).sum();
    assert!(steps >= 8, "only {steps} README examples found");
    let mut failures = Vec::new();
    for block in &blocks {
        let dir = tempfile::tempdir().unwrap();
        // The example seeds, at the paths the README names.
        let seeds = dir.path().join("examples/seeds");
        std::fs::create_dir_all(&seeds).unwrap();
        for e in std::fs::read_dir(root.join("examples/seeds"))
            .unwrap()
            .flatten()
        {
            std::fs::copy(e.path(), seeds.join(e.file_name())).unwrap();
        }
        for step in block {
            let out = Command::new(env!("CARGO_BIN_EXE_samara"))
                .args(&step.args)
                .current_dir(dir.path())
                .output()
                .unwrap();
            let stdout = String::from_utf8_lossy(&out.stdout);
            let lines: Vec<&str> = stdout.lines().map(str::trim_end).collect();
            if !out.status.success() || !lines_match(&step.expected, &lines) {
                failures.push(format!(
                    "README line {}: `samara {}` (exit {:?}) printed\n{}\n--- the README shows\n{}\n",
                    step.line,
                    step.args.join(" "),
                    out.status.code(),
                    stdout,
                    step.expected.join("\n")
                ));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

#[test]
fn the_matcher_elides_and_redacts_as_documented() {
    let p = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    assert!(lines_match(
        &p(&["a [..] c", "...", "z"]),
        &["a b c", "x", "y", "z"]
    ));
    assert!(lines_match(&p(&["a", "...", "z"]), &["a", "z"]));
    assert!(!lines_match(&p(&["a", "z"]), &["a", "y", "z"]));
    assert!(!lines_match(&p(&["a [..] c"]), &["a b d"]));
    assert!(line_matches("t = [..] ms ([..])", "t = 4.2 ms (x)"));
    assert!(!line_matches("t = [..] ms", "t = 4.2 s"));
}
