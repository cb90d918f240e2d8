//! `samara predict`: the rows of a data set's measurement file flown from
//! their geometry (`predictions.csv`), and the calibration of the data
//! set's free parameters on its shipped flights (`--calibrate`).

use crate::commands::{typed, CommandSpec, COMMANDS};
use linkme::distributed_slice;

use samara::error::Error;
use samara::folder::{FolderKind, Staged};
use samara::studies::dataset::compare::{self, case_errors, errors_of, CaseError};
use samara::studies::dataset::{self, Calibration, MeasuredCase, Prediction};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Options of `samara predict`.
#[derive(clap::Args)]
pub struct PredictArgs {
    /// The data set whose seeds the rows describe (`rabault2019`).
    #[arg(long)]
    pub dataset: String,
    /// A CSV of rows with the data set's columns (for rabault2019:
    /// base_angle_deg,radius_of_curvature_mm,loading_key_g; other columns
    /// are kept). Default: the data set's own measured flights.
    #[arg(long, value_name = "ROWS.csv")]
    pub rows: Option<PathBuf>,
    /// Fit the data set's calibrated parameters on its shipped flights
    /// (each case's mean), and their leave-one-out errors over the values
    /// of the data set's second column (for rabault2019 the radius), then
    /// predict with the fit. Minutes of work.
    #[arg(long)]
    pub calibrate: bool,
    /// Output folder. Default: out/predict-<dataset>.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Worker threads (default: all cores).
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,
    #[command(flatten)]
    pub print: crate::output_args::Printing,
}

/// Runs `samara predict`.
pub fn predict(args: &PredictArgs) -> anyhow::Result<()> {
    let ds = dataset::find(&args.dataset)?;
    let (file, text) = match &args.rows {
        Some(p) => {
            if !p.is_file() {
                return Err(
                    Error::Request(format!("--rows {}: not a readable file", p.display())).into(),
                );
            }
            let text = samara::config::read_input_file(p, 64 << 20)
                .map_err(|e| Error::Request(format!("--rows {}: {e}", p.display())))?;
            (p.display().to_string(), text)
        }
        None => (format!("{} flights", ds.name), ds.flights_csv.to_string()),
    };
    let (header, rows) = dataset::read_rows(ds, &text, &file)?;
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("out").join(format!("predict-{}", ds.name)));
    let staged = Staged::folder(&dir, FolderKind::Predict)?;
    let clock = std::time::Instant::now();
    let mut cal = (ds.calibration)();
    let mut report = serde_json::json!({
        "dataset": ds.name,
        "title": ds.title,
        "rows": rows.len(),
        "command": std::env::args().collect::<Vec<_>>().join(" "),
    });
    let measured = dataset::measured_cases(ds)?;
    if args.calibrate {
        let say = |s: String| {
            if !args.print.quiet {
                eprintln!("{s}");
            }
        };
        say(format!(
            "samara predict: calibrating {} on {} cases",
            cal.params
                .iter()
                .map(|p| p.0.as_str())
                .collect::<Vec<_>>()
                .join(", "),
            measured.len()
        ));
        let fit = dataset::calibrate(ds, &measured, &cal, &|i, c| {
            say(format!("  iteration {i}: chi2 {c:.3}"))
        })?;
        cal = fit.calibration.clone();
        report["calibration"] = serde_json::to_value(&fit)?;
        // Leave one value of the second column out: fit on the rest,
        // predict it.
        let mut held: Vec<f64> = measured.iter().map(|c| c.values[1]).collect();
        held.sort_by(f64::total_cmp);
        held.dedup();
        let mut loo = Vec::new();
        for &h in &held {
            let (train, test): (Vec<MeasuredCase>, Vec<MeasuredCase>) =
                measured.iter().cloned().partition(|c| c.values[1] != h);
            say(format!("  leave out {} = {h}", ds.columns[1]));
            let f = dataset::calibrate(ds, &train, &cal, &|_, _| {})?;
            let errs = case_errors(ds, &test, &f.calibration)?;
            loo.push(serde_json::json!({
                "held_out": h,
                "calibration": f.calibration,
                "cases": errs,
            }));
        }
        report["leave_one_out"] = serde_json::json!({ "column": ds.columns[1], "folds": loo });
    }
    // The rows and the data set's own cases in one parallel pass, each
    // distinct case solved once.
    let mut all = rows.clone();
    all.extend(measured.iter().map(|c| dataset::RowCase {
        values: c.values.clone(),
        record: Vec::new(),
    }));
    let mut preds = dataset::predict_rows(ds, &all, &cal)?;
    let own = preds.split_off(rows.len());
    write_predictions(staged.dir(), &header, &rows, &preds)?;
    let cases = errors_of(&measured, own);
    report["calibration_used"] = serde_json::to_value(&cal)?;
    report["in_sample"] = serde_json::to_value(&cases)?;
    report["wall_s"] = serde_json::json!(clock.elapsed().as_secs_f64());
    samara::folder::write_file(
        &staged.dir().join("predict.json"),
        serde_json::to_string_pretty(&report)? + "\n",
    )?;
    staged.commit()?;
    if args.print.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    print!("{}", summary(ds, &rows, &preds, &cases, &cal, &dir));
    Ok(())
}

