//! A data set's figure, like the paper's (Rabault et al. 2019, Fig. 3):
//! descent speed and rotation frequency against the curve's abscissa
//! (`KL = 60 mm / R`), one colour per series (loading), the measured means
//! with error bars of one standard deviation and the model's predictions
//! as lines, the slowest descent of each series marked, measured (ring)
//! and predicted (cross).

use super::validation::PALETTE;
use super::*;
use crate::error::Result;
use crate::studies::dataset::compare::InSample;
use plotters::coord::Shift;
use std::path::Path;

/// One case as the figure needs it.
struct Case {
    x: f64,
    series: f64,
    along: f64,
    measured: [(f64, f64); 2],
    predicted: [f64; 2],
}

/// Draws `dataset-<name>.svg`/`.png` for every data set in
/// `validation.json` in `dir`.
pub fn dataset_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let v = crate::studies::validation::read(dir)?;
    v.datasets.iter().map(|d| figure(dir, d)).collect()
}

fn figure(dir: &Path, d: &InSample) -> Result<FigureInfo> {
    let at = |v: &[f64], k: usize| v.get(k).copied().unwrap_or(f64::NAN);
    let ds: &str = &d.name;
    let (series_col, along_col) = (d.series, d.along);
    let columns: Vec<String> = d.columns.iter().map(|c| c.to_string()).collect();
    let cases: Vec<Case> = d
        .cases
        .iter()
        .zip(&d.x)
        .map(|(c, x)| Case {
            x: *x,
            series: at(&c.values, series_col),
            along: at(&c.values, along_col),
            measured: [
                (c.descent_measured, c.descent_sd),
                (c.rotation_measured, c.rotation_sd),
            ],
            predicted: [c.descent_predicted, c.rotation_predicted],
        })
        .collect();
    let mut series: Vec<f64> = cases.iter().map(|c| c.series).collect();
    series.sort_by(f64::total_cmp);
    series.dedup();
    let optima: Vec<(f64, f64, f64)> = d
        .optima
        .iter()
        .map(|o| (at(&o.series, series_col), o.measured, o.predicted))
        .collect();
    let finite = |v: &[f64]| {
        v.iter()
            .copied()
            .filter(|x| x.is_finite())
            .collect::<Vec<_>>()
    };
    let span = |v: Vec<f64>, floor: bool| {
        let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        if !(lo.is_finite() && hi.is_finite()) {
            return (0.0, 1.0);
        }
        let pad = 0.06 * (hi - lo).max(1e-9);
        (if floor { (lo - pad).max(0.0) } else { lo - pad }, hi + pad)
    };
    let xr = span(
        finite(&cases.iter().map(|c| c.x).collect::<Vec<_>>()),
        false,
    );
    let yr = |k: usize| {
        let mut v: Vec<f64> = cases
            .iter()
            .flat_map(|c| {
                [
                    c.measured[k].0 - c.measured[k].1,
                    c.measured[k].0 + c.measured[k].1,
                    c.predicted[k],
                ]
            })
            .collect();
        v = finite(&v);
        span(v, true)
    };
    let ranges = [yr(0), yr(1)];
    let x_label = d.x_label.to_string();
    let name = format!("dataset-{ds}");
    let color = |s: f64| {
        let i = series.iter().position(|v| *v == s).unwrap_or(0);
        PALETTE[i % PALETTE.len()]
    };
    let info = render!(dir, name.as_str(), (1200, 620), |root| {
        let (top, bottom) = root.split_vertically(540);
        let halves = top.split_evenly((1, 2));
        let mut panels = Vec::new();
        let titles = [
            ("descent speed", "descent speed [m/s]"),
            ("rotation", "rotation frequency [Hz]"),
        ];
        for (k, area) in halves.iter().enumerate() {
            let (t, yd) = titles[k];
            let (y0, y1) = ranges[k];
            let mut chart = ChartBuilder::on(area)
                .caption(t, ("sans-serif", 18))
                .margin(14)
                .x_label_area_size(45)
                .y_label_area_size(60)
                .build_cartesian_2d(xr.0..xr.1, y0..y1)
                .map_err(de)?;
            chart
                .configure_mesh()
                .light_line_style(TRANSPARENT)
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .x_desc(x_label.as_str())
                .y_desc(yd)
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(de)?;
            for &s in &series {
                let c = color(s);
                let mut members: Vec<&Case> = cases.iter().filter(|m| m.series == s).collect();
                members.sort_by(|a, b| a.x.total_cmp(&b.x));
                let line: Vec<(f64, f64)> = members
                    .iter()
                    .map(|m| (m.x, m.predicted[k]))
                    .filter(|p| p.1.is_finite())
                    .collect();
                chart
                    .draw_series(LineSeries::new(line, c.stroke_width(2)))
                    .map_err(de)?;
                for m in &members {
                    let (mean, sd) = m.measured[k];
                    if !mean.is_finite() {
                        continue;
                    }
                    chart
                        .draw_series(std::iter::once(PathElement::new(
                            vec![(m.x, mean - sd), (m.x, mean + sd)],
                            c.stroke_width(1),
                        )))
                        .map_err(de)?;
                    chart
                        .draw_series(std::iter::once(Circle::new((m.x, mean), 4, c.filled())))
                        .map_err(de)?;
                }
                // The slowest descent of this series, on the descent panel.
                if k == 0 {
                    for &(os, om, op) in optima.iter().filter(|o| o.0 == s) {
                        if let Some(m) = members.iter().find(|m| m.along == om) {
                            chart
                                .draw_series(std::iter::once(Circle::new(
                                    (m.x, m.measured[0].0),
                                    9,
                                    BLACK.stroke_width(2),
                                )))
                                .map_err(de)?;
                        }
                        if let Some(m) = members.iter().find(|m| m.along == op) {
                            chart
                                .draw_series(std::iter::once(Cross::new(
                                    (m.x, m.predicted[0]),
                                    7,
                                    BLACK.stroke_width(2),
                                )))
                                .map_err(de)?;
                        }
                        let _ = os;
                    }
                }
            }
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            panels.push(Panel::at(
                t,
                (pxr, pyr),
                [xr.0, xr.1],
                [y0, y1],
                false,
                [y0, y1],
            ));
        }
        let label = columns.get(series_col).cloned().unwrap_or_default();
        let mut items: Vec<(Swatch, String)> = series
            .iter()
            .map(|&s| {
                (
                    Swatch::Dot(color(s)),
                    format!("{label} {}", crate::table::fmt_f64(s)),
                )
            })
            .collect();
        items.push((Swatch::Stroke(GREY_, 2), "model (lines)".to_string()));
        items.push((
            Swatch::Dot(GREY_),
            "measured mean, bar one standard deviation".to_string(),
        ));
        items.push((Swatch::Ring, "slowest descent, measured".to_string()));
        items.push((Swatch::Cross(BLACK), "slowest descent, model".to_string()));
        legend_row(&bottom, 18, &items)?;
        Ok(FigureInfo::new(
            name.as_str(),
            "The data set's measured flights (dots, one standard deviation) beside the model predicted from their geometry (lines), with each series' slowest descent",
            panels,
        ))
    });
    Ok(info)
}
