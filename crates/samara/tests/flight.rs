//! Whole flights against the reference steady state.
//!
//! Source: MODEL §8 — the `thesis` preset's steady autorotation found by two
//! independent implementations of the specification: `w_d = 2.79260`,
//! `Ω = 3.54054`, `β = 17.023°`, `θ = −17.128°`, `λ = 2.5386`; MODEL §6.1
//! (`Ω_0 = 1` and `3` reach the same state, `0.3` tumbles) and §10.4
//! (`thesis-geometry` has no steady autorotation).

use samara::config::Config;
use samara::flight::analysis::{Outcome, Regime};
use samara::flight::sim::{run, Collect, NoObserver};

fn flight(preset: &str, sets: &[&str]) -> samara::flight::sim::RunResult {
    let cfg = Config::preset(preset)
        .unwrap()
        .with_overrides(sets)
        .unwrap();
    run(&cfg, &mut NoObserver).unwrap().1
}

fn assert_thesis_steady(r: &samara::flight::sim::RunResult) {
    assert_thesis_steady_to(r, 2e-5, 0.005);
}

/// [`assert_thesis_steady`] to `rel_tol` of the speeds and `deg` of the angles.
fn assert_thesis_steady_to(r: &samara::flight::sim::RunResult, rel_tol: f64, deg: f64) {
    assert_eq!(
        r.summary.outcome,
        Outcome::Autorotating,
        "{:?}",
        r.summary.reason
    );
    assert_eq!(r.summary.regime, Some(Regime::Steady));
    let s = r.summary.steady.unwrap();
    let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
    // The flight's last revolution against the equilibrium of MODEL §8
    // (given to six digits, 1.4e-6 of Ω): what is left of the transient
    // at t = 60 moves the mean by 5e-6 of Ω and 0.0015° of β (the same in
    // every integrator, which agree to 1e-8), so 2e-5 and 0.005°.
    assert!(rel(s.w_d, 2.79260) < rel_tol, "w_d {}", s.w_d);
    assert!(rel(s.omega, 3.54054) < rel_tol, "omega {}", s.omega);
    assert!(rel(s.lambda, 2.5386) < rel_tol, "lambda {}", s.lambda);
    assert!((s.beta_deg - 17.023).abs() < deg, "beta {}", s.beta_deg);
    assert!((s.theta_deg - -17.128).abs() < deg, "theta {}", s.theta_deg);
}

#[test]
fn thesis_case_autorotates_at_the_reference_steady_state() {
    let r = flight("thesis", &[]);
    assert_thesis_steady(&r);
    assert!(r.summary.revolutions > 25.0);
    assert_eq!(r.summary.t_final, 60.0);
}

#[test]
fn the_same_steady_state_from_a_faster_start() {
    assert_thesis_steady(&flight("thesis", &["initial.omega0=3"]));
}

#[test]
fn all_integrators_agree_on_the_steady_state() {
    // Each reaches the reference, and all reach the same state: at dt =
    // 0.01 (and the adaptive one at its tolerance) they agree to 5e-9 of
    // w_d and Ω and 4e-7° of the angles, so a broken method shows far
    // above 1e-7 and 1e-5°.
    let at = |m: &str| {
        let r = flight("thesis", &[&format!("integrator.method={m}")]);
        assert_thesis_steady(&r);
        r.summary.steady.unwrap()
    };
    let rk4 = at("rk4");
    for m in ["ab4", "dp5", "adaptive"] {
        let s = at(m);
        let rel = |a: f64, b: f64| (a - b).abs() / b.abs();
        assert!(
            rel(s.w_d, rk4.w_d) < 1e-7,
            "{m}: w_d {} against {}",
            s.w_d,
            rk4.w_d
        );
        assert!(
            rel(s.omega, rk4.omega) < 1e-7,
            "{m}: omega {} against {}",
            s.omega,
            rk4.omega
        );
        assert!(
            (s.beta_deg - rk4.beta_deg).abs() < 1e-5,
            "{m}: beta {}",
            s.beta_deg
        );
        assert!(
            (s.theta_deg - rk4.theta_deg).abs() < 1e-5,
            "{m}: theta {}",
            s.theta_deg
        );
    }
}

#[test]
fn a_weak_start_tumbles() {
    let r = flight("thesis", &["initial.omega0=0.3"]);
    assert_eq!(r.summary.outcome, Outcome::NotAutorotating);
    assert!(r.summary.reason.as_deref().unwrap().starts_with("tumbling"));
    assert!(
        r.summary.steady.is_none(),
        "no steady values for a tumbling seed"
    );
}