/// `predictions.csv`: every row as read (measured columns of the same
/// names renamed `measured_*`), then the prediction.
fn write_predictions(
    dir: &std::path::Path,
    header: &[String],
    rows: &[dataset::RowCase],
    preds: &[Prediction],
) -> anyhow::Result<()> {
    let path = dir.join("predictions.csv");
    let mut f = samara::folder::AtomicFile::create(&path)?;
    {
        let mut w = csv::Writer::from_writer(&mut f);
        let added = [
            "descent_m_s",
            "rotation_hz",
            "outcome",
            "stable",
            "reynolds",
        ];
        let mut h: Vec<String> = header
            .iter()
            .map(|c| {
                if added.contains(&c.as_str()) {
                    format!("measured_{c}")
                } else {
                    c.clone()
                }
            })
            .collect();
        h.extend(added.iter().map(|s| s.to_string()));
        w.write_record(&h).map_err(|e| Error::io(&path, e.into()))?;
        let num = |v: f64| {
            if v.is_finite() {
                samara::table::fmt_f64(v)
            } else {
                String::new()
            }
        };
        for (r, p) in rows.iter().zip(preds) {
            let mut rec = r.record.clone();
            rec.push(num(p.descent_m_s));
            rec.push(num(p.rotation_hz));
            rec.push(p.outcome.to_string());
            rec.push(p.stable.to_string());
            rec.push(num(p.reynolds));
            w.write_record(&rec)
                .map_err(|e| Error::io(&path, e.into()))?;
        }
        w.flush().map_err(|e| Error::io(&path, e))?;
    }
    f.commit()?;
    Ok(())
}

fn summary(
    ds: &dataset::DataSet,
    rows: &[dataset::RowCase],
    preds: &[Prediction],
    cases: &[CaseError],
    cal: &Calibration,
    dir: &std::path::Path,
) -> String {
    let mut s = String::new();
    let solved = preds.iter().filter(|p| p.outcome == "autorotating").count();
    let _ = writeln!(
        s,
        "samara predict: {} rows of {} ({solved} with an upright steady autorotation)",
        rows.len(),
        ds.name
    );
    let _ = writeln!(
        s,
        "  calibration: {}",
        cal.params
            .iter()
            .map(|p| format!("{} = {:.4} ± {:.4}", p.0, p.1, p.2))
            .collect::<Vec<_>>()
            .join(", ")
    );
    s += &crate::cases::table(ds.columns, cases);
    s += &crate::cases::optima_line(ds.columns[ds.along], &compare::optima(cases, ds.along));
    let _ = writeln!(
        s,
        "output: {} (predictions.csv, predict.json)",
        dir.display()
    );
    s
}

#[distributed_slice(COMMANDS)]
static PREDICT: CommandSpec = CommandSpec {
    name: "predict",
    place: 140,
    about: "Predict the rows of a measurement file of a data set from their geometry (`--dataset rabault2019`), or calibrate the data set's free parameters (no --preset/--config/--set: each row's seed is built by the data set)",
    args: <PredictArgs as clap::Args>::augment_args,
    run: |m| {
        let a: PredictArgs = typed(m)?;
        crate::sweep::in_pool(a.jobs, || predict(&a))
    },
};
