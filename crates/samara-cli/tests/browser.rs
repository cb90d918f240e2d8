//! `report.html` in a real browser: headless Chromium (Debian package
//! `chromium`) parses every inlined figure and the screenshot shows them.
//!
//! The check needs a browser, so it is `#[ignore]`d in a plain
//! `cargo test` (which then lists it as ignored, never as passed) and run
//! by `.ci/run`, which installs Chromium, with `--ignored`. Asked for
//! without a browser on the machine, it fails. README: "Checking the
//! report by hand".

use std::path::{Path, PathBuf};
use std::process::Command;

fn chromium() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("SAMARA_CHROMIUM") {
        return Some(PathBuf::from(p));
    }
    ["chromium", "chromium-browser", "google-chrome"]
        .iter()
        .find_map(|name| {
            std::env::var_os("PATH")?
                .to_str()?
                .split(':')
                .map(|d| Path::new(d).join(name))
                .find(|p| p.is_file())
        })
}

fn browser(exe: &Path, profile: &Path, args: &[&str]) -> std::process::Output {
    Command::new(exe)
        .args([
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-quic",
            "--no-first-run",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--hide-scrollbars",
        ])
        .arg(format!("--user-data-dir={}", profile.display()))
        .args(args)
        .output()
        .expect("start chromium")
}

#[test]
#[ignore = "needs headless Chromium: cargo test --release -p samara-cli --test browser -- --ignored"]
fn report_renders_in_headless_chromium() {
    let exe = chromium().expect(
        "no Chromium found (install the `chromium` package, or set SAMARA_CHROMIUM to a Chromium executable)",
    );
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let st = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(["run", "--quiet", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(st.status.success());
    let url = format!("file://{}", out.join("report.html").display());
    let figures: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("figures.json")).unwrap()).unwrap();
    let n_fig = figures.as_array().unwrap().len();

    // The browser's DOM holds every figure as a parsed SVG element.
    let profile = dir.path().join("profile");
    let dom = browser(&exe, &profile, &["--dump-dom", &url]);
    let dom = String::from_utf8_lossy(&dom.stdout);
    assert_eq!(
        dom.matches("<svg").count(),
        n_fig,
        "figures in the rendered DOM"
    );
    assert_eq!(dom.matches("<figure").count(), n_fig);

    // The screenshot is not blank and shows the figures' colours.
    let shot = dir.path().join("shot.png");
    browser(
        &exe,
        &profile,
        &[
            "--window-size=1200,6000",
            &format!("--screenshot={}", shot.display()),
            &url,
        ],
    );
    let (w, h, pix) = pixels(&shot);
    let px = |x: usize, y: usize| pix[y * w + x];
    let near = |a: (u8, u8, u8), b: (u8, u8, u8)| {
        (a.0 as i32 - b.0 as i32).abs()
            + (a.1 as i32 - b.1 as i32).abs()
            + (a.2 as i32 - b.2 as i32).abs()
            < 40
    };
    let mut inked_rows = 0;
    let mut last_ink = 0;
    let colours = [
        (0x1F, 0x77, 0xB4),
        (0xFF, 0x7F, 0x0E),
        (0x2C, 0xA0, 0x2C),
        (0x94, 0x67, 0xBD),
    ];
    let mut seen = [0usize; 4];
    for y in 0..h {
        let mut ink = false;
        for x in (0..w).step_by(2) {
            let p = px(x, y);
            if p.0 < 200 || p.1 < 200 || p.2 < 200 {
                ink = true;
            }
            for (k, c) in colours.iter().enumerate() {
                if near(p, *c) {
                    seen[k] += 1;
                }
            }
        }
        if ink {
            inked_rows += 1;
            last_ink = y;
        }
    }
    assert!(
        inked_rows > h / 4,
        "the page is mostly blank: {inked_rows} of {h} rows have ink"
    );
    assert!(
        last_ink > 3500,
        "content ends at row {last_ink}: figures missing below?"
    );
    assert!(
        seen.iter().all(|&s| s > 200),
        "figure colours on screen: {seen:?}"
    );
}

/// The width, height and RGB pixels (row by row) of a PNG screenshot.
fn pixels(path: &Path) -> (usize, usize, Vec<(u8, u8, u8)>) {
    let file = std::fs::File::open(path).expect("a screenshot");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let px = buf[..info.buffer_size()]
        .chunks(ch)
        .map(|p| (p[0], p[1], p[2]))
        .collect();
    (info.width as usize, info.height as usize, px)
}

