//! Small things a newcomer trips over, each pinned by a test.

mod common;
use common::samara;

#[test]
fn plot_of_a_missing_folder_is_bad_input() {
    let (code, _, err) = samara(&["plot", "/nonexistent/samara"]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("neither a run folder"), "{err}");
}

#[test]
fn plot_of_a_folder_of_results_draws_continuations_too_and_counts_in_words() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path();
    let run = out.join("run-a");
    let cont = out.join("continue-a");
    let (code, _, err) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--set",
        "integrator.t_end=2",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, _, err) = samara(&[
        "continue",
        "--param",
        "geometry.rod.dx=0:0.05",
        "--no-plots",
        "--out",
        cont.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, stdout, err) = samara(&["plot", out.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("continue-a: 1 figure,"), "{stdout}");
    assert!(stdout.contains("run-a: 5 figures,"), "{stdout}");
}

#[test]
fn regime_of_a_run_folder_says_it_is_not_a_sweep_folder() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("run");
    let (code, _, _) = samara(&[
        "run",
        "--quiet",
        "--no-plots",
        "--set",
        "integrator.t_end=2",
        "--out",
        run.to_str().unwrap(),
    ]);
    assert_eq!(code, 0);
    let (code, _, err) = samara(&["regime", run.to_str().unwrap()]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a sweep folder"), "{err}");
    assert!(err.matches("os error").count() <= 1, "{err}");
}

#[test]
fn help_texts_say_what_the_commands_do() {
    let (_, help, _) = samara(&["study", "--help"]);
    assert!(help.contains("out/study-<name>-<case>"), "{help}");
    let (_, help, _) = samara(&["help"]);
    assert!(
        help.contains("steady, oscillating, unresolved or none"),
        "{help}"
    );
}
