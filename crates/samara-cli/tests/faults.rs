//! Faults a user can provoke: each test reproduces one way samara could lose
//! data, mislead, or exhaust the machine, and checks that it does not.

mod common;
use common::samara;
use std::time::Instant;

/// The case that once wrote 77 GB: `dt = 1e-9` to `t_end = 0.3` is 3e8
/// steps. It must be refused up front, naming the key, with nothing written.
#[test]
fn a_run_of_hundreds_of_millions_of_steps_is_refused_before_writing() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let clock = Instant::now();
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "integrator.t_end=0.3",
        "--set",
        "integrator.dt=1e-9",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("integrator.dt"), "{err}");
    assert!(err.contains("integrator.max_steps"), "{err}");
    assert!(!out.exists(), "nothing may be written");
    // Not a timing assertion on the product: a refusal that ran the
    // 3e8 steps would take minutes, a refusal up front well under 30 s.
    assert!(clock.elapsed().as_secs() < 30);
}

/// Within the step budget but over the output budget: 6e7 samples of
/// about 800 bytes is about 48 GB.
#[test]
fn a_run_whose_series_would_be_tens_of_gigabytes_is_refused_with_the_estimate() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "integrator.dt=1e-6",
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("integrator.output_every"), "{err}");
    assert!(err.contains("output.max_bytes"), "{err}");
    assert!(err.contains("48.0 GB"), "the estimate: {err}");
    assert!(!out.exists(), "nothing may be written");
}

/// The budget is the user's to raise: with it raised, the same series is
/// refused only by the step budget, and a small series under a small
/// budget runs.
#[test]
fn the_output_budget_is_a_setting() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "integrator.t_end=1",
        "--set",
        "output.max_bytes=10000",
    ]);
    // 1 / 0.01 = 100 steps: at most 102 samples of 40 cells of 20 bytes.
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("81.6 kB"), "{err}");
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--out",
        out.to_str().unwrap(),
        "--set",
        "integrator.t_end=1",
        "--set",
        "output.max_bytes=100000",
    ]);
    assert_eq!(code, 0, "{err}");
    let size = std::fs::metadata(out.join("timeseries.csv")).unwrap().len();
    assert!(size <= 100_000, "{size}");
}
