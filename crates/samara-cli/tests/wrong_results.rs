//! No confident wrong numbers (issue 38, items 4–12): each test is the
//! issue's reproduction, which gave exit 0 and a wrong or meaningless
//! answer before the fix.

mod common;
use common::samara;
use std::path::Path;

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Item 8: the stability intervals of a continued branch start and end at
/// the located bifurcations ("stable from 0.713450" was printed beside a
/// Hopf point located at 2.296, and "to 88.863765" beside 88.917).
#[test]
fn stability_segments_end_at_the_located_bifurcations() {
    let root = tempfile::tempdir().unwrap();
    for (param, preset_wings) in [
        ("rotor.fold_deg=-90:90", true),
        ("rotor.dihedral_deg=0:60", true),
    ] {
        let out = root.path().join(param.split('=').next().unwrap());
        let mut args = vec!["continue", "--preset", "thesis-geometry"];
        if preset_wings {
            args.extend(["--set", "rotor.wings=2"]);
        }
        args.extend(["--param", param, "--no-plots", "--json", "--out", s(&out)]);
        let (code, stdout, err) = samara(&args);
        assert_eq!(code, 0, "{param}: {err}");
        let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
        let located: Vec<f64> = v["bifurcations"]
            .as_array()
            .unwrap()
            .iter()
            .map(|b| b["p"].as_f64().unwrap())
            .collect();
        let segs = v["stability_segments"].as_array().unwrap();
        assert!(segs.len() >= 2, "{param}: {segs:?}");
        for w in segs.windows(2) {
            let at = w[0]["to"].as_f64().unwrap();
            assert_eq!(w[0]["to"], w[1]["from"], "{param}: {segs:?}");
            assert!(
                located.contains(&at),
                "{param}: a segment ends at {at}, not at a located bifurcation {located:?}"
            );
        }
        // Every ordinary point of `branch.csv` strictly inside a segment
        // has that segment's verdict.
        let csv = std::fs::read_to_string(out.join("branch.csv")).unwrap();
        let mut lines = csv.lines();
        let head: Vec<&str> = lines.next().unwrap().split(',').collect();
        let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
        let (kind, p, stable) = (col("kind"), col("p"), col("stable"));
        for line in lines {
            let f: Vec<&str> = line.split(',').collect();
            if f[kind] != "regular" {
                continue;
            }
            let pv: f64 = f[p].parse().unwrap();
            for sg in segs {
                let (a, b) = (sg["from"].as_f64().unwrap(), sg["to"].as_f64().unwrap());
                if pv > a.min(b) && pv < a.max(b) {
                    assert_eq!(
                        f[stable] == "true",
                        sg["stable"].as_bool().unwrap(),
                        "{param}: the row at {pv} lies in {sg}"
                    );
                }
            }
        }
    }
}

/// Item 9: seeds that land within round-off of their release point (a
/// symmetric two-winged rotor in still air) have no kernel; a WALD of
/// `mu = 2e-9` was fitted to the rounding errors before.
#[test]
fn distances_at_round_off_fit_no_kernel() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("k");
    let (code, stdout, err) = samara(&[
        "disperse",
        "--preset",
        "thesis-geometry",
        "--set",
        "rotor.wings=2",
        "--n",
        "5",
        "--set",
        "release.height=100",
        "--vary",
        "rotor.dihedral_deg=uniform(0,100)",
        "--no-plots",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(stdout.contains("no kernel fitted"), "{stdout}");
    assert!(!stdout.contains("WALD mu"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("dispersal.json")).unwrap())
            .unwrap();
    assert!(v["wald"].is_null(), "{}", v["wald"]);
}

/// Item 10: a study validates its base case before it flies a variant
/// (`study rotor --set rotor.wings=8` exited 0 with 22 invalid rows).
/// Item 18: `study robustness --preset thesis` said "base preset thesis"
/// and flew Sycamore A; a parametric case the user names is refused.
#[test]
fn a_study_of_an_invalid_base_is_refused_and_writes_nothing() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("r");
    let (code, _, err) = samara(&[
        "study",
        "rotor",
        "--set",
        "rotor.wings=8",
        "--no-plots",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("rotor.wings = 8"), "{err}");
    assert!(!out.exists());
    let (code, _, err) = samara(&[
        "study",
        "robustness",
        "--preset",
        "thesis",
        "--no-plots",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("`thesis` has no [measured]"), "{err}");
    assert!(!out.exists());
}

/// Item 11: a count or a word cannot be continued, bounded by a frontier or
/// drawn from a distribution; each is refused by name (frontier exited 0
/// with "no frontier"; the others printed serde's own text).
#[test]
fn integer_and_word_keys_are_refused_by_name_where_a_real_is_needed() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("o");
    let o = s(&out);
    let cases: [(&[&str], &str); 5] = [
        (
            &[
                "frontier",
                "--param",
                "aero.strips=10:20",
                "--param",
                "geometry.rod.dx=0:0.3",
                "--out",
                o,
            ],
            "--param aero.strips: a whole number",
        ),
        (
            &["continue", "--param", "aero.strips=4:20", "--out", o],
            "--param aero.strips: a whole number",
        ),
        (
            &["continue", "--param", "rotor.wings=1:2", "--out", o],
            "--param rotor.wings: a whole number",
        ),
        (
            &["continue", "--param", "integrator.method=1:2", "--out", o],
            "--param integrator.method: a word",
        ),
        (
            &[
                "disperse",
                "--n",
                "3",
                "--set",
                "release.height=10",
                "--vary",
                "aero.strips=uniform(10,20)",
                "--out",
                o,
            ],
            "--vary aero.strips: a whole number",
        ),
    ];
    for (args, want) in cases {
        let (code, _, err) = samara(args);
        assert_eq!(code, 2, "{args:?}: {err}");
        assert!(err.contains(want), "{args:?}: {err}");
        assert!(!out.exists(), "{args:?} wrote {o}");
    }
}

/// The index of column `n` in the header of the CSV file `p`.
fn col_of(p: &Path, n: &str) -> usize {
    let t = std::fs::read_to_string(p).unwrap();
    t.lines()
        .next()
        .unwrap()
        .split(',')
        .position(|h| h == n)
        .unwrap()
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).unwrap();
    for e in std::fs::read_dir(from).unwrap().flatten() {
        if e.path().is_file() {
            std::fs::copy(e.path(), to.join(e.file_name())).unwrap();
        }
    }
}

