//! The sweep engine (resume, determinism, invalid points) and the built-in
//! studies' claims (fitted integrator order, strip convergence).

use samara::config::Config;
use samara::studies::builtin::{self, Study};
use samara::studies::engine::{Axis, Sweep, SweepOptions};
use samara::studies::evaluate::Simulate;
use samara::table::Table;
use std::path::Path;

fn small_sweep() -> Sweep {
    let base = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["analysis.stop_when_steady=true", "integrator.t_end=40"])
        .unwrap();
    Sweep {
        name: "test".into(),
        base,
        axes: vec![
            Axis::numbers("geometry.rod.mass_fraction", [0.0, 0.1, 0.2, 0.3]),
            Axis::numbers("geometry.rod.dy", [0.0, 0.3, 0.44]),
        ],
        command: "test".into(),
    }
}

/// The table without the `wall_s` column, which is a measurement.
fn content(t: &Table) -> Vec<Vec<String>> {
    let w = t.col("wall_s").unwrap();
    t.rows
        .iter()
        .map(|r| {
            r.iter()
                .enumerate()
                .filter(|(i, _)| *i != w)
                .map(|(_, c)| c.clone())
                .collect()
        })
        .collect()
}

fn file_content(dir: &Path) -> Vec<Vec<String>> {
    content(&Table::read(&dir.join("results.csv")).unwrap())
}

#[test]
fn results_do_not_depend_on_the_number_of_threads() {
    let s = small_sweep();
    let (a, b) = (tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap());
    let one = s
        .run(
            &Simulate::default(),
            a.path(),
            &SweepOptions {
                jobs: Some(1),
                fresh: true,
                ..Default::default()
            },
            &|_, _| {},
        )
        .unwrap();
    let two = s
        .run(
            &Simulate::default(),
            b.path(),
            &SweepOptions {
                jobs: Some(2),
                fresh: true,
                ..Default::default()
            },
            &|_, _| {},
        )
        .unwrap();
    assert_eq!(one.table.rows.len(), 12);
    assert_eq!(content(&one.table), content(&two.table));
    assert_eq!(file_content(a.path()), file_content(b.path()));
    // Every point has an outcome; the rod past the tip is an invalid row, not a crash.
    for r in 0..12 {
        let o = one.table.text(r, "outcome").unwrap();
        assert!(["autorotating", "not_autorotating", "diverged", "invalid"].contains(&o));
        if one.table.num(r, "geometry.rod.dy") == Some(0.44) {
            assert_eq!(o, "invalid");
            assert!(one
                .table
                .text(r, "reason")
                .unwrap()
                .contains("geometry.rod.dy"));
        }
    }
}

