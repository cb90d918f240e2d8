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
