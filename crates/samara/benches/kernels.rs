//! The dispersal tail's statistics on 10⁵ synthetic landing distances
//! (issue 43): the three maximum-likelihood kernel fits (WALD, lognormal,
//! 2Dt) and the binned kernel, as `samara disperse` computes them after
//! its flights. The distances are a fixed lognormal sample (mean about
//! 1250, spread about a tenth, as the million-flight scenario's), drawn
//! by a fixed-seed generator so that every run fits the same data.

use criterion::{criterion_group, criterion_main, Criterion};
use samara::studies::kernels;

/// 10⁵ distances, lognormal with median 1250 and σ 0.1, by Box–Muller
/// on a 64-bit xorshift (fixed seed).
fn landings() -> Vec<f64> {
    let mut x = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        ((x >> 11) as f64 + 0.5) / (1u64 << 53) as f64
    };
    (0..100_000)
        .map(|_| {
            let (u, v) = (uniform(), uniform());
            let z = (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * v).cos();
            1250.0 * (0.1 * z).exp()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let r = landings();
    let mut group = c.benchmark_group("kernels");
    group.sample_size(10);
    group.bench_function("fit_kernels_1e5", |b| {
        b.iter(|| kernels::fit_kernels(&r).unwrap())
    });
    group.bench_function("kernel_bins_1e5", |b| {
        b.iter(|| kernels::kernel_bins(&r, r.len(), 40))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
