//! Random bad input to the commands that read files or rotor keys (issue
//! 38, "How it is checked"): a run folder damaged in one of its files
//! (`view`, `plot`), an outline CSV or a photograph damaged (`seed`), and
//! rotor keys out of their range (`run`, `steady`, `inertia`, `config`).
//! Each case must be refused with exit status 2, naming the file or the
//! key, and change nothing on disk. Property tests with a fixed seed; the
//! run folder and the seed files are made once per test and copied.

mod common;
use common::samara;
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed, TestRunner};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn runner(cases: u32, seed: u64) -> TestRunner {
    TestRunner::new(Config {
        cases,
        rng_seed: RngSeed::Fixed(seed),
        failure_persistence: None,
        ..Config::default()
    })
}

/// Every file below `dir` (recursively) with its bytes; empty when `dir`
/// is not there.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        let Ok(rd) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in rd.flatten() {
            let p = e.path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Tokens that are not what samara writes into a numeric cell.
const NOT_NUMBERS: &[&str] = &["NaN", "inf", "-inf", "1e400", "abc", "0x10", "1.2.3"];

/// `text` with the cell `col` of data line `row` (1 = first after the
/// header, counted among the lines that are not comments) replaced.
fn with_cell(text: &str, row: usize, col: usize, token: &str) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let data: Vec<usize> = (0..lines.len())
        .filter(|&i| !lines[i].starts_with('#'))
        .collect();
    let i = data[1 + row % (data.len() - 1)];
    let mut cells: Vec<String> = lines[i].split(',').map(str::to_string).collect();
    let c = col % cells.len();
    cells[c] = token.to_string();
    lines[i] = cells.join(",");
    lines.join("\n") + "\n"
}

/// `text` with one data line cut short at one of its commas (so it has
/// fewer fields than the header), and everything after it dropped when
/// `last` (a torn final row, as a killed writer leaves) or kept.
fn torn(text: &str, row: usize, at: usize, last: bool) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let data: Vec<usize> = (0..lines.len())
        .filter(|&i| !lines[i].starts_with('#'))
        .collect();
    let i = data[1 + row % (data.len() - 1)];
    let commas: Vec<usize> = lines[i].match_indices(',').map(|(k, _)| k).collect();
    let cut = &lines[i][..commas[at % commas.len()]];
    let mut out: Vec<&str> = lines[..i].to_vec();
    out.push(cut);
    if last {
        return out.join("\n");
    }
    out.extend(&lines[i + 1..]);
    out.join("\n") + "\n"
}

/// A run folder's file damaged: `view` and `plot` refuse it, naming the
/// file, and write nothing (no `flight.html`, no figure, no report).
#[test]
fn a_damaged_run_folder_is_refused_by_view_and_plot_naming_the_file() {
    let root = tempfile::tempdir().unwrap();
    let template = root.path().join("template");
    common::short_run(&template);
    let series = std::fs::read_to_string(template.join("timeseries.csv")).unwrap();
    let summary = std::fs::read_to_string(template.join("summary.json")).unwrap();
    let config = std::fs::read_to_string(template.join("config.toml")).unwrap();
    let strategy = (
        0..6usize,
        any::<usize>(),
        any::<usize>(),
        0..NOT_NUMBERS.len(),
        any::<bool>(),
    );
    runner(96, 0x38_0001)
        .run(&strategy, |(kind, a, b, token, use_view)| {
            let case = root.path().join("case");
            let _ = std::fs::remove_dir_all(&case);
            copy_dir(&template, &case);
            // (file, damaged text, whether `view` reads the file)
            let (file, text, read_by_view) = match kind {
                0 => (
                    "timeseries.csv",
                    with_cell(&series, a, b, NOT_NUMBERS[token]),
                    true,
                ),
                1 => ("timeseries.csv", torn(&series, a, b, false), true),
                2 => ("timeseries.csv", torn(&series, a, b, true), true),
                3 => {
                    // Cut anywhere before the closing brace.
                    let end = summary.trim_end().len() - 1;
                    ("summary.json", summary[..a % end].to_string(), false)
                }
                4 => {
                    // A line that is not TOML at the start of a line.
                    let lines: Vec<&str> = config.lines().collect();
                    let at = a % (lines.len() + 1);
                    let mut l = lines.clone();
                    l.insert(at, "[broken");
                    ("config.toml", l.join("\n") + "\n", true)
                }
                _ => {
                    // A value of the wrong type for its key.
                    let keyed: Vec<(usize, &str)> = config
                        .lines()
                        .enumerate()
                        .filter(|(_, l)| l.contains(" = ") && !l.starts_with('#'))
                        .collect();
                    let (at, line) = keyed[a % keyed.len()];
                    let key = line.split(" = ").next().unwrap();
                    let mut l: Vec<String> = config.lines().map(str::to_string).collect();
                    l[at] = format!("{key} = [[1], \"x\"]");
                    ("config.toml", l.join("\n") + "\n", true)
                }
            };
            std::fs::write(case.join(file), &text).unwrap();
            let command = if use_view && read_by_view {
                "view"
            } else {
                "plot"
            };
            let before = snapshot(&case);
            let (code, _, err) = samara(&[command, s(&case)]);
            prop_assert_eq!(code, 2, "{} {} (kind {}): {}", command, file, kind, err);
            prop_assert!(err.contains(file), "{} {}: {}", command, file, err);
            prop_assert!(
                snapshot(&case) == before,
                "{} {} (kind {}): the folder changed",
                command,
                file,
                kind
            );
            Ok(())
        })
        .unwrap();
}

