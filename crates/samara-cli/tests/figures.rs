//! Figures a reviewer would accept, checked on the SVG files of every
//! command that draws (runs, sweeps, every study, continuations, a
//! frontier, validation, dispersal, optimize, fit and a measured seed's
//! outline): no text runs off the canvas, no two labels
//! overlap, no legend hides data, and every figure names its axes with a
//! unit.
//!
//! Text boxes are estimated from the SVG: a character of DejaVu Sans is at
//! most about 0.64 em wide (its digits are 0.636 em) and a line 1 em tall,
//! placed by `text-anchor` and `dy`, turned by `rotate(270)` for vertical
//! axis names.

mod common;
use common::samara;
use std::path::Path;

#[derive(Debug, Clone)]
struct TextBox {
    text: String,
    x0: f64,
    x1: f64,
    y0: f64,
    y1: f64,
    rotated: bool,
}

fn attr<'a>(tag: &'a str, name: &str) -> Option<&'a str> {
    let key = format!(" {name}=\"");
    let at = tag.find(&key)? + key.len();
    let end = tag[at..].find('"')?;
    Some(&tag[at..at + end])
}

fn unescape(s: &str) -> String {
    s.replace("&lt;", "<")
        .replace("&gt;", ">")
        .replace("&amp;", "&")
        .replace("&quot;", "\"")
}

/// Every `<text>` of an SVG with its estimated box, and the canvas size.
fn texts(svg: &str) -> (f64, f64, Vec<TextBox>) {
    let head = &svg[..svg.find('>').unwrap()];
    let width: f64 = attr(head, "width").unwrap().parse().unwrap();
    let height: f64 = attr(head, "height").unwrap().parse().unwrap();
    let mut out = Vec::new();
    let mut rest = svg;
    while let Some(at) = rest.find("<text") {
        rest = &rest[at..];
        let close = rest.find('>').unwrap();
        let tag = &rest[..close];
        let end = rest.find("</text>").unwrap();
        let text = unescape(rest[close + 1..end].trim());
        rest = &rest[end..];
        if text.is_empty() {
            continue;
        }
        let x: f64 = attr(tag, "x").unwrap().parse().unwrap();
        let y: f64 = attr(tag, "y").unwrap().parse().unwrap();
        let size: f64 = attr(tag, "font-size").unwrap().parse().unwrap();
        let w = text.chars().map(char_em).sum::<f64>() * size;
        // Where the box starts along the text's own direction.
        let along0 = match attr(tag, "text-anchor") {
            Some("middle") => -w / 2.0,
            Some("end") => -w,
            _ => 0.0,
        };
        // Across it: `dy` moves the baseline; the glyphs fill about 1 em above it.
        let dy = match attr(tag, "dy") {
            Some("0.76em") => 0.76 * size,
            Some("0.5ex") => 0.25 * size,
            Some("-0.5ex") => -0.25 * size,
            Some(other) => panic!("unknown dy {other}"),
            None => 0.0,
        };
        let rotated = attr(tag, "transform").is_some_and(|t| t.starts_with("rotate(270"));
        let b = if rotated {
            // Turned a quarter anticlockwise about (x, y): the text runs up.
            TextBox {
                text,
                x0: x + dy - 0.8 * size,
                x1: x + dy + 0.2 * size,
                y0: y - along0 - w,
                y1: y - along0,
                rotated,
            }
        } else {
            TextBox {
                text,
                x0: x + along0,
                x1: x + along0 + w,
                y0: y + dy - 0.8 * size,
                y1: y + dy + 0.2 * size,
                rotated,
            }
        };
        out.push(b);
    }
    (width, height, out)
}

/// Advance widths of DejaVu Sans in em (digits 0.636, `.` 0.318, `-`
/// 0.361), rounded up for the other characters.
fn char_em(c: char) -> f64 {
    match c {
        '0'..='9' => 0.636,
        '.' | ',' | ':' | ';' | ' ' | '|' | 'i' | 'l' | 'j' => 0.32,
        '-' | '(' | ')' | '[' | ']' | 'f' | 't' | 'r' => 0.40,
        'A'..='Z' | 'm' | 'w' => 0.80,
        _ => 0.64,
    }
}

fn overlap(a: &TextBox, b: &TextBox) -> bool {
    const GAP: f64 = 1.0;
    a.x0 < b.x1 - GAP && b.x0 < a.x1 - GAP && a.y0 < b.y1 - GAP && b.y0 < a.y1 - GAP
}

