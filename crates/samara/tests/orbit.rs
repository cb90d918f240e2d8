//! Periodic (wobbling) autorotation, frontiers and regime maps.
//!
//! Sources: the Floquet theory of periodic orbits (a stable orbit attracts
//! nearby flights, an unstable one repels them), checked against
//! independent long time simulations of the 6-DOF flight; the consistency
//! of two-parameter frontiers with one-parameter continuations along other
//! lines. (The textbook Hopf amplitude laws are unit tests in `orbit.rs`.)

use samara::config::Config;
use samara::flight::sim::{simulate_from, Collect};
use samara::stability::continuation::{self, Options, Param, PointKind, SeedProblem};
use samara::stability::orbit::{self, SeedOrbit};
use samara::studies::engine::{Axis, Sweep, SweepOptions};
use samara::studies::evaluate::Simulate;
use samara::Seed;

/// Period (mean spacing of maxima) and peak-to-peak of β over `[t0, ∞)`.
fn beta_stats(samples: &[samara::flight::analysis::Flight], t0: f64) -> (f64, f64) {
    let s: Vec<(f64, f64)> = samples
        .iter()
        .filter(|f| f.t >= t0)
        .map(|f| (f.t, f.beta.to_degrees()))
        .collect();
    let peaks: Vec<f64> = (1..s.len() - 1)
        .filter(|&i| s[i].1 > s[i - 1].1 && s[i].1 >= s[i + 1].1)
        .map(|i| {
            let (a, b, c) = (s[i - 1].1, s[i].1, s[i + 1].1);
            let d = 0.5 * (a - c) / (a - 2.0 * b + c);
            s[i].0 + d * (s[i + 1].0 - s[i].0)
        })
        .collect();
    let period = (peaks[peaks.len() - 1] - peaks[0]) / (peaks.len() - 1) as f64;
    let (lo, hi) = s
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), p| {
            (l.min(p.1), h.max(p.1))
        });
    (period, hi - lo)
}

fn wobbling_case() -> (Config, Seed) {
    let cfg = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["geometry.rod.mass_fraction=0.28", "integrator.t_end=150"])
        .unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    (cfg, seed)
}

#[test]
fn stable_orbit_agrees_with_a_long_simulation() {
    let (cfg, seed) = wobbling_case();
    let first =
        samara::flight::sim::simulate(&seed, &cfg, &mut samara::flight::sim::NoObserver).unwrap();
    let sys = SeedOrbit::single(&seed);
    let o = orbit::seed_orbit_from_simulation(&sys, 0.0, &first.final_state).unwrap();
    let st = orbit::seed_orbit_stats(&sys, &o).unwrap();
    assert_eq!(o.verdict(), "stable", "multipliers {:?}", o.multipliers);
    assert!(
        (o.trivial.re - 1.0).abs() < 0.02,
        "trivial multiplier {}",
        o.trivial.re
    );
    // A long simulation started on the orbit stays on it.
    let mut long = cfg.clone();
    long.integrator.t_end = 200.0;
    long.integrator.dt = 0.005;
    long.analysis.stop_when_tumbling = false;
    let mut keep = Collect::default();
    let r = simulate_from(&seed, &long, orbit::state_of_chart(&o.c0), &mut keep);
    assert_eq!(
        r.summary.outcome,
        samara::flight::analysis::Outcome::Autorotating
    );
    let (period, p2p) = beta_stats(&keep.0, 150.0);
    assert!(
        (period / o.period - 1.0).abs() < 0.01,
        "period {period} vs orbit {}",
        o.period
    );
    assert!(
        (p2p / st.beta_amplitude_deg - 1.0).abs() < 0.01,
        "p2p beta {p2p} vs orbit {}",
        st.beta_amplitude_deg
    );
    // And a flight started off the orbit settles onto it: its wobble grows
    // from the perturbed start towards the orbit's amplitude.
    let mut off = o.c0.clone();
    off[3] += 0.05;
    off[6] += 0.02;
    let mut keep = Collect::default();
    simulate_from(&seed, &long, orbit::state_of_chart(&off), &mut keep);
    let (_, p2p_late) = beta_stats(&keep.0, 150.0);
    assert!(
        (p2p_late / st.beta_amplitude_deg - 1.0).abs() < 0.05,
        "settled wobble {p2p_late} vs orbit {}",
        st.beta_amplitude_deg
    );
}

