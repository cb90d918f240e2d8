//! Maps of stability in a plane of two keys: regime maps and traced
//! frontiers (fold and Hopf curves).

use super::*;
use crate::error::{Error, Result};
use crate::table::Table;
use plotters::coord::Shift;
use std::path::Path;

/// Frontier curves recorded in a folder (`frontier.json`) for the plane of
/// `kx` × `ky`.
pub fn frontier_curves(dir: &Path, kx: &str, ky: &str) -> Vec<(String, Vec<(f64, f64)>)> {
    let Ok(text) = std::fs::read_to_string(dir.join("frontier.json")) else {
        return Vec::new();
    };
    let Ok(v) = serde_json::from_str::<serde_json::Value>(&text) else {
        return Vec::new();
    };
    if v["key1"].as_str() != Some(kx) || v["key2"].as_str() != Some(ky) {
        return Vec::new();
    }
    v["curves"]
        .as_array()
        .cloned()
        .unwrap_or_default()
        .iter()
        .map(|c| {
            let pts = c["points"]
                .as_array()
                .cloned()
                .unwrap_or_default()
                .iter()
                .filter_map(|p| Some((p[0].as_f64()?, p[1].as_f64()?)))
                .collect();
            (c["kind"].as_str().unwrap_or("").to_string(), pts)
        })
        .collect()
}

/// The legend entries of the kinds of frontier curve present.
fn frontier_legend(curves: &[(String, Vec<(f64, f64)>)]) -> Vec<(Swatch, String)> {
    [
        (false, BLACK, "fold frontier"),
        (true, ORANGE_, "Hopf frontier"),
    ]
    .into_iter()
    .filter(|(hopf, ..)| curves.iter().any(|c| (c.0 == "hopf") == *hopf))
    .map(|(_, color, label)| (Swatch::Stroke(color, 3), label.to_string()))
    .collect()
}

/// Draws frontier curves: folds black, Hopf curves orange.
pub(crate) fn draw_frontier<DB: DrawingBackend>(
    chart: &mut Chart2d<'_, '_, DB>,
    curves: &[(String, Vec<(f64, f64)>)],
) -> Draw<Vec<(Swatch, String)>> {
    let mut labelled = [false, false];
    let mut entries = Vec::new();
    for (kind, pts) in curves {
        let (color, k, label) = if kind == "hopf" {
            (ORANGE_, 1, "Hopf frontier")
        } else {
            (BLACK, 0, "fold frontier")
        };
        let series = if pts.len() > 1 {
            chart
                .draw_series(LineSeries::new(pts.clone(), color.stroke_width(3)))
                .map_err(de)?
        } else {
            chart
                .draw_series(pts.iter().map(|&p| Circle::new(p, 4, color.filled())))
                .map_err(de)?
        };
        if !labelled[k] {
            series.label(label).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(3))
            });
            labelled[k] = true;
            entries.push((Swatch::Stroke(color, 3), label.to_string()));
        }
    }
    Ok(entries)
}