/// An outline damaged in one of the ways a hand edit, a spreadsheet or a
/// wrong unit leaves it: `seed` refuses it naming the file or `--outline`,
/// and makes no folder.
#[test]
fn a_damaged_outline_is_refused_naming_it_and_nothing_is_written() {
    let root = tempfile::tempdir().unwrap();
    let good = std::fs::read_to_string(common::example_seed("sycamore-a.csv")).unwrap();
    let rows: Vec<&str> = good
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .collect();
    let strategy = (
        0..5usize,
        any::<usize>(),
        any::<usize>(),
        0..NOT_NUMBERS.len(),
        0..4usize,
    );
    runner(64, 0x38_0002)
        .run(&strategy, |(kind, a, b, token, scale)| {
            let text = match kind {
                0 => with_cell(&good, a, b, NOT_NUMBERS[token]),
                1 => torn(&good, a, b, a % 2 == 0),
                2 => {
                    // Every coordinate in a unit no seed is measured in.
                    let f = [1e300, 1e-300, 1e6, 1e-6][scale];
                    let mut t = "x_mm,y_mm\n".to_string();
                    for r in &rows {
                        let (x, y) = r.split_once(',').unwrap();
                        let x: f64 = x.trim().parse().unwrap();
                        let y: f64 = y.trim().parse().unwrap();
                        t += &format!("{:e},{:e}\n", x * f, y * f);
                    }
                    t
                }
                3 => {
                    // Two points only.
                    format!(
                        "x_mm,y_mm\n{}\n{}\n",
                        rows[a % rows.len()],
                        rows[b % rows.len()]
                    )
                }
                _ => {
                    // Every point on one line across the span.
                    let mut t = "x_mm,y_mm\n".to_string();
                    for r in &rows {
                        let (_, y) = r.split_once(',').unwrap();
                        t += &format!("{},{y}\n", (a % 7) as f64);
                    }
                    t
                }
            };
            let csv = root.path().join("damaged.csv");
            std::fs::write(&csv, &text).unwrap();
            let out = root.path().join("seed");
            let mut args = vec!["seed", "--quiet", "--no-plots", "--outline", s(&csv)];
            args.extend(common::SYCAMORE_MASSES);
            args.extend(["--out", s(&out)]);
            let (code, _, err) = samara(&args);
            prop_assert_eq!(code, 2, "kind {}: {}", kind, err);
            prop_assert!(
                err.contains("damaged.csv") || err.contains("--outline"),
                "kind {}: {}",
                kind,
                err
            );
            prop_assert!(!out.exists(), "kind {}: {} was made", kind, out.display());
            Ok(())
        })
        .unwrap();
}