/// A `data-NAME="…"` attribute of the dumped `<body>`.
fn body_attr(dom: &str, name: &str) -> String {
    let body = &dom[dom.find("<body").expect("a body")..];
    let body = &body[..body.find('>').unwrap()];
    let key = format!("data-{name}=\"");
    let from = body
        .find(&key)
        .unwrap_or_else(|| panic!("no {key} in {body}"))
        + key.len();
    body[from..from + body[from..].find('"').unwrap()].to_string()
}

/// The text of the readout cell `rK`.
fn readout(dom: &str, k: usize) -> String {
    let key = format!("id=\"r{k}\">");
    let from = dom.find(&key).unwrap_or_else(|| panic!("no readout r{k}")) + key.len();
    dom[from..from + dom[from..].find('<').unwrap()].to_string()
}

fn run_folder(root: &Path, name: &str, args: &[&str]) -> PathBuf {
    let out = root.join(name);
    let st = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args(["run", "--quiet", "--out", out.to_str().unwrap()])
        .args(args)
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    assert!(
        out.join("flight.html").exists(),
        "samara run writes the viewer"
    );
    out
}

#[test]
#[ignore = "needs headless Chromium: cargo test --release -p samara-cli --test browser -- --ignored"]
fn the_flight_viewer_plays_offline_in_headless_chromium() {
    let exe = chromium().expect("no Chromium found (install the `chromium` package)");
    let dir = tempfile::tempdir().unwrap();
    let profile = dir.path().join("profile");
    let run = run_folder(dir.path(), "run", &[]);
    let page = format!("file://{}", run.join("flight.html").display());
    let report = std::fs::read_to_string(run.join("report.html")).unwrap();
    assert!(
        report.contains("href=\"flight.html\""),
        "report.html links the viewer"
    );

    // Scrubbed to t = 30 and paused: the readout is timeseries.csv's row.
    let dom = browser(
        &exe,
        &profile,
        &[
            "--virtual-time-budget=500",
            "--dump-dom",
            &format!("{page}#t=30&paused"),
        ],
    );
    let dom = String::from_utf8_lossy(&dom.stdout).to_string();
    assert_eq!(body_attr(&dom, "errors"), "0", "no script error");
    assert_eq!(
        body_attr(&dom, "resources"),
        "0",
        "the page fetched nothing"
    );
    let csv = std::fs::read_to_string(run.join("timeseries.csv")).unwrap();
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let row: Vec<f64> = csv
        .lines()
        .skip(1)
        .map(|l| {
            l.split(',')
                .map(|c| c.parse().unwrap_or(f64::NAN))
                .collect::<Vec<f64>>()
        })
        .find(|r| r[0] == 30.0)
        .unwrap();
    let col = |n: &str| row[header.iter().position(|h| *h == n).unwrap()];
    assert_eq!(readout(&dom, 0), "30.000");
    assert_eq!(readout(&dom, 1), format!("{:.4}", col("w_d")));
    assert_eq!(readout(&dom, 2), format!("{:.4}", col("omega")));
    assert_eq!(readout(&dom, 3), format!("{:.3}°", col("beta_deg")));
    assert_eq!(readout(&dom, 4), format!("{:.3}°", col("theta_deg")));
    // Issue 40, item 13: the readout names its units.
    for label in ["t [√(c/g)]", "w_d [√(gc)]", "Ω [√(g/c)]"] {
        assert!(dom.contains(label), "the readout names {label}");
    }

    // It animates: two screenshots a second apart differ, and the seed is
    // on screen in its colours (wing tan, nut and rod brown: r > g > b).
    let shot = |name: &str, budget: &str| {
        let p = dir.path().join(name);
        browser(
            &exe,
            &profile,
            &[
                "--window-size=1000,700",
                &format!("--virtual-time-budget={budget}"),
                &format!("--screenshot={}", p.display()),
                &format!("{page}#t=20"),
            ],
        );
        pixels(&p).2
    };
    let a = shot("a.png", "1000");
    let b = shot("b.png", "2000");
    assert_eq!(a.len(), b.len());
    let changed = a.iter().zip(&b).filter(|(p, q)| p != q).count();
    assert!(changed > 500, "{changed} pixels changed in a second");
    let seed_ink = a
        .iter()
        .filter(|p| p.0 > p.1 && p.1 > p.2 && p.0 as i32 - p.2 as i32 > 60 && p.0 < 230)
        .count();
    assert!(seed_ink > 1500, "{seed_ink} pixels in the seed's colours");

    // The autorotating default and the tumbling thesis-geometry seed both
    // play to the end (10x, on virtual time).
    let tumbling = run_folder(dir.path(), "tumbling", &["--preset", "thesis-geometry"]);
    // A rotor of two coned wings: every wing drawn, turned into place.
    let rotor = run_folder(
        dir.path(),
        "rotor",
        &[
            "--preset",
            "thesis-geometry",
            "--set",
            "rotor.wings=2",
            "--set",
            "rotor.dihedral_deg=15",
        ],
    );
    for r in [&run, &tumbling, &rotor] {
        let dom = browser(
            &exe,
            &profile,
            &[
                "--virtual-time-budget=9000",
                "--dump-dom",
                &format!("file://{}#speed=10", r.join("flight.html").display()),
            ],
        );
        let dom = String::from_utf8_lossy(&dom.stdout).to_string();
        assert_eq!(body_attr(&dom, "errors"), "0", "{}", r.display());
        assert_eq!(
            body_attr(&dom, "ended"),
            "true",
            "{} plays to the end",
            r.display()
        );
    }
}