/// A segment from `a` to `b` passes through the open box `(x0, x1, y0, y1)`:
/// by separating axes (not the clipping samara's placement uses), it does
/// unless both ends lie beyond one side of the box, or all four corners on
/// one side of the segment's line.
fn segment_enters(a: (f64, f64), b: (f64, f64), (x0, x1, y0, y1): (f64, f64, f64, f64)) -> bool {
    if (a.0 <= x0 && b.0 <= x0)
        || (a.0 >= x1 && b.0 >= x1)
        || (a.1 <= y0 && b.1 <= y0)
        || (a.1 >= y1 && b.1 >= y1)
    {
        return false;
    }
    let side = |x: f64, y: f64| (b.0 - a.0) * (y - a.1) - (b.1 - a.1) * (x - a.0);
    let s = [side(x0, y0), side(x1, y0), side(x0, y1), side(x1, y1)];
    !(s.iter().all(|v| *v >= 0.0) || s.iter().all(|v| *v <= 0.0))
}

/// What a legend box drawn over a panel hides: every mark drawn before it
/// (lines, dots, filled cells) that reaches inside the box, less a 2 px
/// border. Grid lines (drawn faint) and the white canvas are not data.
fn covered_by_legends(svg: &str) -> Vec<String> {
    let mut drawn: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    let mut out = Vec::new();
    let num = |tag: &str, k: &str| attr(tag, k).and_then(|v| v.parse::<f64>().ok());
    for piece in svg.split('<').skip(1) {
        let tag = &piece[..piece.find('>').unwrap_or(piece.len())];
        let name = tag.split_whitespace().next().unwrap_or("");
        let opacity = num(tag, "opacity").unwrap_or(1.0);
        let fill = attr(tag, "fill").unwrap_or("");
        if name == "rect" && fill == "#FFFFFF" && (opacity - 0.85).abs() < 1e-9 {
            let (Some(x), Some(y), Some(w), Some(h)) = (
                num(tag, "x"),
                num(tag, "y"),
                num(tag, "width"),
                num(tag, "height"),
            ) else {
                continue;
            };
            let b = (x + 2.0, x + w - 2.0, y + 2.0, y + h - 2.0);
            for (what, pts) in &drawn {
                let hit = match pts.len() {
                    1 => {
                        let p = pts[0];
                        p.0 > b.0 && p.0 < b.1 && p.1 > b.2 && p.1 < b.3
                    }
                    _ => pts.windows(2).any(|s| segment_enters(s[0], s[1], b)),
                };
                if hit {
                    out.push(format!("the legend at ({x}, {y}) covers a {what}"));
                }
            }
            continue;
        }
        if opacity < 0.5 {
            continue;
        }
        let pts: Vec<(f64, f64)> = match name {
            "polyline" | "polygon" => attr(tag, "points")
                .unwrap_or("")
                .split_whitespace()
                .filter_map(|p| p.split_once(','))
                .filter_map(|(x, y)| Some((x.parse().ok()?, y.parse().ok()?)))
                .collect(),
            "line" => match (
                num(tag, "x1"),
                num(tag, "y1"),
                num(tag, "x2"),
                num(tag, "y2"),
            ) {
                (Some(a), Some(b), Some(c), Some(d)) => vec![(a, b), (c, d)],
                _ => continue,
            },
            "circle" => match (num(tag, "cx"), num(tag, "cy")) {
                (Some(a), Some(b)) => vec![(a, b)],
                _ => continue,
            },
            "rect" if fill != "#FFFFFF" && fill != "none" => {
                match (
                    num(tag, "x"),
                    num(tag, "y"),
                    num(tag, "width"),
                    num(tag, "height"),
                ) {
                    (Some(x), Some(y), Some(w), Some(h)) => {
                        vec![(x, y), (x + w, y), (x + w, y + h), (x, y + h), (x, y)]
                    }
                    _ => continue,
                }
            }
            _ => continue,
        };
        if !pts.is_empty() {
            let colour = attr(tag, "stroke").filter(|s| *s != "none").unwrap_or(fill);
            drawn.push((format!("{name} in {colour}"), pts));
        }
    }
    out.sort();
    out.dedup();
    out
}

