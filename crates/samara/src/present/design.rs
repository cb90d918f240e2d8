//! Figures of `samara optimize` (convergence; for two varied keys the
//! objective map with the path and the stability frontier) and of
//! `samara fit` (measured against fitted values), drawn from the folder's
//! `trace.csv`, `optimum.json` and `fit.json`.

use super::*;
use crate::error::Result;
use crate::table::Table;
use plotters::coord::Shift;
use std::path::Path;

fn finite_range(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) = v
        .filter(|x| x.is_finite())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x), b.max(x))
        });
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let pad = ((hi - lo) * 0.05).max(1e-9 * lo.abs().max(1.0));
    (lo - pad, hi + pad)
}

/// `convergence` and, for two keys, `map`.
pub fn optimize_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let t = Table::read(&dir.join("trace.csv"))?;
    let opt = read_json(&dir.join("optimum.json"))?;
    let objective = opt["objective"].as_str().unwrap_or("objective").to_string();
    let keys: Vec<String> = opt["vary"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|b| b["key"].as_str().map(str::to_string))
                .collect()
        })
        .unwrap_or_default();
    let mut figs = vec![convergence(dir, &t, &objective)?];
    if keys.len() == 2 {
        figs.push(map(dir, &t, &keys, &objective, &opt)?);
    }
    Ok(figs)
}

fn convergence(dir: &Path, t: &Table, objective: &str) -> Result<FigureInfo> {
    let name = "convergence";
    let n = t.rows.len();
    let val: Vec<Option<f64>> = (0..n)
        .map(|i| {
            (t.text(i, "feasible") == Some("true"))
                .then(|| t.num(i, "objective"))
                .flatten()
        })
        .collect();
    let minimize = !objective.starts_with('-');
    let mut best = Vec::new();
    let mut cur: Option<f64> = None;
    for (i, v) in val.iter().enumerate() {
        if let Some(v) = v {
            cur = Some(match cur {
                Some(c) if (minimize && c <= *v) || (!minimize && c >= *v) => c,
                _ => *v,
            });
        }
        if let Some(c) = cur {
            best.push((i as f64, c));
        }
    }
    let (y0, y1) = finite_range(val.iter().flatten().copied());
    let x1 = (n.max(2) - 1) as f64;
    let label = objective.trim_start_matches('-').to_string();
    Ok(render!(dir, name, (820, 480), |root| {
        let (top, bottom) = root.split_vertically(440);
        let mut chart = ChartBuilder::on(&top)
            .caption(
                format!("optimisation of {objective}: every evaluation"),
                ("sans-serif", 18),
            )
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..x1, y0..y1)
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .light_line_style(TRANSPARENT)
            .x_desc("evaluation [-] (scan, then Nelder-Mead)")
            .y_desc(key_label(&label))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(de)?;
        chart
            .draw_series(val.iter().enumerate().filter_map(|(i, v)| {
                v.map(|v| Circle::new((i as f64, v), 2, RGBColor(120, 120, 120).filled()))
            }))
            .map_err(de)?;
        chart
            .draw_series(LineSeries::new(best.clone(), BLUE_.stroke_width(2)))
            .map_err(de)?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        legend_row(
            &bottom,
            20,
            &[
                (
                    Swatch::Dot(RGBColor(120, 120, 120)),
                    "feasible evaluation".to_string(),
                ),
                (Swatch::Stroke(BLUE_, 2), "best so far".to_string()),
            ],
        )?;
        Ok(FigureInfo::new(
            name,
            "The objective of every feasible evaluation (the start scan, then the Nelder-Mead steps) and the best so far",
            vec![Panel::at("convergence", (px, py), [0.0, x1], [y0, y1], false, [y0, y1])],
        ))
    }))
}