/// Replaces field `field` of data row `row` (1-based after the header) of
/// a CSV file, or keeps only its first `keep` fields.
fn edit_row(path: &Path, row: usize, field: usize, value: Option<&str>, keep: Option<usize>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut f: Vec<String> = lines[row].split(',').map(str::to_string).collect();
    if let Some(v) = value {
        f[field] = v.to_string();
    }
    if let Some(k) = keep {
        f.truncate(k);
    }
    lines[row] = f.join(",");
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

/// Item 12: a dispersal folder gets the reading checks of a run folder. NaN
/// or 1e308 in `landings.csv`, NaN in `paths.csv`, a torn `paths.csv`, a
/// missing `landings.csv`, and a run's `timeseries.csv` torn mid-row: `view`
/// and `plot` refuse each with exit 2, naming the file, and write nothing
/// (`view` wrote `null` into the page and `plot` drew a 1e308 axis before).
#[test]
fn corrupt_dispersal_and_torn_run_files_are_refused() {
    let root = tempfile::tempdir().unwrap();
    let good = root.path().join("D");
    let (code, _, err) = samara(&[
        "disperse",
        "--n",
        "6",
        "--set",
        "release.height=20",
        "--set",
        "wind.model=log",
        "--set",
        "wind.turbulence=ou",
        "--set",
        "wind.u_star=0.5",
        "--no-plots",
        "--quiet",
        "--out",
        s(&good),
    ]);
    assert_eq!(code, 0, "{err}");
    let run = root.path().join("R");
    common::short_run(&run);
    let col = col_of;
    type Damage = Box<dyn Fn(&Path)>;
    let l = |d: &Path| d.join("landings.csv");
    let p = |d: &Path| d.join("paths.csv");
    let cases: Vec<(&str, &str, Damage)> = vec![
        (
            "NaN landing",
            "landings.csv",
            Box::new(move |d| edit_row(&l(d), 2, col(&l(d), "x"), Some("NaN"), None)),
        ),
        (
            "1e308 landing",
            "landings.csv",
            Box::new(move |d| edit_row(&l(d), 3, col(&l(d), "y"), Some("1e308"), None)),
        ),
        (
            "NaN path",
            "paths.csv",
            Box::new(move |d| edit_row(&p(d), 4, col(&p(d), "z"), Some("NaN"), None)),
        ),
        (
            "torn path",
            "paths.csv",
            Box::new(move |d| edit_row(&p(d), 7, 0, None, Some(3))),
        ),
        (
            "no landings",
            "landings.csv",
            Box::new(move |d| std::fs::remove_file(l(d)).unwrap()),
        ),
    ];
    for (what, file, damage) in &cases {
        let d = root.path().join(what.replace(' ', "-"));
        copy_dir(&good, &d);
        damage(&d);
        for cmd in ["view", "plot"] {
            let (code, _, err) = samara(&[cmd, s(&d)]);
            assert_eq!(code, 2, "{what}: {cmd}: {err}");
            assert!(err.contains(file), "{what}: {cmd}: {err}");
            assert!(!d.join("flight.html").exists(), "{what}");
            assert!(!d.join("landings.png").exists(), "{what}");
        }
    }
    let torn = root.path().join("torn-run");
    copy_dir(&run, &torn);
    edit_row(&torn.join("timeseries.csv"), 10, 0, None, Some(15));
    for cmd in ["view", "plot"] {
        let (code, _, err) = samara(&[cmd, s(&torn)]);
        assert_eq!(code, 2, "{cmd}: {err}");
        assert!(
            err.contains("line 11 has 15 of the header's"),
            "{cmd}: {err}"
        );
        assert!(!torn.join("flight.html").exists());
    }
}

/// `samara seed --image IMG` with the README's scale and weighings, into
/// `out`.
fn seed_from_image(img: &Path, out: &Path) -> (i32, String, String) {
    let mut args = vec!["seed", "--image", s(img), "--mm-per-pixel", "0.0833333333"];
    args.extend(common::SYCAMORE_MASSES);
    args.extend(["--no-plots", "--out", s(out)]);
    samara(&args)
}

/// Item 4: the first half of a valid JPEG was traced (the decoder's grey
/// fill of the missing half as seed), and a 631-byte JPEG whose header
/// claims 10000 × 10000 decoded to 396 MB of grey. Both are refused before
/// decoding; the whole JPEG is traced.
#[test]
fn a_truncated_or_impossible_jpeg_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let png = image::open(common::example_seed("rendered-seed.png"))
        .unwrap()
        .to_luma8();
    let mut jpeg = Vec::new();
    image::codecs::jpeg::JpegEncoder::new_with_quality(&mut jpeg, 90)
        .encode_image(&png)
        .unwrap();
    let whole = root.path().join("whole.jpg");
    std::fs::write(&whole, &jpeg).unwrap();
    let (code, _, err) = seed_from_image(&whole, &root.path().join("w"));
    assert_eq!(code, 0, "the whole JPEG: {err}");
    let half = root.path().join("half.jpg");
    std::fs::write(&half, &jpeg[..jpeg.len() / 2]).unwrap();
    let out = root.path().join("h");
    let (code, _, err) = seed_from_image(&half, &out);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("half.jpg") && err.contains("ends early"),
        "{err}"
    );
    assert!(!out.exists());
    // A JPEG of one grey level claiming 10000 × 10000: the start of a small
    // valid file with its frame header's size rewritten.
    let grey = image::GrayImage::from_pixel(16, 16, image::Luma([200]));
    let mut small = Vec::new();
    image::codecs::jpeg::JpegEncoder::new(&mut small)
        .encode_image(&grey)
        .unwrap();
    let sof = small
        .windows(2)
        .position(|w| w == [0xFF, 0xC0])
        .expect("a baseline frame header");
    small[sof + 5..sof + 7].copy_from_slice(&10000u16.to_be_bytes());
    small[sof + 7..sof + 9].copy_from_slice(&10000u16.to_be_bytes());
    let bomb = root.path().join("bomb.jpg");
    std::fs::write(&bomb, &small).unwrap();
    let (code, _, err) = seed_from_image(&bomb, &out);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("10000 x 10000") && err.contains("damaged"),
        "{err}"
    );
    assert!(!out.exists());
}

