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
    let file = std::fs::File::open(&shot).expect("a screenshot");
    let mut reader = png::Decoder::new(std::io::BufReader::new(file))
        .read_info()
        .unwrap();
    let mut buf = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut buf).unwrap();
    let ch = info.color_type.samples();
    let (w, h) = (info.width as usize, info.height as usize);
    let px = |x: usize, y: usize| {
        let i = (y * w + x) * ch;
        (buf[i], buf[i + 1], buf[i + 2])
    };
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
