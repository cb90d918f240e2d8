//! Blade-element load evaluation at N = 100 strips, per polar, at a state
//! near the thesis's steady autorotation.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use samara::config::{Config, PolarKind};
use samara::Seed;
use std::hint::black_box;

fn bench_loads(c: &mut Criterion) {
    let u = Vector3::new(0.35, -0.785, -2.64);
    let w = Vector3::new(0.05, 1.03, 3.39);
    let mut group = c.benchmark_group("aero_loads_n100");
    for (name, polar) in [
        ("sinusoidal", PolarKind::Sinusoidal),
        ("dickinson1999", PolarKind::Dickinson1999),
    ] {
        let mut cfg = Config::default();
        cfg.aero.polar = polar;
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
        });
    }
    // A 1°-spaced full-circle table (uniform spacing: direct indexing).
    let dir = std::env::temp_dir().join("samara-bench-polar.csv");
    let mut text = String::new();
    for k in -180..=180 {
        let a = (k as f64).to_radians();
        text += &format!(
            "{k},{},{}\n",
            1.8 * (2.0 * a).sin(),
            1.9 - 1.5 * (2.0 * a).cos()
        );
    }
    std::fs::write(&dir, text).unwrap();
    let mut cfg = Config::default();
    cfg.aero.polar = PolarKind::Table;
    cfg.aero.table = Some(dir);
    let seed = Seed::from_config(&cfg).unwrap();
    group.bench_function("table_1deg", |b| {
        b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
    });
    group.finish();
}

criterion_group!(benches, bench_loads);
criterion_main!(benches);
