//! The figures of a sweep folder: what a sweep holds, which figures it
//! gets, and the contour maps of two-key sweeps with masks and the Norberg
//! line.

use super::*;
use crate::error::{Error, Result};
use crate::table::Table;
use plotters::coord::Shift;
use std::path::Path;

/// What a sweep's figures are drawn from.
pub struct SweepData {
    /// `results.csv`.
    pub table: Table,
    /// Axis keys, from `sweep.json`.
    pub keys: Vec<String>,
    /// Axis values.
    pub values: Vec<Vec<f64>>,
    /// The evaluator's name (`simulate`, `timestep`, …).
    pub evaluator: String,
    /// Base configuration.
    pub base: Option<crate::config::Config>,
    /// Study summary text, if any.
    pub summary: Option<String>,
}

impl SweepData {
    /// Reads a sweep folder.
    pub fn load(dir: &Path) -> Result<SweepData> {
        let sj = dir.join("sweep.json");
        let text = std::fs::read_to_string(&sj).map_err(|e| Error::io(&sj, e))?;
        let v: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
            Error::Request(format!("{}: not a samara sweep record: {e}", sj.display()))
        })?;
        let mut keys = Vec::new();
        let mut values = Vec::new();
        for a in v["axes"].as_array().cloned().unwrap_or_default() {
            keys.push(a["key"].as_str().unwrap_or("").to_string());
            values.push(
                a["values"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default()
                    .iter()
                    .map(|x| x.as_f64().unwrap_or(f64::NAN))
                    .collect(),
            );
        }
        let base = v["base_config"]
            .as_str()
            .and_then(|t| crate::config::Config::from_toml_str(t, None).ok());
        Ok(SweepData {
            table: Table::read(&dir.join("results.csv"))?,
            keys,
            values,
            evaluator: v["evaluator"].as_str().unwrap_or("").to_string(),
            base,
            summary: std::fs::read_to_string(dir.join("summary.txt")).ok(),
        })
    }
}

/// Columns drawn as contour maps / line plots, with labels.
pub const SWEEP_QUANTITIES: &[(&str, &str)] = &[
    ("w_d", "descent speed w_d [sqrt(g c)]"),
    ("omega", "spin Omega [sqrt(g/c)]"),
    ("lambda", "tip speed ratio lambda [-]"),
    ("r_gyration", "radius of gyration R_g [c]"),
    ("beta_deg", "coning beta [deg]"),
    ("theta_deg", "pitch theta [deg]"),
    ("gamma_deg", "principal angle gamma [deg]"),
    ("ixx_c", "I_xx about the nut centre (C) [rho_s c^5]"),
    ("iyy_c", "I_yy about the nut centre (C) [rho_s c^5]"),
    ("izz_c", "I_zz about the nut centre (C) [rho_s c^5]"),
    ("ixy_c", "I_xy about the nut centre (C) [rho_s c^5]"),
    ("cf_x", "force coefficient CF_x (B) [-]"),
    ("cf_z", "force coefficient CF_z (B) [-]"),
    ("cm_x", "moment coefficient CM_x (B) [-]"),
    ("cm_z", "moment coefficient CM_z (B) [-]"),
    ("cg_x", "CG x in C [c]"),
    ("cg_y", "CG y in C [c]"),
];

/// Quantities defined at every valid point (mass properties), not only where
/// the seed autorotates.
pub(crate) fn defined_everywhere(col: &str) -> bool {
    matches!(
        col,
        "gamma_deg" | "ixx_c" | "iyy_c" | "izz_c" | "ixy_c" | "cg_x" | "cg_y"
    )
}

/// Draws every figure of a sweep folder.
pub fn sweep_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let d = SweepData::load(dir)?;
    let mut out = Vec::new();
    match d.evaluator.as_str() {
        "timestep" => out.push(timestep_figure(dir, &d)?),
        _ if d.keys.len() == 1 && d.keys[0] == "aero.strips" => {
            out.push(strips_figure(dir, &d)?);
            out.extend(line_figures(dir, &d)?);
        }
        _ if d.keys.len() == 2 && d.values.iter().all(|v| v.iter().all(|x| x.is_finite())) => {
            out.extend(contour_figures(dir, &d)?);
            if dir.join("regime.csv").exists() {
                out.push(regime_figure(dir)?);
            }
        }
        // One numeric key, with or without a key of words; or words alone.
        _ if d.keys.len() <= 2 => out.extend(line_figures(dir, &d)?),
        _ => {}
    }
    write_index(dir, &out)?;
    Ok(out)
}

