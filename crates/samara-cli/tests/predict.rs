//! `samara predict`: the rows of a measurement file flown from their
//! geometry, and bad rows refused by row and column with nothing written.

mod common;
use common::samara;

const HEADER: &str = "base_angle_deg,radius_of_curvature_mm,loading_key_g";

#[test]
fn predict_writes_every_row_with_its_columns_kept() {
    let root = tempfile::tempdir().unwrap();
    let rows = root.path().join("rows.csv");
    // Any base angle, any radius (10000 the straight wing), any label; an
    // extra column is kept.
    std::fs::write(
        &rows,
        format!("{HEADER},note\n0,26,2.16,standard\n35,40,1.5,other\n0,26,2.16,again\n"),
    )
    .unwrap();
    let out = root.path().join("p");
    let (code, text, err) = samara(&[
        "predict",
        "--dataset",
        "rabault2019",
        "--rows",
        rows.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(text.contains("3 rows of rabault2019"), "{text}");
    let csv = std::fs::read_to_string(out.join("predictions.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(
        lines[0],
        format!("{HEADER},note,descent_m_s,rotation_hz,outcome,stable,reynolds")
    );
    assert_eq!(lines.len(), 4);
    // The same case twice is the same prediction.
    let tail = |l: &str| l.split(',').skip(4).collect::<Vec<_>>().join(",");
    assert_eq!(tail(lines[1]), tail(lines[3]));
    for l in &lines[1..] {
        let cells: Vec<&str> = l.split(',').collect();
        let w: f64 = cells[4].parse().unwrap();
        let f: f64 = cells[5].parse().unwrap();
        // Descent of centimetres per second and about a turn a second:
        // the order of the measured flights (0.07–0.21 m/s, 0.9–2.3 Hz).
        assert!(w > 0.01 && w < 1.0 && f > 0.1 && f < 10.0, "{l}");
        assert_eq!(cells[6], "autorotating", "{l}");
    }
}

#[test]
fn bad_rows_are_refused_by_row_and_column_and_nothing_is_written() {
    let root = tempfile::tempdir().unwrap();
    let cases: [(&str, &str); 5] = [
        ("0,0,2.16", "radius_of_curvature_mm"),
        ("0,NaN,2.16", "radius_of_curvature_mm"),
        ("0,26,-1", "loading_key_g"),
        ("0,26,abc", "loading_key_g"),
        ("120,26,2.16", "base_angle_deg"),
    ];
    for (row, column) in cases {
        let rows = root.path().join("rows.csv");
        std::fs::write(&rows, format!("{HEADER}\n0,26,2.16\n{row}\n")).unwrap();
        let out = root.path().join("bad");
        let (code, _, err) = samara(&[
            "predict",
            "--dataset",
            "rabault2019",
            "--rows",
            rows.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 2, "{row}: {err}");
        assert!(
            err.contains("line 3") && err.contains(column),
            "{row}: {err}"
        );
        assert!(!out.exists(), "{row}: nothing written");
    }
    let rows = root.path().join("missing.csv");
    std::fs::write(&rows, "base_angle_deg,loading_key_g\n0,2.16\n").unwrap();
    let out = root.path().join("bad");
    let (code, _, err) = samara(&[
        "predict",
        "--dataset",
        "rabault2019",
        "--rows",
        rows.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("radius_of_curvature_mm"), "{err}");
    let (code, _, err) = samara(&[
        "predict",
        "--dataset",
        "nosuch",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("nosuch") && err.contains("rabault2019"),
        "{err}"
    );
    assert!(!out.exists());
}