fn check_svg(path: &Path, problems: &mut Vec<String>) {
    let svg = std::fs::read_to_string(path).unwrap();
    let (w, h, boxes) = texts(&svg);
    // The folder and the file, so that a study's sweeps are told apart.
    let name = path
        .iter()
        .rev()
        .take(2)
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect::<std::path::PathBuf>()
        .display()
        .to_string();
    for b in &boxes {
        if b.x0 < -0.5 || b.y0 < -0.5 || b.x1 > w + 0.5 || b.y1 > h + 0.5 {
            problems.push(format!(
                "{name}: `{}` runs off the {w}×{h} canvas: {b:?}",
                b.text
            ));
        }
    }
    for (i, a) in boxes.iter().enumerate() {
        for b in &boxes[i + 1..] {
            if overlap(a, b) {
                problems.push(format!("{name}: `{}` overlaps `{}`", a.text, b.text));
            }
        }
    }
    // Axis names carry a unit in brackets: at least one horizontal and one
    // vertical (rotated) name per figure, except the 3-D view, whose
    // names are horizontal.
    let units = |rot: bool| {
        boxes
            .iter()
            .filter(|b| b.rotated == rot && b.text.contains('['))
            .count()
    };
    // The fit's panels have no x axis: a measured value stands beside the
    // fitted one.
    if units(false) == 0 && !name.ends_with("fit.svg") {
        problems.push(format!("{name}: no horizontal axis name with a unit"));
    }
    if units(true) == 0 && !name.starts_with("trajectory") {
        problems.push(format!("{name}: no vertical axis name with a unit"));
    }
    for c in covered_by_legends(&svg) {
        problems.push(format!("{name}: {c}"));
    }
    // The entries of one legend (the 18 px swatches drawn in a column)
    // have distinct colours: two curves of a panel never share one.
    let mut legends: std::collections::BTreeMap<i64, Vec<(i64, String)>> = Default::default();
    for tag in svg.split("<polyline").skip(1) {
        let tag = &tag[..tag.find("/>").unwrap_or(tag.len())];
        let (Some(stroke), Some(points)) = (attr(tag, "stroke"), attr(tag, "points")) else {
            continue;
        };
        let xy: Vec<(f64, f64)> = points
            .split_whitespace()
            .filter_map(|p| p.split_once(','))
            .filter_map(|(x, y)| Some((x.parse().ok()?, y.parse().ok()?)))
            .collect();
        if let [(x0, y0), (x1, y1)] = xy[..] {
            if y0 == y1 && (x1 - x0 - 18.0).abs() < 0.5 && stroke != "#000000" {
                legends
                    .entry(x0.round() as i64)
                    .or_default()
                    .push((y0.round() as i64, stroke.to_string()));
            }
        }
    }
    for entries in legends.values() {
        for (i, a) in entries.iter().enumerate() {
            // Entries of one legend are at most ~20 px apart in a column.
            let same_legend = |b: &(i64, String)| (a.0 - b.0).abs() <= 20 * entries.len() as i64;
            if entries[i + 1..]
                .iter()
                .any(|b| same_legend(b) && b.1 == a.1)
            {
                problems.push(format!("{name}: two legend entries drawn in {}", a.1));
            }
        }
    }
    // Tick labels read as a person writes them: no negative zero, and an
    // axis whose ticks are all whole numbers does not print ".0" on each.
    let numbers: Vec<(&TextBox, f64)> = boxes
        .iter()
        .filter_map(|b| b.text.trim().parse::<f64>().ok().map(|v| (b, v)))
        .collect();
    for (b, v) in &numbers {
        if *v == 0.0 && b.text.trim().starts_with('-') {
            problems.push(format!("{name}: a tick reads `{}`", b.text));
        }
    }
    // A row of labels shares its top (an x axis), a column its right edge
    // (a y axis).
    let mut axes: std::collections::BTreeMap<(bool, i64), Vec<&str>> = Default::default();
    for (b, _) in &numbers {
        axes.entry((true, b.y0.round() as i64))
            .or_default()
            .push(&b.text);
        axes.entry((false, b.x1.round() as i64))
            .or_default()
            .push(&b.text);
    }
    for ((row, _), labels) in axes {
        let whole_with_decimals = labels.iter().all(|t| {
            t.split_once('.')
                .is_some_and(|(_, d)| !d.is_empty() && d.chars().all(|c| c == '0'))
        });
        if labels.len() >= 3 && whole_with_decimals {
            problems.push(format!(
                "{name}: an {} axis of whole numbers with spurious decimals: {}",
                if row { "x" } else { "y" },
                labels.join(" ")
            ));
        }
    }
}

fn check_folder(dir: &Path, problems: &mut Vec<String>) -> usize {
    let mut n = 0;
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        let p = e.path();
        if p.extension().is_some_and(|x| x == "svg") {
            check_svg(&p, problems);
            n += 1;
        } else if p.is_dir() {
            // A study of two sweeps keeps each in a folder of its own.
            n += check_folder(&p, problems);
        }
    }
    n
}