/// The quantities of [`SWEEP_QUANTITIES`] that hold one value at every
/// point of a sweep (all within 1e-9 of the first, relative to its size, or
/// absolute below 1): a figure of one would be a flat line or a one-colour
/// map, so none is drawn, and the report names them. A mass property on a
/// sweep of the fluid, the CG on a sweep of the polar.
pub fn flat_quantities(t: &Table) -> Vec<&'static str> {
    SWEEP_QUANTITIES
        .iter()
        .filter(|&&(col, _)| {
            let v: Vec<f64> = (0..t.rows.len())
                .filter_map(|r| t.num(r, col))
                .filter(|x| x.is_finite())
                .collect();
            v.len() >= 2
                && v.iter()
                    .all(|x| (x - v[0]).abs() <= 1e-9 * v[0].abs().max(1.0))
        })
        .map(|&(col, _)| col)
        .collect()
}

pub(crate) fn outcome(t: &Table, r: usize) -> &str {
    t.text(r, "outcome").unwrap_or("")
}

/// Filled contour maps of a 2-D sweep.
pub(crate) fn contour_figures(dir: &Path, d: &SweepData) -> Result<Vec<FigureInfo>> {
    let t = &d.table;
    let (kx, ky) = (&d.keys[0], &d.keys[1]);
    let (xs, ys) = (&d.values[0], &d.values[1]);
    let (nx, ny) = (xs.len(), ys.len());
    let increasing =
        |v: &[f64]| v.iter().all(|x| x.is_finite()) && v.windows(2).all(|w| w[1] > w[0]);
    // Maps need two numeric, increasing axes (a list of words, or values
    // given in falling order, get no map).
    if nx < 2 || ny < 2 || t.rows.len() != nx * ny || !increasing(xs) || !increasing(ys) {
        return Ok(Vec::new());
    }
    // Row of node (i, j): the first axis varies slowest.
    let row = |i: usize, j: usize| i * ny + j;
    let nominal = d
        .base
        .as_ref()
        .and_then(|b| Some((b.get_number(kx)?, b.get_number(ky)?)));
    let norberg: Option<Vec<f64>> = t.col("norberg").map(|_| {
        (0..t.rows.len())
            .map(|r| t.num(r, "norberg").unwrap_or(f64::NAN))
            .collect()
    });
    let frontier = frontier_curves(dir, kx, ky);
    let mut out = Vec::new();
    let flat = flat_quantities(t);
    for &(col, label) in SWEEP_QUANTITIES {
        if t.col(col).is_none() || flat.contains(&col) {
            continue;
        }
        let every = defined_everywhere(col);
        let value: Vec<Option<f64>> = (0..t.rows.len())
            .map(|r| {
                let ok = outcome(t, r) == "autorotating" || (every && outcome(t, r) != "invalid");
                if ok {
                    t.num(r, col)
                } else {
                    None
                }
            })
            .collect();
        let vals: Vec<f64> = value.iter().flatten().copied().collect();
        if vals.is_empty() {
            continue;
        }
        let masked: Vec<usize> = (0..t.rows.len())
            .filter(|&r| value[r].is_none() && outcome(t, r) != "invalid")
            .collect();
        let invalid: Vec<usize> = (0..t.rows.len())
            .filter(|&r| outcome(t, r) == "invalid")
            .collect();
        let (lo, hi) = vals
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
                (a.min(v), b.max(v))
            });
        let name = format!("contour-{col}");
        let info = render!(dir, name.as_str(), (900, 680), |root| {
            let (top, strip) = root.split_vertically(610);
            let (map, bar) = top.split_horizontally(760);
            let levels = 10usize;
            let span = if hi > lo { hi - lo } else { 1.0 };
            let band =
                |v: f64| (((v - lo) / span * levels as f64).floor() as usize).min(levels - 1);
            let band_color = |k: usize| colormap((k as f64 + 0.5) / levels as f64);
            let (dx, dy, xr, yr) = grid_cells(xs, ys);
            let mut chart = map_chart(&map, label, xr.clone(), yr.clone())?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .x_desc(key_label(kx))
                .y_desc(key_label(ky))
                .label_style(("sans-serif", 13))
                .axis_desc_style(("sans-serif", 14))
                .disable_mesh()
                .draw()
                .map_err(de)?;
            // Every valid node's own cell in its band's colour (the data are
            // at the nodes: no interpolation invents values between a valid
            // node and a masked one), with iso-lines through the cells whose
            // four corners are valid.
            let (hx, hy) = (dx / 2.0, dy / 2.0);
            chart
                .draw_series((0..t.rows.len()).filter_map(|r| {
                    let v = value[r]?;
                    let (i, j) = (r / ny, r % ny);
                    Some(Rectangle::new(
                        [(xs[i] - hx, ys[j] - hy), (xs[i] + hx, ys[j] + hy)],
                        band_color(band(v)).filled(),
                    ))
                }))
                .map_err(de)?;
            let mut isolines: Vec<[(f64, f64); 2]> = Vec::new();
            let valid = |a: usize, b: usize| a < nx && b < ny && value[row(a, b)].is_some();
            for i in 0..nx - 1 {
                for j in 0..ny - 1 {
                    if !isoline_cell(&valid, i, j) {
                        continue;
                    }
                    let corner = |a: usize, b: usize| value[row(a, b)].map(|v| (xs[a], ys[b], v));
                    let (Some(p00), Some(p10), Some(p11), Some(p01)) = (
                        corner(i, j),
                        corner(i + 1, j),
                        corner(i + 1, j + 1),
                        corner(i, j + 1),
                    ) else {
                        continue;
                    };
                    for tri in [[p00, p10, p11], [p00, p11, p01]] {
                        for k in 1..levels {
                            let l = lo + span * k as f64 / levels as f64;
                            if let Some(seg) = iso_segment(&tri, l) {
                                isolines.push(seg);
                            }
                        }
                    }
                }
            }
            chart
                .draw_series(
                    isolines
                        .into_iter()
                        .map(|s| PathElement::new(s.to_vec(), BLACK.mix(0.35).stroke_width(1))),
                )
                .map_err(de)?;
            // Masked and invalid nodes: a cell around each.
            let cell = |r: usize, color: RGBColor| {
                let (i, j) = (r / ny, r % ny);
                Rectangle::new(
                    [
                        (xs[i] - dx / 2.0, ys[j] - dy / 2.0),
                        (xs[i] + dx / 2.0, ys[j] + dy / 2.0),
                    ],
                    color.filled(),
                )
            };
            for (nodes, color, label) in [
                (&masked, MASK_COLOR, "not autorotating"),
                (&invalid, INVALID_COLOR, "invalid (rod off the planform)"),
            ] {
                chart
                    .draw_series(nodes.iter().map(|&r| cell(r, color)))
                    .map_err(de)?
                    .label(label)
                    .legend(move |(x, y)| {
                        Rectangle::new([(x, y - 6), (x + 14, y + 6)], color.filled())
                    });
            }
            // The Norberg line: CG 30 % of the chord behind the leading edge.
            if let Some(nb) = &norberg {
                let mut segs = Vec::new();
                for i in 0..nx - 1 {
                    for j in 0..ny - 1 {
                        let c = |a: usize, b: usize| (xs[a], ys[b], nb[row(a, b)]);
                        let quad = [c(i, j), c(i + 1, j), c(i + 1, j + 1), c(i, j + 1)];
                        if quad.iter().any(|p| !p.2.is_finite()) {
                            continue;
                        }
                        for tri in [[quad[0], quad[1], quad[2]], [quad[0], quad[2], quad[3]]] {
                            if let Some(s) = iso_segment(&tri, 0.30) {
                                segs.push(s);
                            }
                        }
                    }
                }
                if !segs.is_empty() {
                    chart
                        .draw_series(
                            segs.into_iter()
                                .map(|s| PathElement::new(s.to_vec(), RED.stroke_width(3))),
                        )
                        .map_err(de)?
                        .label("Norberg line (x_G + r_n = 0.30 c)")
                        .legend(|(x, y)| {
                            PathElement::new(vec![(x, y), (x + 18, y)], RED.stroke_width(3))
                        });
                }
            }
            let frontier_entries = draw_frontier(&mut chart, &frontier)?;
            if let Some((x, y)) = nominal {
                chart
                    .draw_series(std::iter::once(Circle::new(
                        (x, y),
                        7,
                        BLACK.stroke_width(3),
                    )))
                    .map_err(de)?
                    .label("base case")
                    .legend(|(x, y)| Circle::new((x + 7, y), 5, BLACK.stroke_width(2)));
            }
            // The legend and the share that autorotates, below the map.
            let mut items = Vec::new();
            if !masked.is_empty() {
                items.push((Swatch::Cell(MASK_COLOR), "not autorotating".to_string()));
            }
            if !invalid.is_empty() {
                items.push((
                    Swatch::Cell(INVALID_COLOR),
                    "invalid (rod off the planform)".into(),
                ));
            }
            if norberg.is_some() {
                items.push((
                    Swatch::Stroke(RED, 3),
                    "Norberg line (x_G + r_n = 0.30 c)".into(),
                ));
            }
            if nominal.is_some() {
                items.push((Swatch::Ring, "base case".into()));
            }
            items.extend(frontier_entries);
            let next = legend_row(&strip, 14, &items)?;
            // Counted from the outcomes: a mass property is drawn at every
            // valid point, autorotating or not.
            let count = |o: &str| (0..t.rows.len()).filter(|&r| outcome(t, r) == o).count();
            let (auto, bad) = (count("autorotating"), count("invalid"));
            let valid = t.rows.len() - bad;
            strip
                .draw(&Text::new(
                    format!(
                        "autorotating at {auto} of {valid} valid points ({:.0} %); {} not autorotating, {} invalid",
                        100.0 * auto as f64 / valid.max(1) as f64,
                        valid - auto,
                        bad
                    ),
                    (20, next - 6),
                    ("sans-serif", 12).into_font(),
                ))
                .map_err(de)?;
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            // Colour bar.
            let unit = label.rfind('[').map_or("", |i| &label[i..]);
            let mut cb = ChartBuilder::on(&bar)
                .caption(format!("{col} {unit}"), ("sans-serif", 12))
                .margin_top(22)
                .margin_bottom(57)
                .margin_right(40)
                .y_label_area_size(0)
                .right_y_label_area_size(60)
                .build_cartesian_2d(0.0..1.0, lo..(lo + span))
                .map_err(de)?;
            cb.configure_mesh()
                .disable_mesh()
                .disable_x_axis()
                .y_label_formatter(&|v| tick_label(*v))
                .label_style(("sans-serif", 11))
                .draw()
                .map_err(de)?;
            cb.draw_series((0..levels).map(|k| {
                let (a, b) = (
                    lo + span * k as f64 / levels as f64,
                    lo + span * (k + 1) as f64 / levels as f64,
                );
                Rectangle::new([(0.0, a), (1.0, b)], band_color(k).filled())
            }))
            .map_err(de)?;
            Ok(FigureInfo {
                name: name.clone(),
                caption: format!(
                    "{label} over {kx} × {ky}; grey: does not autorotate, light: invalid; circle: base case; red: Norberg line"
                ),
                panels: vec![Panel::at(label, (pxr, pyr), [xr.start, xr.end], [yr.start, yr.end], false, [lo, hi])],
                masked: masked.clone(),
                invalid: invalid.clone(),
            })
        });
        out.push(info);
    }
    Ok(out)
}

