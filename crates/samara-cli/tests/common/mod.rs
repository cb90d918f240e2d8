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

/// The weighings of the README's Sycamore A example (its nut and vein
/// assumed), as `samara seed` flags.
#[allow(dead_code)] // not every test file needs them
pub const SYCAMORE_MASSES: [&str; 14] = [
    "--mass-mg",
    "232",
    "--nut-length-mm",
    "10",
    "--nut-width-mm",
    "7",
    "--nut-thickness-mm",
    "4.5",
    "--nut-mass-mg",
    "140",
    "--vein-diameter-mm",
    "0.8",
    "--vein-share",
    "0.7",
];

/// A file of `examples/seeds`.
#[allow(dead_code)]
pub fn example_seed(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/seeds")
        .join(name)
}

/// A two-key design search of `thesis-geometry` under a constraint (the
/// rod's offset and mass share, coning below 40°), as `optimize` flags.
#[allow(dead_code)]
pub const ROD_SEARCH: [&str; 8] = [
    "--preset",
    "thesis-geometry",
    "--bounds",
    "geometry.rod.dx=0:0.3",
    "--bounds",
    "geometry.rod.mass_fraction=0:0.5",
    "--constraint",
    "beta_deg<40",
];

/// A fit of the sinusoidal polar's amplitude and `C_m` to Green's *Acer
/// saccharum*, as `fit` flags.
#[allow(dead_code)]
pub const SUGAR_MAPLE_FIT: [&str; 6] = [
    "--set",
    "aero.polar=sinusoidal",
    "--free",
    "aero.sinusoidal.a,aero.cm",
    "--measured",
    "Acer saccharum",
];

/// Makes `cmd` run as on a full disk: no file it writes may grow past
/// `bytes` (`RLIMIT_FSIZE`), and a write beyond that fails with "File too
/// large" instead of killing the process.
#[cfg(target_os = "linux")]
#[allow(dead_code)] // not every test file needs one
pub fn limit_file_size(cmd: &mut Command, bytes: u64) {
    use std::os::unix::process::CommandExt;
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        cmd.pre_exec(move || {
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            let lim = libc::rlimit {
                rlim_cur: bytes as libc::rlim_t,
                rlim_max: bytes as libc::rlim_t,
            };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &lim) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            Ok(())
        });
    }
}