#[test]
fn unstable_orbit_repels_the_flight() {
    // With the smooth polar, the inertia homotopy's Hopf point is
    // subcritical: unstable orbits surround the stable equilibrium.
    let cfg = Config::default()
        .with_overrides(&["aero.polar=sinusoidal"])
        .unwrap();
    let prob = SeedProblem::new(continuation::inertia_homotopy(&cfg).unwrap());
    let b = continuation::continue_range(&prob, &cfg, 0.0, 1.0, &Options::new(0.0, 1.0)).unwrap();
    let k = b
        .points
        .iter()
        .position(|p| p.kind == PointKind::Hopf)
        .unwrap();
    let hopf = b.points[k].clone();
    let sys = SeedOrbit::new(SeedProblem::new(
        continuation::inertia_homotopy(&cfg).unwrap(),
    ));
    let opts = orbit::OrbitOptions {
        h0: 0.01,
        h_max: 0.05,
        h_min: 1e-5,
        max_points: 20,
        p_range: (0.0, 1.0),
        p_scale: 1.0,
    };
    let ob = orbit::seed_orbits_from_hopf(&sys, &hopf, 1.0, &opts).unwrap();
    assert_eq!(ob.criticality, "subcritical");
    let pt = ob.points.last().unwrap();
    assert_eq!(pt.orbit.verdict(), "unstable");
    assert!(
        pt.orbit.max_multiplier() > 1.5,
        "{}",
        pt.orbit.max_multiplier()
    );
    assert!(
        (pt.orbit.trivial.re - 1.0).abs() < 1e-4,
        "smooth polar: trivial multiplier {}",
        pt.orbit.trivial.re
    );
    let st = orbit::seed_orbit_stats(&sys, &pt.orbit).unwrap();
    // Started next to the orbit, the flight leaves it (towards the
    // equilibrium inside, or away outside): its wobble does not keep the
    // orbit's size.
    let seed = prob.seed(pt.orbit.p).unwrap();
    let mut near = pt.orbit.c0.clone();
    near[3] *= 1.001;
    let mut run = cfg.clone();
    run.integrator.t_end = 120.0;
    run.integrator.dt = 0.005;
    run.analysis.stop_when_tumbling = false;
    let mut keep = Collect::default();
    simulate_from(&seed, &run, orbit::state_of_chart(&near), &mut keep);
    let late: Vec<f64> = keep
        .0
        .iter()
        .filter(|f| f.t > 90.0)
        .map(|f| f.beta.to_degrees())
        .collect();
    let p2p = late.iter().cloned().fold(f64::NEG_INFINITY, f64::max)
        - late.iter().cloned().fold(f64::INFINITY, f64::min);
    assert!(
        !p2p.is_finite() || (p2p / st.beta_amplitude_deg - 1.0).abs() > 0.1,
        "the flight stayed on an orbit Floquet calls unstable: {p2p} vs {}",
        st.beta_amplitude_deg
    );
}

#[test]
fn frontier_agrees_with_continuation_on_other_lines() {
    // A Hopf frontier: rod mass against fluid density ratio, on lines that
    // avoid the density ratio 300 where the 1-D check is made.
    let base = Config::preset("thesis-geometry").unwrap();
    let f = samara::stability::frontier::trace(
        &base,
        "geometry.rod.mass_fraction",
        (0.15, 0.3),
        "fluid.density_ratio",
        (250.0, 350.0),
        8,
        &|_, _| {},
    )
    .unwrap();
    assert!(
        f.curves.iter().any(|c| c.kind == PointKind::Hopf),
        "{:?}",
        f.curves
    );
    let prob = SeedProblem::new(Param::Key {
        base: Box::new(base.clone()),
        key: "geometry.rod.mass_fraction".into(),
    });
    let b =
        continuation::continue_range(&prob, &base, 0.15, 0.3, &Options::new(0.15, 0.3)).unwrap();
    let hopf = b.points.iter().find(|p| p.kind == PointKind::Hopf).unwrap();
    let d = samara::stability::frontier::distance_to_curves(&f, PointKind::Hopf, hopf.p, 300.0);
    // Scaled distance: 0.005 of the plane is 7.5e-4 in f.
    assert!(
        d < 5e-3,
        "the Hopf point at f = {} is {d} (scaled) from the frontier",
        hopf.p
    );

    // The rod-position fold frontier against a continuation along dy at a dx between lines.
    let f = samara::stability::frontier::trace(
        &base,
        "geometry.rod.dx",
        (0.0, 0.3),
        "geometry.rod.dy",
        (0.0, 0.425),
        12,
        &|_, _| {},
    )
    .unwrap();
    let fold = f
        .curves
        .iter()
        .find(|c| c.kind == PointKind::Fold)
        .expect("a fold frontier");
    assert!(fold.points.len() >= 5);
    let cfg = base.with_number("geometry.rod.dx", 0.01).unwrap();
    let prob = SeedProblem::new(Param::Key {
        base: Box::new(cfg.clone()),
        key: "geometry.rod.dy".into(),
    });
    let b =
        continuation::continue_range(&prob, &cfg, 0.0, 0.425, &Options::new(0.0, 0.425)).unwrap();
    let fold_pt = b.points.iter().find(|p| p.kind == PointKind::Fold).unwrap();
    let d = samara::stability::frontier::distance_to_curves(&f, PointKind::Fold, 0.01, fold_pt.p);
    assert!(
        d < 5e-3,
        "fold at dy = {} is {d} (scaled) from the frontier",
        fold_pt.p
    );
}

