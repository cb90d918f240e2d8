//! Tests of the sweep engine: the order of the points, the record of a
//! run of integers, and a resumed file put back in point order.

use super::*;

#[test]
fn points_enumerate_first_axis_slowest() {
    let s = Sweep {
        name: "t".into(),
        base: Config::default(),
        axes: vec![
            Axis::numbers("a.b", [1.0, 2.0]),
            Axis::numbers("c.d", [10.0, 20.0, 30.0]),
        ],
        command: String::new(),
    };
    assert_eq!(s.len(), 6);
    let p = s.point(4);
    assert_eq!((p[0].as_float(), p[1].as_float()), (Some(2.0), Some(20.0)));
}

/// A cheap evaluator: the seed's square, and a cell with a comma and
/// quotes (so rows are not all alike in length and CSV quoting shows).
struct Square;
impl Evaluator for Square {
    fn name(&self) -> String {
        "square".into()
    }
    fn columns(&self) -> Vec<String> {
        vec!["square".into(), "note".into()]
    }
    fn evaluate(&self, cfg: Result<Config>) -> Vec<String> {
        let s = cfg.map(|c| c.wind.seed).unwrap_or(0);
        vec![
            (s * s).to_string(),
            format!("\"q\",{}", "x".repeat((s % 7) as usize)),
        ]
    }
}

fn seeds(n: usize) -> Sweep {
    Sweep {
        name: "t".into(),
        base: Config::default(),
        axes: vec![Axis::integers("wind.seed", 5, n)],
        command: String::new(),
    }
}

fn without_timing(path: &Path) -> Vec<Vec<String>> {
    let t = Table::read(path).unwrap();
    t.rows
        .into_iter()
        .map(|mut r| {
            r.pop();
            r
        })
        .collect()
}

#[test]
fn a_run_of_integers_is_recorded_by_its_ends_and_checked_at_them() {
    let s = seeds(3_000_000);
    assert_eq!(s.checked_len().unwrap(), 3_000_000);
    assert_eq!(s.point(2_999_999)[0], toml::Value::Integer(3_000_004));
    let json = serde_json::to_string(&s.axes).unwrap();
    assert_eq!(
        json,
        r#"[{"key":"wind.seed","values":{"start":5,"count":3000000}}]"#
    );
    let back =
        Values::from_json(&serde_json::from_str::<serde_json::Value>(&json).unwrap()[0]["values"]);
    assert_eq!(back, s.axes[0].values);
    s.check_keys().unwrap();
    // The last value is checked too: past i64 it is no integer at all.
    let far = Sweep {
        axes: vec![Axis::integers("wind.seed", i64::MAX, 2)],
        ..seeds(1)
    };
    assert_eq!(far.axes[0].values.get(1), None);
}

#[test]
fn a_resumed_file_in_any_order_with_a_torn_line_ends_in_point_order() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    let s = seeds(2500);
    let opts = SweepOptions {
        jobs: Some(2),
        ..Default::default()
    };
    let whole = s.run_to_file(&Square, &a, &opts, &|_, _| {}).unwrap();
    assert_eq!((whole.rows, whole.computed), (2500, 2500));
    let reference = without_timing(&whole.results);
    let idx: Vec<usize> = reference.iter().map(|r| r[0].parse().unwrap()).collect();
    assert_eq!(idx, (0..2500).collect::<Vec<_>>());
    assert_eq!(reference[7][2], "144");
    // Keep every third row, backwards, then half a row: what a killed
    // run with other threads could leave.
    std::fs::create_dir_all(&b).unwrap();
    std::fs::copy(a.join("sweep.json"), b.join("sweep.json")).unwrap();
    std::fs::copy(a.join(".samara-folder"), b.join(".samara-folder")).ok();
    let text = std::fs::read_to_string(&whole.results).unwrap();
    let mut lines: Vec<&str> = text.lines().collect();
    let head = lines.remove(0);
    let mut kept: Vec<&str> = lines.iter().step_by(3).copied().collect();
    kept.reverse();
    let torn = &lines[1][..lines[1].len() / 2];
    std::fs::write(
        b.join("results.csv"),
        format!("{head}\n{}\n{torn}", kept.join("\n")),
    )
    .unwrap();
    let resumed = s.run_to_file(&Square, &b, &opts, &|_, _| {}).unwrap();
    assert_eq!(resumed.computed, 2500 - kept.len());
    assert_eq!(without_timing(&resumed.results), reference);
    assert!(std::fs::read_dir(&b).unwrap().all(|e| !e
        .unwrap()
        .file_name()
        .to_string_lossy()
        .ends_with(".tmp")));
}

#[test]
fn an_ensemble_point_is_the_base_with_its_wind_seed_as_an_override_gives() {
    let base = Config::preset("thesis")
        .unwrap()
        .with_overrides(&[
            "wind.model=log",
            "wind.u_star=0.5",
            "wind.turbulence=ou",
            "release.height=50",
        ])
        .unwrap();
    let axis = Axis::integers("wind.seed", 0, 10);
    for s in [0i64, 1, 7, 123_456_789, i64::MAX] {
        let fast = point_config(
            &base,
            std::slice::from_ref(&axis),
            &[toml::Value::Integer(s)],
        );
        let slow = base.with_overrides(&[format!("wind.seed={s}")]);
        assert_eq!(fast.unwrap(), slow.unwrap(), "wind.seed = {s}");
    }
    // What no flight can have is refused as the override refuses it.
    let fast = point_config(
        &base,
        std::slice::from_ref(&axis),
        &[toml::Value::Integer(-1)],
    );
    let slow = base.with_overrides(&["wind.seed=-1"]);
    assert_eq!(fast.unwrap_err().to_string(), slow.unwrap_err().to_string());
}