fn ok(args: &[&str]) {
    let (code, _, err) = samara(args);
    assert_eq!(code, 0, "{args:?}: {err}");
}

#[test]
fn figures_have_no_clipped_or_overlapping_text_and_name_their_axes() {
    let root = tempfile::tempdir().unwrap();
    let d = |n: &str| root.path().join(n);
    let s = |p: &std::path::PathBuf| p.to_str().unwrap().to_string();
    ok(&["run", "--quiet", "--out", &s(&d("run"))]);
    ok(&["study", "timestep", "--quiet", "--out", &s(&d("timestep"))]);
    ok(&["study", "strips", "--quiet", "--out", &s(&d("strips"))]);
    ok(&[
        "study",
        "rod-position",
        "--quiet",
        "--preset",
        "thesis-geometry",
        "--out",
        &s(&d("rodpos")),
    ]);
    ok(&[
        "continue",
        "--homotopy",
        "thesis-inertia",
        "--out",
        &s(&d("cont")),
    ]);
    ok(&[
        "continue",
        "--quiet",
        "--param",
        "geometry.rod.mass_fraction=0:0.5",
        "--preset",
        "thesis-geometry",
        "--out",
        &s(&d("branch")),
    ]);
    ok(&["validate", "--quiet", "--out", &s(&d("validate"))]);
    ok(&[
        "disperse",
        "--quiet",
        "--n",
        "30",
        "--set",
        "release.height=60",
        "--set",
        "wind.model=uniform",
        "--set",
        "wind.speed=1",
        "--set",
        "wind.turbulence=ou",
        "--set",
        "wind.u_star=0.3",
        "--out",
        &s(&d("disperse")),
    ]);
    ok(&[
        "run",
        "--quiet",
        "--set",
        "release.height=40",
        "--set",
        "wind.model=uniform",
        "--set",
        "wind.speed=0.5",
        "--out",
        &s(&d("landing")),
    ]);
    // Sweeps with a key of words: alone (the words on the x axis), and
    // beside a numeric key (one line per word).
    let t20 = "integrator.t_end=20";
    let words = s(&d("words"));
    ok(&[
        "sweep",
        "--quiet",
        "--list",
        "integrator.method=ab4,rk4,dp5",
        "--set",
        t20,
        "--out",
        &words,
    ]);
    let lines = s(&d("lines"));
    let grid = "fluid.density_ratio=200:400:3";
    let list = "integrator.method=ab4,rk4";
    ok(&[
        "sweep", "--quiet", "--grid", grid, "--list", list, "--set", t20, "--out", &lines,
    ]);
    for (f, names) in [
        ("words", &["ab4", "rk4", "dp5"][..]),
        ("lines", &["ab4", "rk4"]),
    ] {
        let svg = std::fs::read_to_string(d(f).join("line-w_d.svg"))
            .expect("a figure of a sweep over words");
        let (_, _, boxes) = texts(&svg);
        for w in names {
            assert!(boxes.iter().any(|b| b.text == *w), "{f}: no label `{w}`");
        }
    }
    // The remaining studies (but `physics`, a table of switches that draws
    // nothing), the searches, a frontier and a measured seed's outline:
    // every command that draws.
    let studies = ["rod-mass", "fixed-cg", "gamma", "robustness", "rotor"];
    for st in studies {
        ok(&["study", st, "--quiet", "--out", &s(&d(st))]);
    }
    let optimize = s(&d("optimize"));
    let mut args = vec!["optimize", "--quiet"];
    args.extend(common::ROD_SEARCH);
    args.extend(["--out", &optimize]);
    ok(&args);
    let fit = s(&d("fit"));
    let mut args = vec!["fit", "--quiet"];
    args.extend(common::SUGAR_MAPLE_FIT);
    args.extend(["--out", &fit]);
    ok(&args);
    ok(&["frontier", "--quiet", "--out", &s(&d("frontier"))]);
    let outline = common::example_seed("sycamore-a.csv");
    let seed = s(&d("seed"));
    let mut args = vec!["seed", "--quiet", "--outline", outline.to_str().unwrap()];
    args.extend(common::SYCAMORE_MASSES);
    args.extend(["--out", &seed]);
    ok(&args);
    let mut problems = Vec::new();
    let mut n = 0;
    let folders = [
        "run", "timestep", "strips", "rodpos", "cont", "branch", "words", "lines", "validate",
        "disperse", "landing", "optimize", "fit", "frontier", "seed",
    ];
    for f in folders.iter().chain(&studies) {
        let before = n;
        n += check_folder(&d(f), &mut problems);
        assert!(n > before, "{f}: no figure drawn");
    }
    // 278 when written; 220 once the figures of quantities that are the
    // same at every point of a sweep were no longer drawn (issue 40, 13).
    assert!(n >= 200, "only {n} figures checked (220 expected)");
    assert!(
        problems.is_empty(),
        "{} problems:\n{}",
        problems.len(),
        problems.join("\n")
    );
}

