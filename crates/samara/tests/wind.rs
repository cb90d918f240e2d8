//! Wind, release height and landing (MODEL §12) against exact results.
//!
//! Sources: Galilean invariance (in a uniform wind, a seed let go moving
//! with the air flies the still-air flight carried along at the wind
//! speed, MODEL §12.4); free fall in vacuum with buoyancy,
//! `z = ½ (1 − V_s/(ρ m_s)) t²`; the neutral log profile, whose speed
//! rises with height and with `u*`.

use samara::config::Config;
use samara::flight::sim::{simulate, NoObserver};
use samara::Seed;

fn land(cfg: &Config) -> samara::flight::sim::Landing {
    let seed = Seed::from_config(cfg).unwrap();
    let r = simulate(&seed, cfg, &mut NoObserver).unwrap();
    r.landing.expect("the seed lands")
}

fn with(base: &Config, sets: &[&str]) -> Config {
    base.with_overrides(sets).unwrap()
}

#[test]
fn a_uniform_wind_carries_the_still_air_flight_along() {
    let thesis = Config::default();
    // An oscillating seed: thesis-geometry at f = 0.28 wobbles (README).
    let wobbly = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["geometry.rod.mass_fraction=0.28"])
        .unwrap();
    for base in [thesis, wobbly] {
        let still = with(&base, &["release.height=120", "integrator.t_end=200"]);
        let windy = with(
            &still,
            &[
                "wind.model=\"uniform\"",
                "wind.speed=1.3",
                "wind.direction_deg=30",
            ],
        );
        let (a, b) = (land(&still), land(&windy));
        assert!(
            (a.time / b.time - 1.0).abs() < 1e-9,
            "{} vs {}",
            a.time,
            b.time
        );
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let shift = 1.3 * a.time;
        let (dx, dy) = (b.x - a.x - shift * c, b.y - a.y - shift * s);
        assert!(
            dx.hypot(dy) < 1e-6 * shift,
            "landing moved by ({}, {}) instead of U t = {shift}",
            b.x - a.x,
            b.y - a.y
        );
    }
}

#[test]
fn the_ground_contact_of_a_free_fall_is_located_inside_the_step() {
    // No aerodynamics: z = ½ a t² with a = 1 − V_s/(ρ m_s); the step does
    // not divide the fall time, so the contact is inside a step.
    let cfg = with(
        &Config::default(),
        &[
            "aero.enabled=false",
            "release.height=10",
            "integrator.dt=0.013",
            "integrator.t_end=20",
        ],
    );
    let seed = Seed::from_config(&cfg).unwrap();
    let a = seed.net_weight / seed.dyn_mass;
    let exact = (2.0 * 10.0 / a).sqrt();
    assert!((exact / 0.013).fract() > 0.1, "contact on a grid point");
    let l = land(&cfg);
    // Height error of the located contact: ½ a t² − H at the located time.
    let dz = 0.5 * a * l.time * l.time - 10.0;
    assert!(dz.abs() < 1e-6, "height error {dz:e}");
    assert!((l.time - exact).abs() < 1e-9, "{} vs {exact}", l.time);
    assert!(l.distance < 1e-12);
}

#[test]
fn in_a_log_wind_higher_releases_and_stronger_winds_carry_farther() {
    let base = with(
        &Config::default(),
        &[
            "wind.model=\"log\"",
            "wind.u_star=0.05",
            "wind.roughness=1",
            "release.height=100",
            "integrator.t_end=400",
        ],
    );
    let mut prev = 0.0;
    for k in 1..=10 {
        let u = format!("wind.u_star={}", 0.05 * k as f64);
        let d = land(&with(&base, &[&u, "release.height=100"])).distance;
        assert!(d > prev, "u* = {}: {d} after {prev}", 0.05 * k as f64);
        prev = d;
    }
    let at = |h: &str| land(&with(&base, &["wind.u_star=0.3", h])).distance;
    let (low, high) = (at("release.height=60"), at("release.height=200"));
    assert!(high > 2.0 * low, "{low} then {high}");
}