/// Item 5: a crop that cuts the seed gave a 42.54 mm seed instead of 44.45,
/// the cut edge traced as outline. A region touching the border is refused.
#[test]
fn a_seed_cut_by_the_image_border_is_refused() {
    let root = tempfile::tempdir().unwrap();
    let png = image::open(common::example_seed("rendered-seed.png"))
        .unwrap()
        .to_luma8();
    let (w, h) = png.dimensions();
    // The seed's rows: the crop keeps all but the lowest sixth of them.
    let level = 128u8;
    let rows: Vec<u32> = (0..h)
        .filter(|&y| (0..w).any(|x| png.get_pixel(x, y).0[0] < level))
        .collect();
    let (top, bottom) = (rows[0], *rows.last().unwrap());
    let cut = bottom - (bottom - top) / 6;
    let crop = image::imageops::crop_imm(&png, 0, 0, w, cut).to_image();
    let path = root.path().join("cut.png");
    crop.save(&path).unwrap();
    let out = root.path().join("c");
    let (code, _, err) = seed_from_image(&path, &out);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("touches the image's edge"), "{err}");
    assert!(!out.exists());
}

/// Item 14: a `timeseries.csv` ending in an endless line (here 4 GB of a
/// sparse file, no disk used) is refused at the line limit; the count of
/// rows read it to its end first (44 s for 10 GB).
#[test]
fn an_endless_last_line_is_refused_at_the_limit() {
    let root = tempfile::tempdir().unwrap();
    let run = root.path().join("R");
    common::short_run(&run);
    let ts = run.join("timeseries.csv");
    let f = std::fs::OpenOptions::new().append(true).open(&ts).unwrap();
    let len = f.metadata().unwrap().len();
    f.set_len(len + (4u64 << 30)).unwrap();
    drop(f);
    let (code, _, err) = samara(&["view", s(&run)]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("timeseries.csv") && err.contains("longer than"),
        "{err}"
    );
    assert!(!run.join("flight.html").exists());
}