/// A photograph damaged (cut short, its signature or header overwritten)
/// or replaced by noise: `seed` refuses it naming the file, and makes no
/// folder.
#[test]
fn a_damaged_photograph_is_refused_naming_it_and_nothing_is_written() {
    let root = tempfile::tempdir().unwrap();
    let good = std::fs::read(common::example_seed("rendered-seed.png")).unwrap();
    let strategy = (0..4usize, 0.02..0.98f64, any::<u64>());
    runner(48, 0x38_0003)
        .run(&strategy, |(kind, fraction, bits)| {
            let bytes = match kind {
                0 => good[..(fraction * good.len() as f64) as usize].to_vec(),
                1 => {
                    let mut b = good.clone();
                    b[(bits % 8) as usize] ^= 0x5a;
                    b
                }
                2 => {
                    // The width in the header (bytes 16..20) changed: the
                    // chunk's checksum no longer matches.
                    let mut b = good.clone();
                    b[16 + (bits % 4) as usize] ^= 1 + (bits >> 8) as u8 % 255;
                    b
                }
                _ => {
                    // A valid image of noise, 200 x 120 grey levels.
                    let mut x = bits | 1;
                    let img = image::GrayImage::from_fn(200, 120, |_, _| {
                        x ^= x << 13;
                        x ^= x >> 7;
                        x ^= x << 17;
                        image::Luma([(x >> 56) as u8])
                    });
                    let mut b = Vec::new();
                    img.write_to(&mut std::io::Cursor::new(&mut b), image::ImageFormat::Png)
                        .unwrap();
                    b
                }
            };
            let png = root.path().join("damaged.png");
            std::fs::write(&png, &bytes).unwrap();
            let out = root.path().join("seed");
            let mut args = vec![
                "seed",
                "--quiet",
                "--no-plots",
                "--image",
                s(&png),
                "--mm-per-pixel",
                "0.0833333333",
            ];
            args.extend(common::SYCAMORE_MASSES);
            args.extend(["--out", s(&out)]);
            let (code, _, err) = samara(&args);
            prop_assert_eq!(code, 2, "kind {}: {}", kind, err);
            prop_assert!(err.contains("damaged.png"), "kind {}: {}", kind, err);
            prop_assert!(!out.exists(), "kind {}: {} was made", kind, out.display());
            Ok(())
        })
        .unwrap();
}

/// Rotor keys with values outside their range.
const BAD_ROTOR: &[(&str, &[&str])] = &[
    ("rotor.wings", &["0", "9", "-1", "1.5"]),
    ("rotor.dihedral_deg", &["nan", "90", "1e300", "-inf"]),
    ("rotor.fold_station", &["0", "1", "nan", "-0.5"]),
    ("rotor.fold_deg", &["nan", "200", "-inf", "1e300"]),
    ("rotor.incidence_deg", &["nan", "100", "-95", "inf"]),
    (
        "rotor.hinges",
        &[
            "[{station = 1.5, angle_deg = 10}]",
            "[{station = 0.5, angle_deg = 400}]",
            "[{station = 0.5}]",
            "3",
        ],
    ),
    ("rotor.spine.base_angle_deg", &["-1", "91", "nan", "1e300"]),
    ("rotor.spine.arc_radius_mm", &["0", "-5", "nan", "inf"]),
    ("rotor.spine.arc_hinges", &["0", "100000000", "-2", "2.5"]),
    ("rotor.spine.arc_length_mm", &["-1", "nan", "1e300", "-inf"]),
];

/// A rotor key out of its range, on the one-wing default and on the
/// three-wing example: every command that reads a configuration refuses
/// it naming the key, and writes nothing.
#[test]
fn rotor_keys_out_of_range_are_refused_by_every_command_naming_the_key() {
    let root = tempfile::tempdir().unwrap();
    let rotor = common::example_seed("three-wing-rotor.toml");
    let commands: &[&[&str]] = &[
        &["run", "--quiet", "--no-plots"],
        &["steady"],
        &["inertia"],
        &["config"],
    ];
    let strategy = (
        0..commands.len(),
        0..BAD_ROTOR.len(),
        0..4usize,
        any::<bool>(),
    );
    runner(64, 0x38_0004)
        .run(&strategy, |(c, k, v, three_wings)| {
            let (key, values) = BAD_ROTOR[k];
            let set = format!("{key}={}", values[v]);
            let out = root.path().join("out");
            let mut args: Vec<&str> = commands[c].to_vec();
            if three_wings {
                args.extend(["--config", s(&rotor)]);
            }
            args.extend(["--set", &set]);
            if c == 0 {
                args.extend(["--out", s(&out)]);
            }
            let (code, _, err) = samara(&args);
            prop_assert_eq!(code, 2, "{:?}: {}", args, err);
            prop_assert!(err.contains(key), "{:?}: {}", args, err);
            prop_assert!(!out.exists(), "{:?} wrote {}", args, out.display());
            Ok(())
        })
        .unwrap();
}