#[test]
fn an_interrupted_sweep_resumes_only_the_missing_points() {
    let s = small_sweep();
    let full = tempfile::tempdir().unwrap();
    let reference = s
        .run(
            &Simulate::default(),
            full.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    assert_eq!(reference.computed, 12);

    // Simulate a kill: keep the header and five finished rows, in completion
    // order (not sorted), and a last line cut in the middle.
    let dir = tempfile::tempdir().unwrap();
    s.run(
        &Simulate::default(),
        dir.path(),
        &SweepOptions::default(),
        &|_, _| {},
    )
    .unwrap();
    let path = dir.path().join("results.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cut = String::from(lines[0]);
    for l in [lines[7], lines[2], lines[11], lines[4], lines[9]] {
        cut += "\n";
        cut += l;
    }
    cut += "\n";
    cut += &lines[5][..lines[5].len() / 2];
    std::fs::write(&path, cut).unwrap();

    let resumed = s
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    assert_eq!(
        resumed.computed,
        12 - 5,
        "only the missing points are computed"
    );
    assert_eq!(file_content(dir.path()), file_content(full.path()));

    // Running it again computes nothing; --fresh computes everything.
    let again = s
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    assert_eq!(again.computed, 0);
    let fresh = s
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions {
                jobs: None,
                fresh: true,
                ..Default::default()
            },
            &|_, _| {},
        )
        .unwrap();
    assert_eq!(fresh.computed, 12);

    // Another sweep in the same folder is refused instead of mixed in.
    let mut other = small_sweep();
    other.axes[1] = Axis::numbers("geometry.rod.dy", [0.0, 0.2]);
    let e = other
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap_err();
    assert!(e.to_string().contains("--fresh"), "{e}");
}

#[test]
fn an_all_invalid_sweep_is_a_table_of_reasons() {
    let mut s = small_sweep();
    s.axes = vec![Axis::numbers("geometry.rod.dx", [-0.1, 0.8, 1.0])];
    let dir = tempfile::tempdir().unwrap();
    let o = s
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    assert!((0..3).all(|r| o.table.text(r, "outcome") == Some("invalid")));
    let text = builtin::summarize_1d(&o.table, "geometry.rod.dx", "dx");
    assert!(
        text.contains("3 invalid") && text.contains("no autorotation"),
        "{text}"
    );
}

#[test]
fn unknown_keys_are_refused_before_any_point_runs() {
    let mut s = small_sweep();
    s.axes = vec![Axis::numbers("geometry.rod.length", [1.0])];
    let dir = tempfile::tempdir().unwrap();
    let e = s
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap_err();
    assert!(
        e.is_input() && e.to_string().contains("geometry.rod.length"),
        "{e}"
    );
}

#[test]
fn timestep_study_shows_fourth_order() {
    let base = samara::config::resolve_with(Some("thesis"), &Study::Timestep.defaults(), None, &[])
        .unwrap();
    let dir = tempfile::tempdir().unwrap();
    let r = builtin::run(
        Study::Timestep,
        &base,
        dir.path(),
        &SweepOptions::default(),
        "test",
        &|_, _| {},
    )
    .unwrap();
    let orders = builtin::timestep_orders(&r.sweeps[0].table);
    for (m, state, wd) in orders {
        let (state, wd) = (state.unwrap(), wd.unwrap());
        match m.as_str() {
            "ab4" | "rk4" => {
                assert!((3.6..=4.4).contains(&state), "{m}: state order {state}");
                assert!((3.6..=4.4).contains(&wd), "{m}: w_d order {wd}");
            }
            "dp5" => assert!((4.5..=5.6).contains(&state), "{m}: state order {state}"),
            other => panic!("unexpected method {other}"),
        }
    }
    assert!(r.text.contains("fitted order"));
}

#[test]
fn strip_study_converges() {
    let base =
        samara::config::resolve_with(Some("thesis"), &Study::Strips.defaults(), None, &[]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let r = builtin::run(
        Study::Strips,
        &base,
        dir.path(),
        &SweepOptions::default(),
        "test",
        &|_, _| {},
    )
    .unwrap();
    let t = &r.sweeps[0].table;
    let at = |n: f64, k: &str| {
        let row = (0..t.rows.len())
            .find(|&i| t.num(i, "aero.strips") == Some(n))
            .unwrap();
        t.num(row, k).unwrap()
    };
    for k in ["w_d", "omega", "lambda"] {
        let reference = at(800.0, k);
        let errs: Vec<f64> = [25.0, 50.0, 100.0, 200.0, 400.0]
            .iter()
            .map(|&n| (at(n, k) - reference).abs())
            .collect();
        assert!(errs.windows(2).all(|w| w[1] < w[0]), "{k}: {errs:?}");
        assert!(errs[4] / reference.abs() < 1e-4, "{k} at N = 400");
    }
}

#[test]
fn rod_studies_give_every_point_an_outcome() {
    for study in [Study::RodMass, Study::RodPosition] {
        let base =
            samara::config::resolve_with(Some("thesis-geometry"), &study.defaults(), None, &[])
                .unwrap();
        let dir = tempfile::tempdir().unwrap();
        let r = builtin::run(
            study,
            &base,
            dir.path(),
            &SweepOptions::default(),
            "test",
            &|_, _| {},
        )
        .unwrap();
        let t = &r.sweeps[0].table;
        assert_eq!(t.rows.len(), if study == Study::RodMass { 41 } else { 378 });
        assert!((0..t.rows.len()).all(|i| !t.text(i, "outcome").unwrap().is_empty()));
        assert!(r.text.contains("autorotating"));
        // The frontier: the nominal rod (f = 0.1, dx = dy = 0) does not autorotate
        // with the exact inertia, and some rods do.
        let auto = (0..t.rows.len())
            .filter(|&i| t.text(i, "outcome") == Some("autorotating"))
            .count();
        assert!(auto > 0, "{study:?}: some point autorotates");
    }
}
