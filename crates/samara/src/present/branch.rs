//! Figures of a continuation folder: the branch against its parameter, with
//! stability, folds, Hopf points and orbit branches.

use super::placement::{place_legend, plot_size};
use super::*;
use crate::error::Result;
use crate::table::Table;
use plotters::coord::Shift;
use std::path::Path;

/// The branch of a continuation folder: `w_d` and `Ω` against the
/// parameter, stable parts blue, unstable red, special points marked.
pub fn branch_figures(dir: &Path) -> Result<Vec<FigureInfo>> {
    let t = Table::read(&dir.join("branch.csv"))?;
    let cj = std::fs::read_to_string(dir.join("continuation.json")).unwrap_or_default();
    let meta: serde_json::Value = serde_json::from_str(&cj).unwrap_or_default();
    let pname = meta["parameter"].as_str().unwrap_or("p").to_string();
    let xlabel = if pname == "s" {
        "s: inertia homotopy (0 published, 1 exact) [-]".to_string()
    } else {
        key_label(&pname)
    };
    let n = t.rows.len();
    let pts = |k: &str| -> Vec<(f64, f64, bool, String)> {
        (0..n)
            .filter_map(|r| {
                Some((
                    t.num(r, "p")?,
                    t.num(r, k)?,
                    t.text(r, "stable")? == "true",
                    t.text(r, "kind")?.to_string(),
                ))
            })
            .collect()
    };
    let (wd, om, be) = (pts("w_d"), pts("omega"), pts("beta_deg"));
    let name = "branch";
    let info = render!(dir, name, (1000, 900), |root| {
        let parts = root.split_evenly((3, 1));
        let mut panels = Vec::new();
        for (k, (data, ylabel)) in [
            (&wd, "w_d [sqrt(g c)]"),
            (&om, "Omega [sqrt(g/c)]"),
            (&be, "beta [deg]"),
        ]
        .iter()
        .enumerate()
        {
            let xy: Vec<(f64, f64)> = data.iter().map(|d| (d.0, d.1)).collect();
            let (x0, x1, y0, y1) = range_of([xy.as_slice()]);
            if !x0.is_finite() {
                continue;
            }
            // The range a reader needs: the stable part and the located
            // bifurcations. An unstable branch running far beyond them (w_d
            // to 22 near a fold, where the stable values span 2 to 5) is cut
            // at the frame instead of flattening the stable branch.
            let kept: Vec<(f64, f64)> = data
                .iter()
                .filter(|d| d.2 || matches!(d.3.as_str(), "fold" | "hopf" | "branch_point"))
                .map(|d| (d.0, d.1))
                .collect();
            let (_, _, k0, k1) = range_of([kept.as_slice()]);
            let (y0, y1) = if k0.is_finite() && k1 > k0 {
                let span = k1 - k0;
                (y0.max(k0 - 0.5 * span), y1.min(k1 + 0.5 * span))
            } else {
                (y0, y1)
            };
            let (x0, x1) = pad(x0, x1);
            let (y0p, y1p) = pad(y0, y1);
            let labels: Vec<&str> = [
                (data.windows(2).any(|w| w[0].2 && w[1].2), "stable"),
                (data.windows(2).any(|w| !(w[0].2 && w[1].2)), "unstable"),
                (data.iter().any(|d| d.3 == "fold"), "fold"),
                (data.iter().any(|d| d.3 == "hopf"), "Hopf"),
                (data.iter().any(|d| d.3 == "branch_point"), "branch point"),
                (
                    data.iter().any(|d| d.1 < y0p || d.1 > y1p),
                    "off scale (cut at the frame)",
                ),
            ]
            .into_iter()
            .filter_map(|(shown, l)| shown.then_some(l))
            .collect();
            let plot = plot_size(&parts[k], None, (8, 8, 8, 8), (35, 65));
            let (corner, y1p) = place_legend(plot, &labels, (x0, x1, y0p, y1p), &[&xy]);
            let mut chart = ChartBuilder::on(&parts[k])
                .margin(8)
                .x_label_area_size(35)
                .y_label_area_size(65)
                .build_cartesian_2d(x0..x1, y0p..y1p)
                .map_err(de)?;
            chart
                .configure_mesh()
                .x_label_formatter(&|v| tick_label(*v))
                .y_label_formatter(&|v| tick_label(*v))
                .x_desc(xlabel.as_str())
                .y_desc(*ylabel)
                .label_style(("sans-serif", 12))
                .light_line_style(WHITE.mix(0.0))
                .draw()
                .map_err(de)?;
            let mut first_s = true;
            let mut first_u = true;
            // Where the branch leaves the frame: the line stops at the edge
            // and the point is marked "off scale" (it was drawn squashed
            // along the edge, as if the branch turned flat).
            let frame = (x0, x1, y0p, y1p);
            let mut exits: Vec<(f64, f64)> = Vec::new();
            for w in data.windows(2) {
                let stable = w[1].2 && w[0].2;
                let color = if stable { BLUE_ } else { STEADY_COLOR };
                let (a, b) = ((w[0].0, w[0].1), (w[1].0, w[1].1));
                let Some(piece) = pieces(&[a, b], frame).into_iter().next() else {
                    continue;
                };
                let (start, end) = (piece[0], piece[piece.len() - 1]);
                if end != b {
                    exits.push(end);
                }
                if start != a {
                    exits.push(start);
                }
                let series = chart
                    .draw_series(LineSeries::new(piece, color.stroke_width(2)))
                    .map_err(de)?;
                if stable && first_s {
                    series.label("stable").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], BLUE_.stroke_width(2))
                    });
                    first_s = false;
                } else if !stable && first_u {
                    series.label("unstable").legend(|(x, y)| {
                        PathElement::new(vec![(x, y), (x + 18, y)], STEADY_COLOR.stroke_width(2))
                    });
                    first_u = false;
                }
            }
            for (kind, color, label) in [
                ("fold", BLACK, "fold"),
                ("hopf", ORANGE_, "Hopf"),
                ("branch_point", PURPLE_, "branch point"),
            ] {
                let sp = points_where(data, |d| d.3 == kind, |d| (d.0, d.1));
                if sp.is_empty() {
                    continue;
                }
                chart
                    .draw_series(
                        sp.iter()
                            .map(|&p| TriangleMarker::new(p, 8, color.filled())),
                    )
                    .map_err(de)?
                    .label(label)
                    .legend(move |(x, y)| TriangleMarker::new((x + 9, y), 6, color.filled()));
            }
            if !exits.is_empty() {
                chart
                    .draw_series(
                        exits
                            .iter()
                            .map(|&p| Circle::new(p, 5, STEADY_COLOR.stroke_width(2))),
                    )
                    .map_err(de)?
                    .label("off scale (cut at the frame)")
                    .legend(|(x, y)| Circle::new((x + 9, y), 4, STEADY_COLOR.stroke_width(2)));
            }
            legend(&mut chart, corner)?;
            let (xr, yr) = chart.plotting_area().get_pixel_range();
            panels.push(Panel::at(
                ylabel,
                (xr, yr),
                [x0, x1],
                [y0p, y1p],
                false,
                [y0, y1],
            ));
        }
        Ok(FigureInfo {
            name: name.into(),
            caption: format!(
                "Steady autorotation branch against {xlabel}: stable (blue) and unstable (red) parts, with the located bifurcations; each frame shows the stable part and the bifurcations, and an unstable part running beyond them is cut at its edge, marked off scale by an open circle"
            ),
            panels,
            masked: vec![],
            invalid: vec![],
        })
    });
    write_index(dir, std::slice::from_ref(&info))?;
    Ok(vec![info])
}