/// The regime map of a 2-D sweep folder (`regime.csv`): steady, oscillating,
/// none, invalid, with seeds outside the basin of their stable state marked,
/// and the frontier curves when the folder has them.
pub fn regime_figure(dir: &Path) -> Result<FigureInfo> {
    let d = SweepData::load(dir)?;
    let t = Table::read(&dir.join("regime.csv"))?;
    if d.keys.len() != 2 {
        return Err(Error::Request(format!(
            "{}: a regime map needs a 2-D sweep",
            dir.display()
        )));
    }
    let (kx, ky) = (d.keys[0].clone(), d.keys[1].clone());
    let (xs, ys) = (d.values[0].clone(), d.values[1].clone());
    let (nx, ny) = (xs.len(), ys.len());
    if nx < 2 || ny < 2 {
        return Err(Error::Request(format!(
            "{}: a regime map needs at least 2 × 2 points",
            dir.display()
        )));
    }
    let frontier = frontier_curves(dir, &kx, &ky);
    let cells: Vec<(f64, f64, String, bool)> = (0..t.rows.len())
        .filter_map(|r| {
            Some((
                t.num(r, "x")?,
                t.num(r, "y")?,
                t.text(r, "regime")?.to_string(),
                t.text(r, "outside_basin")? == "true",
            ))
        })
        .collect();
    let regimes = [
        ("steady", BLUE_, "steady (stable equilibrium)"),
        ("oscillating", ORANGE_, "oscillating (stable orbit)"),
        (
            "unresolved",
            PURPLE_,
            "autorotating, no stable equilibrium or orbit (quasi-periodic?)",
        ),
        ("none", MASK_COLOR, "no stable autorotation"),
        ("invalid", INVALID_COLOR, "invalid"),
    ];
    // The legend in its own strip below the map, so that it covers no cell.
    let mut items: Vec<(Swatch, String)> = regimes
        .iter()
        .filter(|r| cells.iter().any(|c| c.2 == r.0))
        .map(|r| (Swatch::Cell(r.1), r.2.to_string()))
        .collect();
    if cells.iter().any(|c| c.3) {
        items.push((
            Swatch::Cross(BLACK),
            "stable state exists, drop from rest tumbled (outside its basin)".into(),
        ));
    }
    items.extend(frontier_legend(&frontier));
    let strip = legend_height(900, 18, &items) + 6;
    let name = "regime";
    let info = render!(dir, name, (900, 640 + strip as u32), |root| {
        let (top, bottom) = root.split_vertically(640);
        legend_row(&bottom, 18, &items)?;
        let root = &top;
        let (dx, dy, xr, yr) = grid_cells(&xs, &ys);
        let mut chart = map_chart(root, "autorotation regime", xr.clone(), yr.clone())?;
        chart
            .configure_mesh()
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .x_desc(key_label(&kx))
            .y_desc(key_label(&ky))
            .disable_mesh()
            .label_style(("sans-serif", 13))
            .draw()
            .map_err(de)?;
        for (regime, color, _) in regimes {
            let sel = points_where(&cells, |c| c.2 == regime, |c| (c.0, c.1));
            chart
                .draw_series(sel.iter().map(|&(x, y)| {
                    Rectangle::new(
                        [(x - dx / 2.0, y - dy / 2.0), (x + dx / 2.0, y + dy / 2.0)],
                        color.mix(0.85).filled(),
                    )
                }))
                .map_err(de)?;
        }
        let basin: Vec<(f64, f64)> = cells.iter().filter(|c| c.3).map(|c| (c.0, c.1)).collect();
        if !basin.is_empty() {
            chart
                .draw_series(
                    basin
                        .iter()
                        .map(|&p| Cross::new(p, 6, BLACK.stroke_width(2))),
                )
                .map_err(de)?;
        }
        let _ = draw_frontier(&mut chart, &frontier)?;
        let (pxr, pyr) = chart.plotting_area().get_pixel_range();
        Ok(FigureInfo {
            name: name.into(),
            caption: format!("Regime over {kx} × {ky} from the equilibrium and orbit solvers, with the stability frontier"),
            panels: vec![Panel::at("regime", (pxr, pyr), [xr.start, xr.end], [yr.start, yr.end], false, [0.0, 0.0])],
            masked: vec![],
            invalid: vec![],
        })
    });
    Ok(info)
}