#[test]
fn thesis_geometry_does_not_autorotate_and_stops_early() {
    let r = flight("thesis-geometry", &[]);
    assert_eq!(r.summary.outcome, Outcome::NotAutorotating);
    let reason = r.summary.reason.clone().unwrap();
    assert!(reason.contains("tumbling"), "{reason}");
    assert!(r.summary.early_stop.is_some());
    assert!(r.summary.t_final < 40.0, "stopped at {}", r.summary.t_final);
    // Without the early stop it runs to the end and is judged the same way.
    let r = flight("thesis-geometry", &["analysis.stop_when_tumbling=false"]);
    assert_eq!(r.summary.outcome, Outcome::NotAutorotating);
    assert_eq!(r.summary.t_final, 60.0);
}

#[test]
fn absurd_step_diverges_without_writing_nan() {
    let cfg = Config::default()
        .with_overrides(&["integrator.dt=2"])
        .unwrap();
    let mut keep = Collect::default();
    let (_, r) = run(&cfg, &mut keep).unwrap();
    assert_eq!(r.summary.outcome, Outcome::Diverged);
    // Caught as it grows without bound, before it overflows (or, at
    // worst, when it does).
    let why = r.summary.reason.unwrap();
    assert!(
        why.contains("without bound") || why.contains("non-finite"),
        "{why}"
    );
    for f in &keep.0 {
        let s = f.state;
        assert!(s
            .x_lab
            .iter()
            .chain(s.u_lab.iter())
            .chain(s.omega_body.iter())
            .all(|v| v.is_finite()));
        assert!(f.w_d.is_finite() && f.beta.is_finite() && f.theta.is_finite());
    }
}

#[test]
fn early_stop_once_steady() {
    let r = flight(
        "thesis",
        &["analysis.stop_when_steady=true", "integrator.t_end=200"],
    );
    assert_eq!(r.summary.regime, Some(Regime::Steady));
    assert!(r.summary.t_final < 200.0);
    // Stopped once the last revolutions are steady to the analysis's
    // tolerance, before the transient has died out: w_d is 6e-4 off the
    // equilibrium there, so 1e-3 and 0.05°.
    assert_thesis_steady_to(&r, 1e-3, 0.05);
}

#[test]
fn flight_quantities_at_the_start() {
    // Flat, upper surface up, spinning about the up vertical: θ = 0, β = 0, Ω = Ω_0.
    let cfg = Config::default()
        .with_overrides(&["integrator.t_end=0.5"])
        .unwrap();
    let mut keep = Collect::default();
    run(&cfg, &mut keep).unwrap();
    let f0 = keep.0[0];
    assert_eq!(f0.t, 0.0);
    assert!(f0.beta.abs() < 1e-15 && f0.theta.abs() < 1e-15);
    assert!((f0.omega - 1.0).abs() < 1e-15);
    assert!(
        f0.lambda.is_none(),
        "λ is undefined before the seed descends"
    );
    assert!(f0.cf.is_none());
    // ψ increases with Ω > 0.
    let last = keep.0.last().unwrap();
    assert!(last.psi > f0.psi);
}

/// A state that leaves any flight (a spin of 9000 that the seed's own
/// coning feeds past 1e4) is a blow-up, `diverged`, and the hint fits the
/// method: an adaptive run is not told to go adaptive. A start beyond any
/// flight is refused.
#[test]
fn runaway_states_are_diverged_with_a_hint_for_the_method_in_use() {
    let start = |w: f64| {
        format!("initial.state={{ x_lab = [0,0,0], u_lab = [0,0,0], q = [1,0,0,0], omega_body = [{w},0,{w}] }}")
    };
    let cfg = Config::default().with_overrides(&[start(1e5)]).unwrap();
    let e = run(&cfg, &mut Collect::default()).unwrap_err().to_string();
    assert!(e.contains("initial.state"), "{e}");
    // AB4 at dt = 0.01 cannot follow a spin of 1e4 (omega dt ~ 100).
    let cfg = Config::default().with_overrides(&[start(7000.0)]).unwrap();
    let (_, r) = run(&cfg, &mut Collect::default()).unwrap();
    assert_eq!(
        r.summary.outcome,
        Outcome::Diverged,
        "{:?}",
        r.summary.reason
    );
    let why = r.summary.reason.unwrap();
    assert!(why.contains("without bound"), "{why}");
    assert!(why.contains("integrator.method = \"adaptive\""), "{why}");
    // The adaptive method follows the same start to autorotation; had it
    // failed, its hint would not suggest itself.
    let cfg = cfg
        .with_overrides(&["integrator.method=\"adaptive\""])
        .unwrap();
    let (_, r) = run(&cfg, &mut Collect::default()).unwrap();
    assert_ne!(r.summary.outcome, Outcome::Diverged);
    let hint = samara::flight::sim::divergence_hint(samara::config::MethodKind::Adaptive);
    assert!(hint.contains("rtol") && !hint.contains("method"), "{hint}");
}
