//! The figure of a measured seed (`samara seed`): its outline to scale in
//! the seed frame, with the nut, the vein, the strips the loads are cut
//! into, the CG and the principal axes.

use super::axes::*;
use super::chart::*;
use super::read_json;
use crate::error::Result;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;

fn pairs(v: &serde_json::Value) -> Vec<(f64, f64)> {
    v.as_array()
        .map(|a| {
            a.iter()
                .filter_map(|p| Some((p[0].as_f64()?, p[1].as_f64()?)))
                .collect()
        })
        .unwrap_or_default()
}

/// `outline.svg`/`.png` from `seed.json`.
pub fn seed_figure(dir: &Path) -> Result<FigureInfo> {
    let v = read_json(&dir.join("seed.json"))?;
    let d = &v["drawing"];
    let outline = pairs(&d["outline_mm"]);
    let strips: Vec<(f64, f64, f64)> = d["strips_mm"]
        .as_array()
        .map(|a| {
            a.iter()
                .filter_map(|s| Some((s[0].as_f64()?, s[1].as_f64()?, s[2].as_f64()?)))
                .collect()
        })
        .unwrap_or_default();
    let nut = [
        d["nut_axes_mm"][0].as_f64().unwrap_or(0.0),
        d["nut_axes_mm"][1].as_f64().unwrap_or(0.0),
    ];
    let cg = (
        d["cg_mm"][0].as_f64().unwrap_or(0.0),
        d["cg_mm"][1].as_f64().unwrap_or(0.0),
    );
    let gamma = d["gamma_deg"].as_f64().unwrap_or(0.0).to_radians();
    let vein = pairs(&d["vein_mm"]);
    // One origin with the outline CSV, `--cg-mm` and the printed "CG … from
    // the nut end": y from the nut end (the drawing is in C, from the nut
    // centre); x stays from the nut centre, as "ahead of the nut centre".
    let y_end = outline.iter().map(|p| p.1).fold(f64::INFINITY, f64::min);
    let y_end = if y_end.is_finite() { y_end } else { 0.0 };
    let from_end =
        |p: &[(f64, f64)]| -> Vec<(f64, f64)> { p.iter().map(|&(x, y)| (x, y - y_end)).collect() };
    let (outline, vein) = (from_end(&outline), from_end(&vein));
    let strips: Vec<(f64, f64, f64)> = strips.iter().map(|&(y, x, c)| (y - y_end, x, c)).collect();
    let cg = (cg.0, cg.1 - y_end);
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for &(x, y) in &outline {
        x0 = x0.min(x);
        x1 = x1.max(x);
        y0 = y0.min(y);
        y1 = y1.max(y);
    }
    let pad = 0.06 * (y1 - y0).max(x1 - x0);
    let (x0, x1, y0, y1) = (x0 - pad, x1 + pad, y0 - pad, y1 + pad);
    // To scale: the same mm per pixel on both axes.
    // The plotting area is the figure less the margins (12 each side), the
    // caption (about 26), and the label areas (50 left, 36 below).
    let plot_h = 540.0;
    let plot_w = (plot_h * (x1 - x0) / (y1 - y0)).clamp(120.0, 900.0);
    let top_h = plot_h as u32 + 24 + 26 + 36;
    let mut items = vec![
        (Swatch::Stroke(BLACK, 2), "outline".to_string()),
        (Swatch::Stroke(ORANGE_, 2), "nut".to_string()),
    ];
    if vein.len() == 2 {
        items.push((Swatch::Stroke(BLUE_, 3), "vein".to_string()));
    }
    items.extend([
        (Swatch::Stroke(GREEN_, 1), "strips".to_string()),
        (Swatch::Cross(STEADY_COLOR), "CG".to_string()),
        (Swatch::Stroke(PURPLE_, 1), "principal axes".to_string()),
    ]);
    // Below the plot, room for every row the legend wraps to in a narrow
    // figure (a slender seed's is about 300 px wide).
    let width = plot_w as u32 + 24 + 50;
    let size = (
        width,
        top_h + legend_height(width as i32, 14, &items).max(50) as u32,
    );
    let name = "outline";
    Ok(render!(dir, name, size, |root| {
        let (top, bottom) = root.split_vertically(top_h as i32);
        let mut chart = ChartBuilder::on(&top)
            .caption("The seed as measured (to scale)", ("sans-serif", 16))
            .margin(12)
            .x_label_area_size(36)
            .y_label_area_size(50)
            .build_cartesian_2d(x0..x1, y0..y1)
            .map_err(de)?;
        chart
            .configure_mesh()
            .x_label_formatter(&|v| tick_label(*v))
            .y_label_formatter(&|v| tick_label(*v))
            .x_desc("x from the nut centre [mm]")
            .y_desc("y from the nut end [mm]")
            .light_line_style(TRANSPARENT)
            .label_style(("sans-serif", 12))
            .draw()
            .map_err(de)?;
        for &(y, x_le, chord) in &strips {
            if chord > 0.0 {
                chart
                    .draw_series(std::iter::once(PathElement::new(
                        vec![(x_le, y), (x_le + chord, y)],
                        GREEN_.mix(0.5).stroke_width(1),
                    )))
                    .map_err(de)?;
            }
        }
        let mut closed = outline.clone();
        if let Some(&p) = outline.first() {
            closed.push(p);
        }
        chart
            .draw_series(std::iter::once(PathElement::new(
                closed,
                BLACK.stroke_width(2),
            )))
            .map_err(de)?;
        let ellipse: Vec<(f64, f64)> = (0..=96)
            .map(|k| {
                let t = std::f64::consts::TAU * k as f64 / 96.0;
                (nut[0] * t.cos(), nut[1] * t.sin() - y_end)
            })
            .collect();
        chart
            .draw_series(std::iter::once(PathElement::new(
                ellipse,
                ORANGE_.stroke_width(2),
            )))
            .map_err(de)?;
        if vein.len() == 2 {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vein.clone(),
                    BLUE_.stroke_width(3),
                )))
                .map_err(de)?;
        }
        let arm = 0.25 * (y1 - y0);
        let (s, c) = gamma.sin_cos();
        // The spanwise principal axis is y turned by gamma towards -x.
        for (dx, dy) in [(-s, c), (c, s)] {
            chart
                .draw_series(std::iter::once(PathElement::new(
                    vec![
                        (cg.0 - arm * dx, cg.1 - arm * dy),
                        (cg.0 + arm * dx, cg.1 + arm * dy),
                    ],
                    PURPLE_.stroke_width(1),
                )))
                .map_err(de)?;
        }
        chart
            .draw_series(std::iter::once(Cross::new(
                cg,
                7,
                STEADY_COLOR.stroke_width(3),
            )))
            .map_err(de)?;
        let (px, py) = chart.plotting_area().get_pixel_range();
        let panel = Panel::at("outline", (px, py), [x0, x1], [y0, y1], false, [y0, y1]);
        legend_row(&bottom, 14, &items)?;
        Ok(FigureInfo::new(
            name,
            "The measured outline in the seed frame (mm: y from the nut end, as the outline CSV and the printed CG; x from the nut centre), with the nut's \
             footprint, the vein, the strips, the centre of gravity and the principal axes",
            vec![panel],
        ))
    }))
}
