//! Line plots of one-key sweeps: each quantity against the swept key, with
//! the points that do not autorotate marked.

use super::*;
use crate::error::Result;
use std::path::Path;

pub(crate) fn line_figures(dir: &Path, d: &SweepData) -> Result<Vec<FigureInfo>> {
    let t = &d.table;
    let key = &d.keys[0];
    let mut out = Vec::new();
    if d.values[0].iter().any(|v| !v.is_finite()) {
        // A list of words (methods, polars) has no numeric axis to draw on.
        return Ok(out);
    }
    let key_axis = key_label(key);
    for &(col, label) in SWEEP_QUANTITIES {
        if t.col(col).is_none() {
            continue;
        }
        let every = defined_everywhere(col);
        // Break the line where the seed does not autorotate.
        let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        let mut masked_pts = Vec::new();
        let mut masked = Vec::new();
        let mut invalid = Vec::new();
        for r in 0..t.rows.len() {
            let x = t.num(r, key).unwrap_or(f64::NAN);
            let ok = outcome(t, r) == "autorotating";
            if outcome(t, r) == "invalid" {
                invalid.push(r);
            } else if !ok {
                masked.push(r);
            }
            match t.num(r, col) {
                Some(y) if ok || every => segments.last_mut().expect("one segment").push((x, y)),
                _ => {
                    if !segments.last().is_some_and(Vec::is_empty) {
                        segments.push(Vec::new());
                    }
                }
            }
            if !ok && outcome(t, r) != "invalid" && !every {
                masked_pts.push(x);
            }
        }
        let segs: Vec<Vec<(f64, f64)>> = segments.into_iter().filter(|s| !s.is_empty()).collect();
        if segs.is_empty() {
            continue;
        }
        let name = format!("line-{col}");
        let (_, _, ylo, _) = range_of(segs.iter().map(Vec::as_slice));
        let markers: Vec<(f64, f64)> = masked_pts.iter().map(|&x| (x, ylo)).collect();
        let xs_all: Vec<f64> = (0..t.rows.len()).filter_map(|r| t.num(r, key)).collect();
        let x_span = xs_all
            .iter()
            .copied()
            .fold(None, |acc: Option<(f64, f64)>, x| {
                Some(acc.map_or((x, x), |(a, b)| (a.min(x), b.max(x))))
            });
        let lines: Vec<Line> = segs
            .iter()
            .enumerate()
            .map(|(i, s)| Line {
                label: if i == 0 { col } else { "" },
                points: s,
                color: BLUE_,
            })
            .collect();
        let caption = format!("{label} against {key}; crosses mark points that do not autorotate");
        let panel = LinePanel {
            markers: &markers,
            x_span,
            ..LinePanel::new(label, &key_axis, label, lines)
        };
        let mut info = line_figure(dir, &name, &caption, (900, 480), &[panel])?;
        info.masked = masked.clone();
        info.invalid = invalid.clone();
        out.push(info);
    }
    Ok(out)
}