/// The checker itself: a label past the edge, two labels on top of each
/// other and a figure without units are all caught.
#[test]
fn the_checker_catches_clipped_overlapping_unitless_and_badly_ticked_text() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.svg");
    std::fs::write(
        &p,
        r##"<svg width="100" height="50" viewBox="0 0 100 50" xmlns="http://www.w3.org/2000/svg">
<text x="2" y="20" dy="0.5ex" text-anchor="end" font-family="sans-serif" font-size="10">-160.0</text>
<text x="50" y="30" text-anchor="middle" font-family="sans-serif" font-size="10">80.0</text>
<text x="54" y="30" text-anchor="middle" font-family="sans-serif" font-size="10">90.0</text>
<text x="70" y="30" text-anchor="middle" font-family="sans-serif" font-size="10">100.0</text>
<text x="90" y="40" text-anchor="middle" font-family="sans-serif" font-size="10">-0.0</text>
<polyline fill="none" opacity="1" stroke="#1F77B4" stroke-width="2" points="20,48 95,2 "/>
<line opacity="0.2" stroke="#000000" stroke-width="1" x1="70" y1="0" x2="70" y2="50"/>
<rect x="55" y="5" width="40" height="25" opacity="0.85" fill="#FFFFFF" stroke="none"/>
<polyline fill="none" opacity="1" stroke="#D62728" stroke-width="1" points="60,10 78,10 "/>
<polyline fill="none" opacity="1" stroke="#D62728" stroke-width="1" points="60,25 78,25 "/>
</svg>"##,
    )
    .unwrap();
    let mut problems = Vec::new();
    check_svg(&p, &mut problems);
    let all = problems.join("\n");
    assert!(all.contains("`-160.0` runs off"), "{all}");
    assert!(all.contains("`80.0` overlaps `90.0`"), "{all}");
    assert!(all.contains("no horizontal axis name with a unit"), "{all}");
    assert!(all.contains("a tick reads `-0.0`"), "{all}");
    assert!(all.contains("two legend entries drawn in #D62728"), "{all}");
    // The data line under the legend is caught; the faint grid line is not
    // data, and the legend's own swatches drawn after it are not covered.
    assert!(
        all.contains("the legend at (55, 5) covers a polyline in #1F77B4"),
        "{all}"
    );
    assert_eq!(all.matches("covers").count(), 1, "{all}");
    assert!(
        all.contains("an x axis of whole numbers with spurious decimals: 80.0 90.0 100.0"),
        "{all}"
    );
}

/// Issue 40, item 13 (kernel.png): the README's maple ensemble drives the
/// 2Dt search to its edge (p = 1e6: no 2Dt kernel is that narrow), which
/// was still drawn and labelled "2Dt (fitted)". A fit at the edge of its
/// search is not drawn, and the caption says which and why.
#[test]
fn a_kernel_fit_at_the_edge_of_its_search_is_not_drawn() {
    let root = tempfile::tempdir().unwrap();
    let d = root.path().join("maple");
    let (code, _, err) = common::samara(&[
        "disperse",
        "--n",
        "200",
        "--set",
        "units.chord_m=0.03",
        "--set",
        "release.height_m=15",
        "--set",
        "wind.model=log",
        "--set",
        "wind.u_star=0.55",
        "--set",
        "wind.turbulence=ou",
        "--quiet",
        "--out",
        d.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let read = |f: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(d.join(f)).unwrap()).unwrap()
    };
    let v = read("dispersal.json");
    assert_eq!(v["two_dt"]["at_search_bound"], true, "{}", v["two_dt"]);
    assert_ne!(v["wald"]["at_search_bound"], true);
    let figs = read("figures.json");
    let kernel = figs
        .as_array()
        .unwrap()
        .iter()
        .find(|f| f["name"] == "kernel")
        .unwrap();
    let caption = kernel["caption"].as_str().unwrap();
    assert!(
        caption.contains("not drawn: 2Dt (its likelihood"),
        "{caption}"
    );
    assert!(!caption.contains("not drawn: WALD"), "{caption}");
}