/// Whether the grid cell with lower corner `(a, b)` gets isolines: its four
/// nodes are valid and so is a neighbouring cell across and one along, so
/// that the valid region is at least two cells wide both ways there (in a
/// strip one cell wide, isolines are scratches that say less than the
/// bands).
fn isoline_cell(valid: &dyn Fn(usize, usize) -> bool, a: usize, b: usize) -> bool {
    let cell = |a: usize, b: usize| {
        valid(a, b) && valid(a + 1, b) && valid(a, b + 1) && valid(a + 1, b + 1)
    };
    let across = (a > 0 && cell(a - 1, b)) || cell(a + 1, b);
    let along = (b > 0 && cell(a, b - 1)) || cell(a, b + 1);
    cell(a, b) && across && along
}

#[cfg(test)]
mod isoline_tests {
    use super::isoline_cell;

    fn cells(nx: usize, ny: usize, valid: impl Fn(usize, usize) -> bool) -> usize {
        let v = |a: usize, b: usize| a < nx && b < ny && valid(a, b);
        (0..nx - 1)
            .flat_map(|a| (0..ny - 1).map(move |b| (a, b)))
            .filter(|&(a, b)| isoline_cell(&v, a, b))
            .count()
    }

    #[test]
    fn a_strip_one_cell_wide_gets_no_isolines_a_block_gets_them_all() {
        // Two columns of valid nodes (one cell across) on a 10 x 10 grid.
        assert_eq!(cells(10, 10, |a, _| a < 2), 0);
        // Three columns: two cells across, each with a neighbour.
        assert_eq!(cells(10, 10, |a, _| a < 3), 2 * 9);
        // Everything valid: every cell.
        assert_eq!(cells(6, 5, |_, _| true), 5 * 4);
    }
}
