//! Periodic orbits and frontiers: one shooting solve of the seed's wobble
//! from a nearby guess, and a small two-parameter frontier.

use criterion::{criterion_group, criterion_main, Criterion};
use samara::config::Config;
use samara::stability::orbit::{self, SeedOrbit, Shooting};
use samara::Seed;
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let cfg = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["geometry.rod.mass_fraction=0.28", "integrator.t_end=150"])
        .unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    let end = samara::flight::sim::simulate(&seed, &cfg, &mut samara::flight::sim::NoObserver)
        .unwrap()
        .final_state;
    let sys = SeedOrbit::single(&seed);
    let o = orbit::seed_orbit_from_simulation(&sys, 0.0, &end).unwrap();
    let mut guess = o.c0.clone();
    guess[3] *= 1.001;
    let mut group = c.benchmark_group("orbit");
    group.sample_size(10);
    group.bench_function("shoot_seed_wobble_from_nearby_guess", |b| {
        b.iter(|| {
            orbit::shoot(
                &sys,
                black_box(&guess),
                o.period * 1.001,
                0.0,
                &Shooting::default(),
            )
            .unwrap()
        })
    });
    group.bench_function("frontier_rod_position_6_lines", |b| {
        let base = Config::preset("thesis-geometry").unwrap();
        b.iter(|| {
            samara::stability::frontier::trace(
                &base,
                "geometry.rod.dx",
                (0.0, 0.3),
                "geometry.rod.dy",
                (0.0, 0.425),
                6,
                &|_, _| {},
            )
            .unwrap()
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
