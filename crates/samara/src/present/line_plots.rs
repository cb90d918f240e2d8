//! Line plots of sweeps over one numeric key: each quantity against the
//! key, with the points that do not autorotate marked, and one line per
//! word when a second axis is a list of words (methods, polars). A sweep
//! over words alone puts the words on the x axis, each a short bar.

use super::*;
use crate::error::Result;
use crate::table::Table;
use std::path::Path;

/// Colours of the lines of successive words.
const WORD_COLORS: [RGBColor; 4] = [BLUE_, ORANGE_, GREEN_, PURPLE_];

/// The words of axis `k` of a sweep, from the table's column (in order of
/// first appearance).
fn words(t: &Table, key: &str) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for r in 0..t.rows.len() {
        if let Some(w) = t.text(r, key) {
            if !out.iter().any(|o| o == w) {
                out.push(w.to_string());
            }
        }
    }
    out
}

pub(crate) fn line_figures(dir: &Path, d: &SweepData) -> Result<Vec<FigureInfo>> {
    let t = &d.table;
    let numeric: Vec<usize> = (0..d.keys.len())
        .filter(|&k| d.values[k].iter().all(|v| v.is_finite()))
        .collect();
    let worded: Vec<usize> = (0..d.keys.len()).filter(|k| !numeric.contains(k)).collect();
    let (x_key, group) = match (numeric.as_slice(), worded.as_slice()) {
        ([x], []) => (Some(d.keys[*x].clone()), None),
        ([x], [g]) => (Some(d.keys[*x].clone()), Some(d.keys[*g].clone())),
        ([], [g]) => (None, Some(d.keys[*g].clone())),
        _ => return Ok(Vec::new()),
    };
    let groups: Vec<Option<String>> = match &group {
        Some(g) => words(t, g).into_iter().map(Some).collect(),
        None => vec![None],
    };
    let categories: Vec<String> = groups.iter().flatten().cloned().collect();
    let axis_name = match (&x_key, &group) {
        (Some(k), _) => key_label(k),
        (None, Some(g)) => g.clone(),
        (None, None) => unreachable!("a line figure has an axis"),
    };
    let mut out = Vec::new();
    let flat = flat_quantities(t);
    for &(col, label) in SWEEP_QUANTITIES {
        if t.col(col).is_none() || flat.contains(&col) {
            continue;
        }
        let every = defined_everywhere(col);
        let mut masked = Vec::new();
        let mut invalid = Vec::new();
        let mut masked_x = Vec::new();
        // Per word: the line, broken where the seed does not autorotate.
        let mut per_group: Vec<Vec<Vec<(f64, f64)>>> = Vec::new();
        for (gi, g) in groups.iter().enumerate() {
            let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
            for r in 0..t.rows.len() {
                if let (Some(g), Some(gk)) = (g, &group) {
                    if t.text(r, gk) != Some(g.as_str()) {
                        continue;
                    }
                }
                let x = match &x_key {
                    Some(k) => t.num(r, k).unwrap_or(f64::NAN),
                    None => gi as f64,
                };
                let ok = outcome(t, r) == "autorotating";
                if outcome(t, r) == "invalid" {
                    invalid.push(r);
                } else if !ok {
                    masked.push(r);
                    if !every {
                        masked_x.push(x);
                    }
                }
                match t.num(r, col) {
                    Some(y) if ok || every => {
                        let seg = segments.last_mut().expect("one segment");
                        if x_key.is_none() {
                            // A word: a short bar around its place.
                            seg.push((x - 0.3, y));
                            seg.push((x + 0.3, y));
                        } else {
                            seg.push((x, y));
                        }
                    }
                    _ => {
                        if !segments.last().is_some_and(Vec::is_empty) {
                            segments.push(Vec::new());
                        }
                    }
                }
            }
            per_group.push(segments.into_iter().filter(|s| !s.is_empty()).collect());
        }
        if per_group.iter().all(Vec::is_empty) {
            continue;
        }
        // These quantities are of order one in units of c, so values all
        // within 1e-9 of zero are zero to the solvers' round-off (the pitch
        // of a symmetric rotor, 5e-14 deg): drawn at zero, not as noise
        // with twelve decimals on the axis.
        let all_zero = per_group
            .iter()
            .flatten()
            .flatten()
            .all(|p| p.1.abs() <= 1e-9);
        if all_zero {
            for p in per_group.iter_mut().flatten().flatten() {
                p.1 = 0.0;
            }
        }
        let name = format!("line-{col}");
        let (_, _, ylo, _) = range_of(per_group.iter().flatten().map(Vec::as_slice));
        let markers: Vec<(f64, f64)> = masked_x.iter().map(|&x| (x, ylo)).collect();
        let x_span = match &x_key {
            Some(k) => (0..t.rows.len()).filter_map(|r| t.num(r, k)).fold(
                None,
                |acc: Option<(f64, f64)>, x| {
                    Some(acc.map_or((x, x), |(a, b)| (a.min(x), b.max(x))))
                },
            ),
            None => Some((-0.5, groups.len() as f64 - 0.5)),
        };
        let mut lines: Vec<Line> = Vec::new();
        for (gi, segs) in per_group.iter().enumerate() {
            let (text, color) = match &groups[gi] {
                Some(w) => (w.as_str(), WORD_COLORS[gi % WORD_COLORS.len()]),
                None => (col, BLUE_),
            };
            for (i, s) in segs.iter().enumerate() {
                lines.push(Line {
                    label: if i == 0 { text } else { "" },
                    points: s,
                    color,
                });
            }
        }
        let over = match (&x_key, &group) {
            (Some(k), Some(g)) => format!("{k}, one line per {g}"),
            (Some(k), None) => k.clone(),
            (None, Some(g)) => g.clone(),
            (None, None) => unreachable!(),
        };
        let caption = format!("{label} against {over}; crosses mark points that do not autorotate");
        let panel = LinePanel {
            markers: &markers,
            x_span,
            categories: x_key.is_none().then_some(categories.as_slice()),
            ..LinePanel::new(label, &axis_name, label, lines)
        };
        let mut info = line_figure(dir, &name, &caption, (900, 480), &[panel])?;
        info.masked = masked;
        info.invalid = invalid;
        out.push(info);
    }
    Ok(out)
}
