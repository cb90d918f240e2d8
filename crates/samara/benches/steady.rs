//! The steady solvers: one equilibrium solve from a nearby guess, the
//! stability eigenvalues, and a 200-point continuation of the inertia
//! homotopy.

use criterion::{criterion_group, criterion_main, Criterion};
use samara::config::Config;
use samara::stability::continuation::{self, Options, SeedProblem};
use samara::stability::steady;
use samara::Seed;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cfg = Config::default();
    let seed = Seed::from_config(&cfg).unwrap();
    let eq = steady::solve_case(&seed, &cfg, 30.0).unwrap();
    let nearby = eq.x * 1.001;
    c.bench_function("equilibrium_solve_from_nearby_guess", |b| {
        b.iter(|| steady::solve(&seed, black_box(&nearby), &steady::Newton::default()).unwrap())
    });
    c.bench_function("stability_eigenvalues", |b| {
        b.iter(|| steady::stability(&seed, black_box(&eq)))
    });
    let mut group = c.benchmark_group("continuation");
    group.sample_size(10);
    group.bench_function("homotopy_200_points", |b| {
        b.iter(|| {
            let prob = SeedProblem::new(continuation::inertia_homotopy(&cfg).unwrap());
            let mut opts = Options::new(0.0, 1.0);
            opts.max_points = 200;
            opts.h_max = 0.004;
            continuation::continue_equilibrium(&prob, &eq, &opts).unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
