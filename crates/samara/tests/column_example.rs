//! Issue 41, item 8: a new column of `timeseries.csv` written once, in this
//! file alone, as ARCHITECTURE.md's "A new column" says (in the library it
//! is one entry of `flight::output::TIMESERIES` in the file that computes
//! it). Nothing else names it, and the header, the rows, the columns kept
//! in memory, the size estimate and the 3-D viewer all take it up.
//!
//! The columns are the speed `|u|` relative to the ground and the same in
//! m/s; the test checks each against the velocity columns the run writes
//! beside them (the same numbers, so to the last bit but for the
//! reading of the decimals back).

use linkme::distributed_slice;
use samara::config::Config;
use samara::flight::output::{
    column_names, estimated_timeseries_bytes, Column, ColumnGroup, RunWriter, TimeseriesColumns,
    Value, BYTES_PER_CELL, TIMESERIES,
};
use samara::flight::sim;
use samara::present::viewer;
use samara::table::Table;

/// The speed, `√(u² + v² + w²)`, written the same way as the test reads it.
fn speed(u: [f64; 3]) -> f64 {
    (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt()
}

#[distributed_slice(TIMESERIES)]
static SPEED: ColumnGroup = ColumnGroup {
    place: 500,
    columns: &[Column {
        name: "example_speed",
        value: Value::Plain(|f| Some(speed(f.state.u_lab.into()))),
        viewer: true,
    }],
};

#[distributed_slice(TIMESERIES)]
static SPEED_SI: ColumnGroup = ColumnGroup {
    place: 2000,
    columns: &[Column {
        name: "example_speed_m_s",
        value: Value::Si(|f, s| Some(speed(f.state.u_lab.into()) * s.velocity_m_s)),
        viewer: false,
    }],
};

fn column(t: &Table, name: &str) -> Vec<f64> {
    (0..t.rows.len())
        .map(|r| t.num(r, name).expect(name))
        .collect()
}

#[test]
fn a_column_declared_in_one_file_is_written_kept_estimated_and_played() {
    let plain = column_names(false);
    let all = column_names(true);
    // Placed after the state's columns and before the SI ones; its SI
    // twin last, and only with `[units]`.
    let k = plain.iter().position(|n| *n == "example_speed").unwrap();
    assert_eq!((k, plain[k - 1]), (plain.len() - 1, "tip_z"));
    assert!(!plain.contains(&"example_speed_m_s"));
    assert_eq!(all.last(), Some(&"example_speed_m_s"));
    assert_eq!(all[k + 1], "t_s");

    let cfg = Config::preset("thesis")
        .unwrap()
        .with_overrides(&["units.chord_m=0.01", "integrator.t_end=20"])
        .unwrap();
    let seed = samara::Seed::from_config(&cfg).unwrap();
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("run");
    let mut w = RunWriter::create(&dir, &cfg).unwrap();
    let r = sim::simulate(&seed, &cfg, &mut w).unwrap();
    w.finish(&cfg, &seed, &r).unwrap();

    // The file: the header in the declared order, the values from the
    // sample.
    let t = Table::read(&dir.join("timeseries.csv")).unwrap();
    assert_eq!(t.header, all);
    let (u, v, ww) = (column(&t, "u"), column(&t, "v"), column(&t, "w"));
    let got = column(&t, "example_speed");
    let si = column(&t, "example_speed_m_s");
    let scale = samara::flight::output::scales_of(&cfg)
        .unwrap()
        .unwrap()
        .velocity_m_s;
    assert!(t.rows.len() > 100);
    for i in 0..t.rows.len() {
        let want = speed([u[i], v[i], ww[i]]);
        assert!(
            (got[i] - want).abs() <= 4e-16 * want,
            "row {i}: {} vs {want}",
            got[i]
        );
        assert!((si[i] - want * scale).abs() <= 1e-15 * want * scale);
    }

    // In memory, as the figures and Python take it.
    let mut kept = TimeseriesColumns::new(&cfg).unwrap();
    sim::simulate(&seed, &cfg, &mut kept).unwrap();
    assert_eq!(kept.names, all);
    let i = all.iter().position(|n| *n == "example_speed").unwrap();
    assert_eq!(kept.values[i].len(), t.rows.len());
    assert!((kept.values[i][7] - got[7]).abs() <= 4e-16 * got[7]);

    // The size estimate counts it.
    let per_row = estimated_timeseries_bytes(&cfg) / cfg.integrator.output_samples();
    assert_eq!(per_row, all.len() as f64 * BYTES_PER_CELL);

    // The viewer plays it, as its declaration asks.
    let data = viewer::run_data(&dir).unwrap();
    let frames = data["frames"]["example_speed"].as_array().unwrap();
    let first = frames[0].as_f64().unwrap();
    assert!(
        (first - got[0]).abs() <= 1e-6 * got[0].max(1e-3),
        "{first} vs {}",
        got[0]
    );
    assert!(data["frames"].get("example_speed_m_s").is_none());
}
