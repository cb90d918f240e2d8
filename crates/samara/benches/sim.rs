//! The simulator's hot paths: one right-hand-side evaluation of the 6-DOF
//! equations, one flight-analysis sample, and the whole default run
//! (thesis case, 6000 AB4 steps at N = 100, dickinson1999).

use criterion::{criterion_group, criterion_main, Criterion};
use samara::config::Config;
use samara::flight::analysis::Analyzer;
use samara::flight::dynamics::{Dynamics, State};
use samara::flight::integrate::OdeSystem;
use samara::flight::sim::{simulate, NoObserver};
use samara::Seed;
use std::hint::black_box;

fn near_steady_state() -> State {
    let cfg = Config::default()
        .with_overrides(&["integrator.t_end=40"])
        .unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    simulate(&seed, &cfg, &mut NoObserver).unwrap().final_state
}

fn bench(c: &mut Criterion) {
    let cfg = Config::default();
    let seed = Seed::from_config(&cfg).unwrap();
    let sys = Dynamics::new(&seed);
    let y = near_steady_state().to_vec();
    c.bench_function("rhs_eval_dickinson_n100", |b| {
        b.iter(|| sys.eval(0.0, black_box(&y)))
    });
    let mut sin_cfg = Config::default();
    sin_cfg.aero.polar = samara::config::PolarKind::Sinusoidal;
    let sin_seed = Seed::from_config(&sin_cfg).unwrap();
    let sin_sys = Dynamics::new(&sin_seed);
    c.bench_function("rhs_eval_sinusoidal_n100", |b| {
        b.iter(|| sin_sys.eval(0.0, black_box(&y)))
    });
    // The same right-hand side with the fluid's added mass (MODEL §15.5):
    // the cost of the one 6 × 6 solve beside the plain one.
    let mut am_cfg = Config::default();
    am_cfg.fluid.added_mass = samara::config::AddedMassRule::On;
    let am_seed = Seed::from_config(&am_cfg).unwrap();
    let am_sys = Dynamics::new(&am_seed);
    c.bench_function("rhs_eval_dickinson_n100_added_mass", |b| {
        b.iter(|| am_sys.eval(0.0, black_box(&y)))
    });

    let state = State::from_vec(&y);
    let (_, loads) = sys.eval(0.0, &y);
    let loads = loads.loads;
    let mut an = Analyzer::new(&seed, &cfg.analysis);
    let mut t = 0.0;
    c.bench_function("analysis_sample", |b| {
        b.iter(|| {
            t += 0.01;
            an.push(black_box(t), black_box(&state), black_box(&loads))
        })
    });

    let mut group = c.benchmark_group("default_run");
    group.sample_size(30);
    group.bench_function("thesis_ab4_6000_steps", |b| {
        b.iter(|| simulate(black_box(&seed), &cfg, &mut NoObserver).unwrap())
    });
    // What `samara.run` in Python wraps: the seed, the flight with its
    // time series collected in memory, and the summary.
    group.bench_function("thesis_in_memory_as_python_run", |b| {
        b.iter(|| {
            let seed = Seed::from_config(black_box(&cfg)).unwrap();
            let mut ts = samara::flight::output::TimeseriesColumns::new(&cfg).unwrap();
            let r = simulate(&seed, &cfg, &mut ts).unwrap();
            let report = samara::flight::output::RunReport::new(&cfg, &seed, &r).unwrap();
            (ts, serde_json::to_value(&report).unwrap())
        })
    });
    group.bench_function("thesis_full_physics_ab4_6000_steps", |b| {
        let plus = Config::preset("samara-plus").unwrap();
        let cfg = Config {
            aero: plus.aero,
            ..Config::default()
        };
        let seed = Seed::from_config(&cfg).unwrap();
        b.iter(|| simulate(black_box(&seed), &cfg, &mut NoObserver).unwrap())
    });
    group.bench_function("samara_plus_until_tumbling", |b| {
        let cfg = Config::preset("samara-plus").unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        b.iter(|| simulate(black_box(&seed), &cfg, &mut NoObserver).unwrap())
    });
    // One dispersal flight: the thesis seed from H = 500 c (15 m at a 3 cm
    // chord) to the ground at dt = 0.01, in still air and in a turbulent
    // log wind (gusts sampled per flight).
    for (name, sets) in [
        (
            "landing_from_500c_still_air",
            vec!["release.height=500", "integrator.t_end=1500"],
        ),
        (
            "landing_from_500c_turbulent_log_wind",
            vec![
                "release.height=500",
                "integrator.t_end=1500",
                "wind.model=\"log\"",
                "wind.u_star=0.55",
                "wind.turbulence=\"ou\"",
            ],
        ),
        (
            // Released at the top of a 500 c canopy, Thomson's model (MODEL §12.6).
            "landing_from_500c_canopy_lsm",
            vec![
                "release.height=500",
                "integrator.t_end=1500",
                "wind.model=\"canopy\"",
                "wind.canopy_height=500",
                "wind.u_star=0.55",
                "wind.turbulence=\"lsm\"",
            ],
        ),
    ] {
        let cfg = Config::default().with_overrides(&sets).unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| simulate(black_box(&seed), &cfg, &mut NoObserver).unwrap())
        });
        // The same flight as `samara disperse --accuracy fast` flies it.
        let (fast, _) = samara::studies::disperse::Accuracy::Fast
            .apply(&cfg)
            .unwrap();
        let seed = Seed::from_config(&fast).unwrap();
        group.bench_function(format!("{name}_fast"), |b| {
            b.iter(|| simulate(black_box(&seed), &fast, &mut NoObserver).unwrap())
        });
        // And as an ensemble keeps it: its outcome and landing alone.
        let stride = samara::flight::sim::analysis_stride(
            samara::flight::sim::ENSEMBLE_ANALYSIS_SPACING,
            fast.integrator.dt,
        );
        group.bench_function(format!("{name}_ensemble"), |b| {
            b.iter(|| {
                samara::flight::sim::simulate_landing(black_box(&seed), &fast, 0, stride).unwrap()
            })
        });
    }
    group.bench_function("thesis_geometry_until_tumbling", |b| {
        let cfg = Config::preset("thesis-geometry").unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        b.iter(|| simulate(black_box(&seed), &cfg, &mut NoObserver).unwrap())
    });
    group.finish();

    // A whole parallel study: 41 rod masses on the exact-inertia seed.
    let mut group = c.benchmark_group("study");
    group.sample_size(10);
    let base = samara::config::resolve_with(
        Some("thesis-geometry"),
        &samara::studies::builtin::Study::RodMass.defaults(),
        None,
        &[],
    )
    .unwrap();
    let dir = std::env::temp_dir().join("samara-bench-rod-mass");
    group.bench_function("rod_mass_41_points", |b| {
        b.iter(|| {
            let opts = samara::studies::engine::SweepOptions {
                jobs: None,
                fresh: true,
                ..Default::default()
            };
            samara::studies::builtin::run(
                samara::studies::builtin::Study::RodMass,
                &base,
                &dir,
                &opts,
                "bench",
                &|_, _| {},
            )
            .unwrap()
        })
    });
    group.finish();
}