#[test]
fn regime_map_explains_every_autorotating_point() {
    let base = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(&["analysis.stop_when_steady=true"])
        .unwrap();
    let sweep = Sweep {
        name: "regime".into(),
        base,
        axes: vec![
            Axis::numbers("geometry.rod.mass_fraction", [0.05, 0.15, 0.2, 0.28]),
            Axis::numbers("fluid.density_ratio", [280.0, 320.0]),
        ],
        command: "test".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    let o = sweep
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    let pts = samara::studies::regime::regime_map(dir.path(), &|_, _| {}).unwrap();
    samara::studies::regime::write_regime(dir.path(), &pts).unwrap();
    // Every autorotating point has a stable equilibrium or orbit, except
    // within one grid step of the stability frontier.
    let f = samara::stability::frontier::trace(
        &sweep.base,
        "geometry.rod.mass_fraction",
        (0.05, 0.28),
        "fluid.density_ratio",
        (280.0, 320.0),
        6,
        &|_, _| {},
    )
    .unwrap();
    // The frontier lines at fixed density ratio (280, 288, …, 320) include
    // the sweep's; the largest rod-mass grid step is 0.08.
    let step = 0.08;
    for p in &pts {
        assert_eq!(p.simulation, o.table.text(p.index, "outcome").unwrap());
        if p.simulation == "autorotating" && p.regime != "steady" && p.regime != "oscillating" {
            let d = f
                .points
                .iter()
                .filter(|q| q.bounds_stable && q.along == 1 && (q.p2 - p.y).abs() < 1e-9)
                .map(|q| (q.p1 - p.x).abs())
                .fold(f64::INFINITY, f64::min);
            assert!(
                p.regime == "unresolved" && d <= step,
                "{p:?} is {d} from the frontier along the rod mass"
            );
        }
    }
    // The wobbling rod mass is an orbit, the stable range steady, the light rod none.
    let at = |f: f64| pts.iter().find(|p| (p.x - f).abs() < 1e-12).unwrap();
    assert_eq!(at(0.28).regime, "oscillating");
    assert_eq!(at(0.15).regime, "steady");
    assert_eq!(at(0.05).regime, "none");
    let (figs, _) = samara::present::report::plot_and_report(dir.path()).unwrap();
    assert!(figs.iter().any(|f| f.name == "regime"));
}

#[test]
fn a_weak_start_is_outside_the_basin_of_a_stable_state() {
    // MODEL §6.1: the thesis seed released with Ω₀ = 0.3 tumbles, although
    // its steady autorotation is stable.
    let sweep = Sweep {
        name: "basin".into(),
        base: Config::default(),
        axes: vec![
            Axis::numbers("initial.omega0", [0.3, 1.0]),
            Axis::numbers("fluid.density_ratio", [290.0, 300.0]),
        ],
        command: "test".into(),
    };
    let dir = tempfile::tempdir().unwrap();
    sweep
        .run(
            &Simulate::default(),
            dir.path(),
            &SweepOptions::default(),
            &|_, _| {},
        )
        .unwrap();
    let pts = samara::studies::regime::regime_map(dir.path(), &|_, _| {}).unwrap();
    for p in &pts {
        assert_eq!(p.regime, "steady", "{p:?}");
        assert_eq!(p.outside_basin, p.x == 0.3, "{p:?}");
    }
}

#[test]
fn rod_position_autorotation_is_explained_by_the_solvers() {
    let base = samara::config::resolve_with(
        Some("thesis-geometry"),
        &samara::studies::builtin::Study::RodPosition.defaults(),
        None,
        &[],
    )
    .unwrap();
    let dir = tempfile::tempdir().unwrap();
    samara::studies::builtin::run(
        samara::studies::builtin::Study::RodPosition,
        &base,
        dir.path(),
        &SweepOptions::default(),
        "test",
        &|_, _| {},
    )
    .unwrap();
    let pts = samara::studies::regime::regime_map(dir.path(), &|_, _| {}).unwrap();
    let f = samara::stability::frontier::trace(
        &base,
        "geometry.rod.dx",
        (0.0, 0.3),
        "geometry.rod.dy",
        (0.0, 0.425),
        18,
        &|_, _| {},
    )
    .unwrap();
    let mut autorotating = 0;
    for p in &pts {
        if p.simulation == "autorotating" {
            autorotating += 1;
            if p.regime != "steady" && p.regime != "oscillating" {
                // One grid step is 0.015 in dx, 0.025 in dy: 0.05 and 0.06 of the plane.
                let d = [PointKind::Fold, PointKind::Hopf]
                    .iter()
                    .map(|&k| samara::stability::frontier::distance_to_curves(&f, k, p.x, p.y))
                    .fold(f64::INFINITY, f64::min);
                assert!(d <= 0.06, "{p:?} is {d} from the frontier");
            }
        }
    }
    assert!(autorotating > 10);
}