#[test]
#[ignore = "needs headless Chromium: cargo test --release -p samara-cli --test browser -- --ignored"]
fn the_dispersal_viewer_shows_the_landings() {
    let exe = chromium().expect("no Chromium found (install the `chromium` package)");
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("d");
    let st = Command::new(env!("CARGO_BIN_EXE_samara"))
        .args([
            "disperse",
            "--quiet",
            "--n",
            "40",
            "--out",
            out.to_str().unwrap(),
        ])
        .args(["--set", "release.height=40", "--set", "wind.model=log"])
        .args(["--set", "wind.u_star=0.55", "--set", "wind.turbulence=ou"])
        .output()
        .unwrap();
    assert!(
        st.status.success(),
        "{}",
        String::from_utf8_lossy(&st.stderr)
    );
    let paths = std::fs::read_to_string(out.join("paths.csv")).unwrap();
    assert!(paths.lines().count() > 100, "sampled trajectories kept");
    let page = format!("file://{}", out.join("flight.html").display());
    let dom = browser(
        &exe,
        &dir.path().join("p"),
        &["--virtual-time-budget=500", "--dump-dom", &page],
    );
    let dom = String::from_utf8_lossy(&dom.stdout).to_string();
    assert_eq!(body_attr(&dom, "errors"), "0");
    assert_eq!(readout(&dom, 0), "40", "flights that landed");
    let shot = dir.path().join("d.png");
    browser(
        &exe,
        &dir.path().join("p"),
        &[
            "--window-size=1000,700",
            "--virtual-time-budget=500",
            &format!("--screenshot={}", shot.display()),
            &page,
        ],
    );
    // Landing points are drawn in the flight-time colours of landings.png
    // (viridis: dark purple for the shortest flights, yellow-green for the
    // longest); the page's background, text and paths are neither.
    let (w, h, px) = pixels(&shot);
    // The scene is framed on the landings, not on the release point: the
    // coloured landing dots span a good part of the canvas.
    // (Below the legend, whose colour bar is coloured too.)
    let coloured: Vec<(usize, usize)> = (100 * w..px.len())
        .filter(|&i| {
            let (r, g, b) = px[i];
            let (hi, lo) = (r.max(g).max(b), r.min(g).min(b));
            hi - lo > 60
        })
        .map(|i| (i % w, i / w))
        .collect();
    let span = |f: fn(&(usize, usize)) -> usize| {
        coloured.iter().map(f).max().unwrap_or(0) - coloured.iter().map(f).min().unwrap_or(0)
    };
    let (sx, sy) = (span(|p| p.0), span(|p| p.1));
    assert!(
        // Framed on the release point, 40 flights from 40 c spanned 148 x
        // 119 px of 1000 x 700; framed on the scene, 271 x 218.
        sx * 5 > w || sy * 5 > h,
        "the landings span {sx} x {sy} px of the {w} x {h} canvas"
    );
    let dark = px
        .iter()
        .filter(|p| p.0 < 110 && p.1 < 60 && p.2 > 70)
        .count();
    let light = px.iter().filter(|p| p.1 > 170 && p.2 < 140).count();
    assert!(
        dark > 20 && light > 20,
        "landing colours: {dark} dark purple, {light} yellow-green pixels"
    );
}
