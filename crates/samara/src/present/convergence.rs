//! Convergence figures of the timestep and strips studies: errors against
//! the step or strip count on log-log axes with fitted slopes.

use super::*;
use crate::error::Result;
use plotters::coord::Shift;
use std::path::Path;

/// Log-log error against time step, per method, with the fitted slopes.
pub(crate) fn timestep_figure(dir: &Path, d: &SweepData) -> Result<FigureInfo> {
    let t = &d.table;
    let methods: Vec<String> = {
        let mut m: Vec<String> = Vec::new();
        for r in 0..t.rows.len() {
            if let Some(x) = t.text(r, "integrator.method") {
                if !m.iter().any(|y| y == x) {
                    m.push(x.to_string());
                }
            }
        }
        m
    };
    let orders = crate::studies::builtin::timestep_orders(t);
    // Per method: (name, state errors, steady w_d errors) against dt.
    type Errors = (String, Vec<(f64, f64)>, Vec<(f64, f64)>);
    let series: Vec<Errors> = methods
        .iter()
        .map(|m| {
            let pick = |col: &str| {
                (0..t.rows.len())
                    .filter(|&r| t.text(r, "integrator.method") == Some(m.as_str()))
                    .filter_map(|r| Some((t.num(r, "integrator.dt")?, t.num(r, col)?)))
                    .filter(|&(_, e)| e > 0.0)
                    .collect::<Vec<_>>()
            };
            (m.clone(), pick("err_state_t10"), pick("err_w_d"))
        })
        .collect();
    let name = "timestep-errors";
    let info = render!(dir, name, (1100, 560), |root| {
        let parts = root.split_evenly((1, 2));
        let mut panels = Vec::new();
        for (k, (title, which)) in [
            ("error of the state at t = 10", 1usize),
            ("error of the steady w_d", 2),
        ]
        .iter()
        .enumerate()
        {
            let all: Vec<(f64, f64)> = series
                .iter()
                .flat_map(|s| {
                    if *which == 1 {
                        s.1.clone()
                    } else {
                        s.2.clone()
                    }
                })
                .collect();
            let (x0, x1, y0, y1) = range_of([all.as_slice()]);
            if !x0.is_finite() {
                continue;
            }
            let mut chart = log_error_chart(&parts[k], title, "dt [sqrt(c/g)]", (x0, x1, y0, y1))?;
            for (n, (m, a, b)) in series.iter().enumerate() {
                let pts = if *which == 1 { a } else { b };
                let color = [BLUE_, ORANGE_, GREEN_, PURPLE_][n % 4];
                let order =
                    orders.iter().find(|o| &o.0 == m).and_then(
                        |o| {
                            if *which == 1 {
                                o.1
                            } else {
                                o.2
                            }
                        },
                    );
                let label = match order {
                    Some(o) => format!("{m} (slope {o:.2})"),
                    None => m.clone(),
                };
                dotted_line(&mut chart, pts, color, &label)?;
            }
            legend(&mut chart, SeriesLabelPosition::LowerRight)?;
            let (xr, yr) = chart.plotting_area().get_pixel_range();
            panels.push(Panel::at(
                title,
                (xr, yr),
                [x0 * 0.8, x1 * 1.25],
                [y0 * 0.3, y1 * 3.0],
                true,
                [y0, y1],
            ));
        }
        Ok(FigureInfo {
            name: name.into(),
            caption: "Time-step study: errors against dt on log axes, per integrator, with fitted slopes (the order)".into(),
            panels,
            masked: vec![],
            invalid: vec![],
        })
    });
    Ok(info)
}

/// Error against strip count (log-log) relative to the largest N.
pub(crate) fn strips_figure(dir: &Path, d: &SweepData) -> Result<FigureInfo> {
    let t = &d.table;
    let n = t.rows.len();
    let reference = (0..n).rev().find(|&r| outcome(t, r) == "autorotating");
    let series: Vec<(&str, Vec<(f64, f64)>)> = ["w_d", "omega", "lambda"]
        .iter()
        .map(|&k| {
            let pts = match reference {
                Some(rr) => {
                    let rv = t.num(rr, k).unwrap_or(f64::NAN);
                    (0..rr)
                        .filter(|&r| outcome(t, r) == "autorotating")
                        .filter_map(|r| {
                            Some((
                                t.num(r, "aero.strips")?,
                                (t.num(r, k)? - rv).abs() / rv.abs(),
                            ))
                        })
                        .filter(|&(_, e)| e > 0.0)
                        .collect()
                }
                None => Vec::new(),
            };
            (k, pts)
        })
        .collect();
    let name = "strips-errors";
    let info = render!(dir, name, (900, 520), |root| {
        let all: Vec<(f64, f64)> = series.iter().flat_map(|s| s.1.clone()).collect();
        let (x0, x1, y0, y1) = range_of([all.as_slice()]);
        let (x0, x1, y0, y1) = if x0.is_finite() {
            (x0, x1, y0, y1)
        } else {
            (1.0, 10.0, 1e-6, 1.0)
        };
        let mut chart = log_error_chart(
            root,
            "strip count: relative error against the largest N",
            "strips N [-]",
            (x0, x1, y0, y1),
        )?;
        for (n, (k, pts)) in series.iter().enumerate() {
            let color = [BLUE_, ORANGE_, GREEN_][n % 3];
            dotted_line(&mut chart, pts, color, k)?;
        }
        legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        let (xr, yr) = chart.plotting_area().get_pixel_range();
        Ok(FigureInfo {
            name: name.into(),
            caption: "Strip study: relative error of the steady w_d, Omega and lambda against the largest N".into(),
            panels: vec![Panel::at("strips", (xr, yr), [x0 * 0.8, x1 * 1.25], [y0 * 0.3, y1 * 3.0], true, [y0, y1])],
            masked: vec![],
            invalid: vec![],
        })
    });
    Ok(info)
}
