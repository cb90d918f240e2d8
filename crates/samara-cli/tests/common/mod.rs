//! Shared by the end-to-end tests: run the built `samara` binary.

use std::process::Command;

/// Runs `samara` with `args`: exit status, stdout, stderr.
pub fn samara(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(args)
        .output()
        .expect("run samara");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A short complete run (t_end = 2, no figures) into `dir`.
#[allow(dead_code)] // not every test file needs one
pub fn short_run(dir: &std::path::Path) {
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--set",
        "integrator.t_end=2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
}