/// A standalone frontier figure (`frontier.json` in `dir`): the curves and
/// every located point.
pub fn frontier_figure(dir: &Path) -> Result<FigureInfo> {
    let text = std::fs::read_to_string(dir.join("frontier.json"))
        .map_err(|e| Error::io(dir.join("frontier.json"), e))?;
    let v: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| Error::Request(format!("frontier.json: {e}")))?;
    let (kx, ky) = (
        v["key1"].as_str().unwrap_or("").to_string(),
        v["key2"].as_str().unwrap_or("").to_string(),
    );
    let r = |k: &str, i: usize| v[k][i].as_f64().unwrap_or(f64::NAN);
    let (x0, x1, y0, y1) = (
        r("range1", 0),
        r("range1", 1),
        r("range2", 0),
        r("range2", 1),
    );
    let curves = frontier_curves(dir, &kx, &ky);
    let t = Table::read(&dir.join("frontier.csv"))?;
    // (p1, p2, bounds stable, continued key 1 or 2, stable side ±1 or 0).
    let pts: Vec<(f64, f64, bool, f64, f64)> = (0..t.rows.len())
        .filter_map(|i| {
            Some((
                t.num(i, "p1")?,
                t.num(i, "p2")?,
                t.text(i, "bounds_stable")? == "true",
                t.num(i, "along").unwrap_or(1.0),
                t.num(i, "stable_side").unwrap_or(0.0),
            ))
        })
        .collect();
    let sided = pts.iter().any(|p| p.2 && p.4 != 0.0);
    let mut items = frontier_legend(&curves);
    if sided {
        items.push((
            Swatch::Stroke(BLUE_, 2),
            "stroke into the side where the continued branch is stable".into(),
        ));
    }
    if pts.iter().any(|p| !p.2) {
        items.push((
            Swatch::Cross(GREY_),
            "bifurcation among unstable states".into(),
        ));
    }
    let strip = legend_height(900, 18, &items) + 6;
    let name = "frontier";
    let info =
        render!(dir, name, (900, 640 + strip as u32), |root| {
            let (top, bottom) = root.split_vertically(640);
            legend_row(&bottom, 18, &items)?;
            let root = &top;
            let (xa, xb) = (x0.min(x1), x0.max(x1));
            let (ya, yb) = (y0.min(y1), y0.max(y1));
            let mut chart = ChartBuilder::on(root)
                .caption(
                    "stability frontier of steady autorotation",
                    ("sans-serif", 18),
                )
                .margin(12)
                .x_label_area_size(45)
                .y_label_area_size(65)
                .build_cartesian_2d(xa..xb, ya..yb)
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .x_desc(key_label(&kx))
                .y_desc(key_label(&ky))
                .label_style(("sans-serif", 13))
                .draw()
                .map_err(de)?;
            let _ = draw_frontier(&mut chart, &curves)?;
            chart
                .draw_series(
                    pts.iter()
                        .filter(|p| !p.2)
                        .map(|&(x, y, ..)| Cross::new((x, y), 4, GREY_.stroke_width(1))),
                )
                .map_err(de)?;
            // A short stroke from each point that bounds stable autorotation
            // into the side where it is stable, along the key that was
            // continued there.
            let (lx, ly) = (0.035 * (xb - xa), 0.035 * (yb - ya));
            chart
                .draw_series(pts.iter().filter(|p| p.2 && p.4 != 0.0).map(
                    |&(x, y, _, along, side)| {
                        let to = if along == 2.0 {
                            (x, y + side * ly)
                        } else {
                            (x + side * lx, y)
                        };
                        PathElement::new(vec![(x, y), to], BLUE_.stroke_width(2))
                    },
                ))
                .map_err(de)?;
            let (pxr, pyr) = chart.plotting_area().get_pixel_range();
            Ok(FigureInfo {
                name: name.into(),
                caption: format!(
                "Frontier of stable steady autorotation over {kx} × {ky}: fold (black) and Hopf \
                 (orange) curves{}",
                if sided {
                    "; a blue stroke from each located point points into the side where its branch \
                     of steady autorotation is stable"
                } else {
                    ""
                }
            ),
                panels: vec![Panel::at(
                    "frontier",
                    (pxr, pyr),
                    [xa, xb],
                    [ya, yb],
                    false,
                    [ya, yb],
                )],
                masked: vec![],
                invalid: vec![],
            })
        });
    Ok(info)
}
