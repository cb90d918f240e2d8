//! ARCHITECTURE's "a new data set" done once, in a test: a `DataSet` is
//! one value (its columns, how a row's seed is built, its flights, its
//! calibration and row check), and `predict_rows`, `measured_cases` and
//! `calibrate` need nothing else. The flights here are synthetic: the
//! model's own predictions at known parameters, so the calibration must
//! give those parameters back (a closed loop with an exact answer).

use samara::studies::dataset::{self, Calibration, DataSet};
use samara::Config;

/// The thesis seed at the row's density ratio, with the calibrated drag
/// scale and angle shift.
fn build(v: &[f64], cal: &Calibration) -> samara::error::Result<Config> {
    // SI through a chord of 1 cm in air (a data set's seeds are measured).
    let mut cfg = Config::preset("thesis")?.with_overrides(&["units.chord_m=0.01"])?;
    cfg.fluid.density_ratio = v[0];
    cfg.aero.drag_scale = cal.get("drag_scale");
    cfg.aero.alpha_shift_deg = cal.get("alpha_shift_deg");
    Ok(cfg)
}

fn start() -> Calibration {
    Calibration {
        params: vec![
            ("drag_scale".into(), 1.0, 0.0),
            ("alpha_shift_deg".into(), 0.0, 0.0),
        ],
    }
}

fn toy(flights: &'static str) -> DataSet {
    DataSet {
        name: "toy",
        title: "the thesis seed at three density ratios (synthetic)",
        columns: &["density_ratio"],
        flights_csv: flights,
        build,
        calibration: start,
        check: |v| {
            if v[0] > 1.0 {
                Ok(())
            } else {
                Err((0, "must exceed 1".into()))
            }
        },
        along: 0,
        series: 0,
        curve_x: |v| v[0],
        curve_x_label: "density ratio",
    }
}

#[test]
fn a_data_set_in_one_value_calibrates_back_to_the_parameters_that_made_its_flights() {
    let truth = start().with(&[0.8, 1.5]);
    let rows = "density_ratio\n150\n300\n600\n";
    let blank = toy(rows);
    let (_, cases) = dataset::read_rows(&blank, rows, "rows.csv").unwrap();
    let made = dataset::predict_rows(&blank, &cases, &truth).unwrap();
    let mut csv = String::from("density_ratio,descent_m_s,rotation_hz\n");
    for (c, p) in cases.iter().zip(&made) {
        assert_eq!(p.outcome, "autorotating", "{c:?}");
        csv += &format!("{},{:?},{:?}\n", c.values[0], p.descent_m_s, p.rotation_hz);
    }
    let ds = toy(Box::leak(csv.into_boxed_str()));
    let measured = dataset::measured_cases(&ds).unwrap();
    assert_eq!(measured.len(), 3);
    let fit = dataset::calibrate(&ds, &measured, &start(), &|_, _| {}).unwrap();
    let got: Vec<f64> = fit.calibration.params.iter().map(|p| p.1).collect();
    assert!(
        (got[0] - 0.8).abs() < 1e-4 && (got[1] - 1.5).abs() < 1e-3,
        "{got:?} (chi2 {})",
        fit.chi2
    );
    assert!(fit.chi2 < 1e-6, "chi2 {}", fit.chi2);
    assert_eq!(fit.dof, 4);
}