/// One gust-grid value of a flight's air: the Ornstein–Uhlenbeck stream
/// beside Thomson's model in a canopy (local statistics, drift, crossing
/// trajectories; MODEL §12.6), 1000 values from heights 0 to 1000 c.
fn gusts(c: &mut Criterion) {
    use samara::model::wind::{OuStream, Wind};
    let mut group = c.benchmark_group("gusts");
    for (name, sets) in [
        (
            "ou_1000",
            vec![
                "release.height=1000",
                "wind.model=\"log\"",
                "wind.u_star=0.55",
                "wind.turbulence=\"ou\"",
            ],
        ),
        (
            "lsm_canopy_1000",
            vec![
                "release.height=1000",
                "wind.model=\"canopy\"",
                "wind.canopy_height=500",
                "wind.u_star=0.55",
                "wind.turbulence=\"lsm\"",
            ],
        ),
    ] {
        let cfg = Config::default().with_overrides(&sets).unwrap();
        let w = Wind::of(&cfg);
        let t = w.turbulence.unwrap();
        group.bench_function(name, |b| {
            b.iter(|| {
                let mut s = OuStream::new(&t, &w.dir, 3, 0.2);
                let mut acc = 0.0;
                for k in 0..1000 {
                    acc += s.next_gust(black_box(k as f64), 2.8).z;
                }
                acc
            })
        });
    }
    group.finish();
}

/// The mean log wind at 1000 heights a step's fall apart (MODEL §12.2):
/// its own logarithm at each, and the series about the step's start
/// (`Wind::speed_near`), as a flight's right-hand sides take it.
fn log_wind(c: &mut Criterion) {
    use samara::model::wind::Wind;
    let cfg = Config::default()
        .with_overrides(&[
            "release.height=500",
            "wind.model=\"log\"",
            "wind.u_star=0.55",
        ])
        .unwrap();
    let w = Wind::of(&cfg);
    let heights: Vec<f64> = (0..1000).map(|k| 500.0 - 0.45 * k as f64).collect();
    let mut group = c.benchmark_group("log_wind");
    group.bench_function("speed_at_1000", |b| {
        b.iter(|| {
            heights
                .iter()
                .map(|z| w.speed_at(black_box(*z)))
                .sum::<f64>()
        })
    });
    group.bench_function("speed_near_1000", |b| {
        b.iter(|| {
            heights
                .chunks(4)
                .map(|step| {
                    let a = w.anchor(step[0]);
                    step.iter()
                        .map(|z| w.speed_near(black_box(*z), a.as_ref()))
                        .sum::<f64>()
                })
                .sum::<f64>()
        })
    });
    group.finish();
}

criterion_group!(benches, bench, gusts, log_wind);
criterion_main!(benches);