fn map(
    dir: &Path,
    t: &Table,
    keys: &[String],
    objective: &str,
    opt: &serde_json::Value,
) -> Result<FigureInfo> {
    let name = "map";
    let n = t.rows.len();
    let pt = |i: usize| (t.num(i, &keys[0]), t.num(i, &keys[1]));
    let scan: Vec<usize> = (0..n)
        .filter(|&i| t.text(i, "stage") == Some("scan"))
        .collect();
    let refine: Vec<(f64, f64)> = (0..n)
        .filter(|&i| t.text(i, "stage") == Some("refine"))
        .filter_map(|i| match pt(i) {
            (Some(a), Some(b)) => Some((a, b)),
            _ => None,
        })
        .collect();
    let per = opt["scan_per_key"].as_u64().unwrap_or(2).max(2) as usize;
    let b = |k: usize, f: &str| opt["vary"][k][f].as_f64().unwrap_or(k as f64);
    let (xa, xb, ya, yb) = (b(0, "lo"), b(0, "hi"), b(1, "lo"), b(1, "hi"));
    let (dx, dy) = ((xb - xa) / (per - 1) as f64, (yb - ya) / (per - 1) as f64);
    let vals: Vec<f64> = scan
        .iter()
        .filter(|&&i| t.text(i, "feasible") == Some("true"))
        .filter_map(|&i| t.num(i, "objective"))
        .collect();
    let (v0, v1) = finite_range(vals.iter().copied());
    let margin = opt["stability_margin"].as_f64().unwrap_or(0.0);
    let stable = |i: usize| t.num(i, "max_re").is_some_and(|r| r < -margin);
    let best = (
        opt["design"][&keys[0]].as_f64(),
        opt["design"][&keys[1]].as_f64(),
    );
    Ok(render!(dir, name, (760, 720), |root| {
        let (top, bottom) = root.split_vertically(660);
        let mut chart = ChartBuilder::on(&top)
            .caption(format!("{objective} over the bounds"), ("sans-serif", 18))
            .margin(14)
            .x_label_area_size(45)
            .y_label_area_size(70)
            .build_cartesian_2d(
                (xa - dx / 2.0)..(xb + dx / 2.0),
                (ya - dy / 2.0)..(yb + dy / 2.0),
            )
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .light_line_style(TRANSPARENT)
            .x_desc(key_label(&keys[0]))
            .y_desc(key_label(&keys[1]))
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(de)?;
        // Scan cells: coloured by the objective where feasible, grey where not.
        chart
            .draw_series(scan.iter().filter_map(|&i| {
                let (Some(x), Some(y)) = pt(i) else {
                    return None;
                };
                let colour = match (t.text(i, "feasible") == Some("true"), t.num(i, "objective")) {
                    (true, Some(v)) => colormap((v - v0) / (v1 - v0).max(1e-12)),
                    _ => RGBColor(215, 215, 215),
                };
                Some(Rectangle::new(
                    [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                    colour.filled(),
                ))
            }))
            .map_err(de)?;
        // The stability frontier: cell edges between stable and unstable.
        let mut edges = Vec::new();
        let at = |a: usize, b: usize| scan.get(a * per + b).copied();
        for a in 0..per {
            for c in 0..per {
                let Some(i) = at(a, c) else { continue };
                let (Some(x), Some(y)) = pt(i) else { continue };
                if a + 1 < per {
                    if let Some(j) = at(a + 1, c) {
                        if stable(i) != stable(j) {
                            edges.push(vec![
                                (x + dx / 2.0, y - dy / 2.0),
                                (x + dx / 2.0, y + dy / 2.0),
                            ]);
                        }
                    }
                }
                if c + 1 < per {
                    if let Some(j) = at(a, c + 1) {
                        if stable(i) != stable(j) {
                            edges.push(vec![
                                (x - dx / 2.0, y + dy / 2.0),
                                (x + dx / 2.0, y + dy / 2.0),
                            ]);
                        }
                    }
                }
            }
        }
        chart
            .draw_series(
                edges
                    .into_iter()
                    .map(|e| PathElement::new(e, BLACK.stroke_width(3))),
            )
            .map_err(de)?;
        chart
            .draw_series(LineSeries::new(
                refine.clone(),
                STEADY_COLOR.stroke_width(2),
            ))
            .map_err(de)?;
        if let (Some(x), Some(y)) = best {
            chart
                .draw_series(std::iter::once(Cross::new(
                    (x, y),
                    9,
                    WHITE.stroke_width(4),
                )))
                .map_err(de)?;
            chart
                .draw_series(std::iter::once(Cross::new(
                    (x, y),
                    8,
                    BLACK.stroke_width(2),
                )))
                .map_err(de)?;
        }
        let (px, py) = chart.plotting_area().get_pixel_range();
        legend_row(
            &bottom,
            20,
            &[
                (
                    Swatch::Dot(colormap(0.0)),
                    format!("{} = {v0:.4}", objective.trim_start_matches('-')),
                ),
                (Swatch::Dot(colormap(1.0)), format!("{v1:.4}")),
                (
                    Swatch::Dot(RGBColor(215, 215, 215)),
                    "infeasible".to_string(),
                ),
                (Swatch::Stroke(BLACK, 3), "stability frontier".to_string()),
                (
                    Swatch::Stroke(STEADY_COLOR, 2),
                    "Nelder-Mead path".to_string(),
                ),
                (Swatch::Cross(BLACK), "optimum".to_string()),
            ],
        )?;
        Ok(FigureInfo::new(
            name,
            "The objective over the scan grid (grey: no stable steady autorotation, or a constraint broken), the stability frontier, the Nelder-Mead path and the optimum",
            vec![Panel::at("map", (px, py), [xa, xb], [ya, yb], false, [v0, v1])],
        ))
    }))
}

/// What a fitted quantity is, in words, for its panel's title.
fn quantity_name(q: &str) -> &str {
    match q {
        "w_d" => "descent speed",
        "omega" => "spin",
        "lambda" => "tip speed ratio",
        "beta_deg" => "coning",
        "theta_deg" => "pitch",
        "w_d_omega" => "descent speed × spin",
        "descent_factor" => "descent factor",
        "r_gyration" => "radius of gyration",
        other => other,
    }
}

/// `fit`: each measured value with its uncertainty beside the fitted one.
pub fn fit_figure(dir: &Path) -> Result<FigureInfo> {
    let v = read_json(&dir.join("fit.json"))?;
    let res = v["residuals"].as_array().cloned().unwrap_or_default();
    let name = "fit";
    let k = res.len().max(1);
    Ok(render!(dir, name, (260 * k as u32 + 40, 460), |root| {
        let (top, bottom) = root.split_vertically(410);
        let parts = top.split_evenly((1, k));
        let mut panels = Vec::new();
        for (r, area) in res.iter().zip(&parts) {
            let q = r["quantity"].as_str().unwrap_or("?").to_string();
            let (m, s, f) = (
                r["measured"].as_f64().unwrap_or(f64::NAN),
                r["sigma"].as_f64().unwrap_or(f64::NAN),
                r["fitted"].as_f64().unwrap_or(f64::NAN),
            );
            let (y0, y1) = finite_range([m - 2.0 * s, m + 2.0 * s, f].into_iter());
            let mut chart = ChartBuilder::on(area)
                .caption(quantity_name(&q), ("sans-serif", 16))
                .margin(12)
                .x_label_area_size(20)
                .y_label_area_size(75)
                .build_cartesian_2d(0.0..3.0, y0..y1)
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .y_desc(key_label(&q))
                .axis_desc_style(("sans-serif", 13))
                .disable_x_mesh()
                .disable_x_axis()
                .light_line_style(TRANSPARENT)
                .label_style(("sans-serif", 12))
                .draw()
                .map_err(de)?;
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![(1.0, m - s), (1.0, m + s)],
                    BLACK.stroke_width(2),
                )))
                .map_err(de)?;
            chart
                .draw_series(std::iter::once(Circle::new((1.0, m), 5, BLACK.filled())))
                .map_err(de)?;
            chart
                .draw_series(std::iter::once(Circle::new(
                    (2.0, f),
                    5,
                    STEADY_COLOR.filled(),
                )))
                .map_err(de)?;
            let (px, py) = chart.plotting_area().get_pixel_range();
            panels.push(Panel::at(
                &q,
                (px, py),
                [0.0, 3.0],
                [y0, y1],
                false,
                [y0, y1],
            ));
        }
        legend_row(
            &bottom,
            20,
            &[
                (Swatch::Dot(BLACK), "measured ± 1 sigma".to_string()),
                (Swatch::Dot(STEADY_COLOR), "fitted model".to_string()),
            ],
        )?;
        Ok(FigureInfo::new(
            name,
            "Measured steady values with their uncertainties, and the fitted model's",
            panels,
        ))
    }))
}