/// Item 16: a draw the case cannot take is named with its key, its flight
/// and its value (`lognormal(1000,1)` printed serde's `invalid type: string
/// ""`); a drawn release height raises `t_end` for the highest draw and the
/// header says the heights are drawn ("from 50 c", and "none of the 4
/// flights landed", before).
#[test]
fn drawn_values_are_named_and_drawn_heights_have_room_to_land() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("d");
    let (code, _, err) = samara(&[
        "disperse",
        "--n",
        "4",
        "--set",
        "release.height=20",
        "--vary",
        "geometry.rod.dx=lognormal(1000,1)",
        "--no-plots",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("--vary geometry.rod.dx=lognormal(")
            && err.contains("flight 0 drew geometry.rod.dx = inf"),
        "{err}"
    );
    assert!(!out.exists());
    let (code, stdout, err) = samara(&[
        "disperse",
        "--n",
        "4",
        "--set",
        "release.height=50",
        "--vary",
        "release.height=uniform(20,200)",
        "--no-plots",
        "--out",
        s(&out),
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        stdout.contains("from heights drawn from uniform(20.0,200.0) (4 landed"),
        "{stdout}"
    );
    assert!(stdout.contains("to 3 H = 600.0"), "{stdout}");
}

/// Item 17: physical keys are bounded (a chord of 1e-300 m flew and printed
/// a spin of hundreds of digits), a stability margin too (a 301-digit
/// margin was printed), and a derived angle prints the digits it merits
/// ("folded by 29.999999999999996 deg").
#[test]
fn numbers_without_bounds_are_refused_and_angles_print_plainly() {
    let root = tempfile::tempdir().unwrap();
    let out = root.path().join("o");
    for (args, want) in [
        (
            vec!["run", "--set", "units.chord_m=1e-300"],
            "units.chord_m = 1e-300: must lie in 0.00001..=100 m",
        ),
        (
            vec!["run", "--set", "units.fluid_density=1e9"],
            "units.fluid_density",
        ),
        (vec!["steady", "--set", "units.g=0"], "units.g = 0"),
        // Item 18: the key the user set is named, not `initial.state`.
        (
            vec!["run", "--set", "initial.omega0=1e6"],
            "initial.omega0 = the spin is beyond any flight",
        ),
        (
            vec![
                "optimize",
                "--bounds",
                "geometry.rod.dx=0:0.3",
                "--stability-margin",
                "1e300",
            ],
            "--stability-margin 1e300: must lie in 0..=1000",
        ),
    ] {
        let mut a = args.clone();
        a.extend(["--out", s(&out)]);
        if args[0] == "steady" {
            a.truncate(a.len() - 2);
        }
        let (code, _, err) = samara(&a);
        assert_eq!(code, 2, "{a:?}: {err}");
        assert!(err.contains(want), "{want}: {err}");
        assert!(!out.exists());
    }
    let (code, text, err) = samara(&[
        "inertia",
        "--preset",
        "thesis-geometry",
        "--set",
        "rotor.wings=2",
        "--set",
        "rotor.fold_deg=30",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("folded by 30.0 deg"), "{text}");
}

/// Item 18: an image of noise was traced and then blamed on the nut; its
/// largest region is refused as no seed's silhouette (4πA/P² far below any
/// seed's).
#[test]
fn an_image_of_noise_is_not_taken_for_a_seed() {
    let root = tempfile::tempdir().unwrap();
    let mut state: u64 = 0x9E37_79B9_7F4A_7C15;
    let img = image::GrayImage::from_fn(300, 300, |_, _| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        image::Luma([(state >> 56) as u8])
    });
    let path = root.path().join("noise.png");
    img.save(&path).unwrap();
    let out = root.path().join("n");
    let (code, _, err) = seed_from_image(&path, &out);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("not a seed's silhouette"), "{err}");
    assert!(!out.exists());
    // The rendered photograph of a seed is still traced.
    let (code, _, err) = seed_from_image(
        &common::example_seed("rendered-seed.png"),
        &root.path().join("r"),
    );
    assert_eq!(code, 0, "{err}");
}
