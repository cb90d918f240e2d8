//! `samara optimize` and `samara fit` as their goals state them: a 3-key
//! optimisation of the exact-inertia seed (goal: at most 5 s) and a
//! 4-parameter fit (goal: at most 2 s).

use criterion::{criterion_group, criterion_main, Criterion};
use samara::config::Config;
use samara::studies::design::{self, Bound, Design, Objective, Quantity, Search, Target};

fn bench(c: &mut Criterion) {
    let mut group = c.benchmark_group("design");
    group.sample_size(10);
    let base = Config::preset("thesis-geometry").unwrap();
    group.bench_function("optimize_3_keys_thesis_geometry", |b| {
        b.iter(|| {
            let d = Design::new(
                base.clone(),
                vec![
                    Bound::parse("geometry.rod.dx=0:0.3").unwrap(),
                    Bound::parse("geometry.rod.dy=0:0.4").unwrap(),
                    Bound::parse("geometry.rod.mass_fraction=0:0.5").unwrap(),
                ],
                Objective::parse("w_d").unwrap(),
                vec![],
                1e-3,
            )
            .unwrap();
            design::optimize(&d, &Search::default(), "bench").unwrap()
        })
    });
    let cfg = Config::default()
        .with_overrides(&["aero.polar=sinusoidal"])
        .unwrap();
    let keys: Vec<String> = [
        "aero.sinusoidal.a",
        "aero.sinusoidal.b",
        "aero.sinusoidal.c",
        "aero.cm",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    // Values samara gives at a = 1.7, b = 1.8, c = 1.45, C_m = -0.015.
    let targets = [
        (Quantity::WD, 2.988109194413624, 0.01),
        (Quantity::Omega, 3.341916330448949, 0.01),
        (Quantity::BetaDeg, 19.032257028560306, 0.1),
        (Quantity::ThetaDeg, -19.64049543145419, 0.1),
    ]
    .map(|(quantity, value, sigma)| Target {
        quantity,
        value,
        sigma,
    });
    group.bench_function("fit_4_parameters_sinusoidal", |b| {
        b.iter(|| design::fit(&cfg, &keys, &targets).unwrap())
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