/// MODEL §12.4: a point settling at `F` through homogeneous turbulence
/// with `σ_u = σ_v = 0` in a uniform wind `U` lands at an inverse Gaussian
/// distance, mean `H U/F`, shape `U H²/(2K)`, `K = σ_w² T_L` (the WALD
/// kernel; Katul et al. 2005), when `T_L` is small against the fall time.
#[test]
fn settling_particles_land_on_the_wald_kernel() {
    use samara::studies::disperse::particle_landing;
    use samara::studies::kernels::{inverse_gaussian_cdf, ks_statistic};
    let (h, f, u, sw, tl) = (200.0, 2.0, 1.0, 0.3, 0.2);
    let mut cfg = with(
        &Config::default(),
        &[
            "wind.model=\"uniform\"",
            "wind.speed=1",
            "wind.turbulence=\"ou\"",
            "wind.sigma_u=0",
            "wind.sigma_v=0",
            "wind.sigma_w=0.3",
            "wind.lagrangian_time=0.2",
            "integrator.dt=0.02",
            "integrator.t_end=150",
        ],
    );
    let n = 20_000;
    let mut r: Vec<f64> = (0..n)
        .map(|i| {
            cfg.wind.seed = i;
            let (x, y, _) = particle_landing(&cfg, f, h).expect("lands");
            assert!(y.abs() < 1e-12, "no crosswind: {y}");
            x.hypot(y)
        })
        .collect();
    r.sort_by(f64::total_cmp);
    let k = sw * sw * tl;
    let (mu, lambda) = (h * u / f, u * h * h / (2.0 * k));
    let mean = r.iter().sum::<f64>() / n as f64;
    let d = ks_statistic(&r, |x| inverse_gaussian_cdf(x, mu, lambda));
    // Critical value of the one-sample KS test at the 1 % level.
    let crit = 1.628 / (n as f64).sqrt();
    eprintln!("mean {mean:.4} (H U/F = {mu}), KS D = {d:.5} (1 % critical {crit:.5})");
    assert!((mean / mu - 1.0).abs() < 0.01, "mean {mean} vs {mu}");
    assert!(d < crit, "KS statistic {d} >= {crit}");
}

#[test]
fn the_gusts_a_flight_meets_do_not_depend_on_the_step() {
    // The Ornstein–Uhlenbeck gusts are drawn on their own grid (T_L/50)
    // and interpolated: a finer step meets the same air, so a turbulent
    // landing changes with the step only by the integration error, as in
    // still air. (Drawn on the step's grid, halving the step draws
    // another realisation, and the landing moves by several chords.)
    let base = Config::default()
        .with_overrides(&[
            "release.height=100",
            "integrator.t_end=300",
            "wind.model=\"log\"",
            "wind.u_star=0.55",
            "wind.turbulence=\"ou\"",
            "wind.seed=3",
        ])
        .unwrap();
    let fine = land(&with(&base, &["integrator.dt=0.005"]));
    let default = land(&base);
    let coarse = land(&with(&base, &["integrator.dt=0.04"]));
    let r = fine.distance;
    assert!(r > 50.0, "the wind carries the seed: r = {r}");
    assert!(
        (default.distance - r).abs() < 1e-5 * r && (coarse.distance - r).abs() < 1e-3 * r,
        "dt 0.005, 0.01, 0.04 land at {r}, {}, {}",
        default.distance,
        coarse.distance
    );
    // The coarser step is the further off (the error grows with dt).
    assert!((coarse.distance - r).abs() > (default.distance - r).abs());
}

/// An ensemble's flight (`simulate_landing`) analyses only what its
/// outcome is judged on; its outcome and its landing are those of the
/// fully analysed flight, bit for bit, for seeds that autorotate and seeds
/// that tumble (a second method: the full analysis, in the same test).
#[test]
fn an_ensemble_flight_keeps_the_outcome_and_landing_of_the_full_flight() {
    use samara::flight::analysis::Outcome;
    use samara::flight::sim::{simulate_landing, simulate_member};
    let sets = [
        "release.height=150",
        "wind.model=\"log\"",
        "wind.u_star=0.55",
        "wind.turbulence=\"ou\"",
        "integrator.method=\"rk4\"",
        "integrator.dt=0.25",
        "integrator.t_end=450",
        "aero.strip_rule=\"gauss\"",
        "aero.strips=8",
    ];
    let mut outcomes = std::collections::BTreeSet::new();
    for preset in ["thesis", "thesis-geometry"] {
        let cfg = with(&Config::preset(preset).unwrap(), &sets);
        let seed = Seed::from_config(&cfg).unwrap();
        for member in 0..12 {
            let full = simulate_member(&seed, &cfg, member, &mut NoObserver).unwrap();
            let light = simulate_landing(&seed, &cfg, member, 1).unwrap();
            assert_eq!(light.outcome, full.summary.outcome, "{preset} #{member}");
            assert_eq!(light.reason, full.summary.reason, "{preset} #{member}");
            assert_eq!(light.landing, full.landing, "{preset} #{member}");
            assert!(light.landing.is_some(), "{preset} #{member} lands");
            outcomes.insert(format!("{:?}", light.outcome));
        }
    }
    assert!(
        outcomes.contains(&format!("{:?}", Outcome::Autorotating))
            && outcomes.contains(&format!("{:?}", Outcome::NotAutorotating)),
        "both outcomes are met: {outcomes:?}"
    );
}
