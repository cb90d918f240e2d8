//! The whole path of `samara run` on the default case, as the command
//! takes it: validate, build the seed, simulate while streaming
//! `timeseries.csv` into a staged folder, write `span.csv` and
//! `summary.json`, optionally draw the five figures and `report.html`, and
//! swap the folder into place.

use criterion::{criterion_group, criterion_main, Criterion};
use samara::config::Config;
use samara::flight::output::RunWriter;
use samara::flight::sim::simulate;
use samara::Seed;

fn run_into(dir: &std::path::Path, cfg: &Config, plots: bool) {
    let seed = Seed::from_config(cfg).unwrap();
    let mut w = RunWriter::create(dir, cfg).unwrap();
    let r = simulate(&seed, cfg, &mut w).unwrap();
    w.finish_with(cfg, &seed, &r, |staged, _| {
        if plots {
            samara::present::report::plot_and_report(staged)?;
        }
        Ok(())
    })
    .unwrap();
}

fn bench(c: &mut Criterion) {
    let root = tempfile::tempdir().unwrap();
    let dir = root.path().join("run");
    let cfg = Config::default();
    let mut group = c.benchmark_group("run_command");
    group.sample_size(20);
    group.bench_function("default_with_output", |b| {
        b.iter(|| run_into(&dir, &cfg, false))
    });
    group.bench_function("default_with_figures", |b| {
        b.iter(|| run_into(&dir, &cfg, true))
    });
    // What the viewer adds to `samara run`: flight.html from the folder.
    run_into(&dir, &cfg, false);
    group.bench_function("viewer_of_default_run", |b| {
        b.iter(|| samara::present::viewer::write_viewer(&dir).unwrap())
    });
    group.finish();
    // Reading a series back from disk, as `view` and `plot` do in a new
    // process: 8 columns kept of the 40, every cell of every row checked.
    let ts = dir.join("timeseries.csv");
    samara::table::Columns::forget(&ts);
    let names = ["t", "x", "y", "z", "qw", "qx", "qy", "qz"];
    c.bench_function("series_read/default_run_8_of_40_columns", |b| {
        b.iter(|| samara::table::Columns::read_selected(&ts, &names, 20_000).unwrap())
    });
}

/// The numbers of `timeseries.csv`, shortest round trip: 240 000 of them
/// (6001 rows of 40) in a run of the default case.
fn number_format(c: &mut Criterion) {
    // Values of the sizes a series holds: angles, velocities, positions
    // to 17 digits, a few small ones.
    let xs: Vec<f64> = (0..240_000i32)
        .map(|i| {
            let t = i as f64 * 0.01;
            (t.sin() * 17.3 + 1e-3 * t.cos()) * 10f64.powi(i % 7 - 3)
        })
        .collect();
    let mut out = String::with_capacity(5 << 20);
    c.bench_function("number_format/shortest_240000", |b| {
        b.iter(|| {
            out.clear();
            let mut buf = zmij::Buffer::new();
            for &x in &xs {
                samara::table::push_shortest(&mut out, &mut buf, x);
                out.push(',');
            }
            out.len()
        })
    });
}

criterion_group!(benches, bench, number_format);
criterion_main!(benches);
