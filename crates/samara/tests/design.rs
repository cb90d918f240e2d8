//! Design optimisation and calibration against independent answers:
//! analytic objectives with known minima plugged into the same driver, a
//! fine steady scan of the rod-mass line written here, and parameters
//! recovered from measurements samara itself produced (exact, then with
//! Gaussian noise of known size).

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, Normal};
use samara::config::Config;
use samara::stability::steady;
use samara::studies::design::{
    self, Bound, Constraint, Design, Objective, Problem, Quantity, Score, Search, Target,
};
use samara::Seed;

/// Rosenbrock's valley in a box: minimum 0 at (1, 1).
struct Rosenbrock;
impl Problem for Rosenbrock {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-2.0, 2.0), (-1.0, 3.0)]
    }
    fn evaluate(&self, x: &[f64], _: bool) -> (Score, ()) {
        let (a, b) = (x[0], x[1]);
        let cost = (1.0 - a).powi(2) + 100.0 * (b - a * a).powi(2);
        (
            Score {
                cost,
                violation: 0.0,
            },
            (),
        )
    }
}

/// A bowl centred at (0.3, −0.2) cut by the constraint x + y >= 0.5: the
/// minimum is the centre's projection onto the line, (0.5, 0.0).
struct CutBowl;
impl Problem for CutBowl {
    type Detail = ();
    fn bounds(&self) -> Vec<(f64, f64)> {
        vec![(-1.0, 1.0), (-1.0, 1.0)]
    }
    fn evaluate(&self, x: &[f64], _: bool) -> (Score, ()) {
        let cost = (x[0] - 0.3).powi(2) + (x[1] + 0.2).powi(2);
        let violation = (0.5 - x[0] - x[1]).max(0.0);
        (Score { cost, violation }, ())
    }
}

#[test]
fn the_driver_finds_analytic_minima() {
    let m = design::minimize(
        &Rosenbrock,
        &Search {
            max_iters: 2000,
            ..Search::default()
        },
    )
    .unwrap();
    let x = &m.trace[m.best].x;
    assert!(m.feasible);
    assert!(
        (x[0] - 1.0).abs() < 1e-3 && (x[1] - 1.0).abs() < 2e-3,
        "{x:?}"
    );

    let m = design::minimize(
        &CutBowl,
        &Search {
            max_iters: 2000,
            ..Search::default()
        },
    )
    .unwrap();
    let x = &m.trace[m.best].x;
    assert!(m.feasible);
    assert!((x[0] - 0.5).abs() < 2e-3 && x[1].abs() < 2e-3, "{x:?}");
    assert!(x[0] + x[1] >= 0.5, "the optimum is feasible");
}

#[test]
fn on_the_rod_mass_line_it_finds_the_scans_slowest_stable_seed() {
    let base = Config::preset("thesis-geometry").unwrap();
    // The fine scan, as `samara study rod-mass --steady` steps it: 41
    // points, each solved from a short simulation.
    let step = 0.0125;
    let mut best: Option<(f64, f64)> = None;
    for k in 0..=40 {
        let f = k as f64 * step;
        let cfg = base.with_number("geometry.rod.mass_fraction", f).unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        let Ok(eq) = steady::solve_case(&seed, &cfg, 30.0) else {
            continue;
        };
        let st = steady::stability(&seed, &eq);
        let w = eq.quantities(&seed).w_d;
        if st.eigenvalues[0][0] < -1e-3 && best.is_none_or(|(_, b)| w < b) {
            best = Some((f, w));
        }
    }
    let (f_scan, w_scan) = best.expect("the scan has stable points");
    let d = Design::new(
        base,
        vec![Bound::parse("geometry.rod.mass_fraction=0:0.5").unwrap()],
        Objective::parse("w_d").unwrap(),
        vec![],
        1e-3,
    )
    .unwrap();
    let r = design::optimize(&d, &Search::default(), "test").unwrap();
    assert!(r.feasible);
    let f = r.optimum["design"]["geometry.rod.mass_fraction"]
        .as_f64()
        .unwrap();
    let w = r.optimum["objective_value"].as_f64().unwrap();
    assert!(
        (f - f_scan).abs() <= step,
        "optimum f = {f}, scan f = {f_scan}"
    );
    assert!(
        w <= w_scan + 1e-9,
        "optimum w_d = {w} above the scan's {w_scan}"
    );
    assert!(w > w_scan - 0.01, "w_d = {w} far below the scan's {w_scan}");
    assert_eq!(r.optimum["steady"]["stable"], true);
    assert!(r.optimum["max_re"].as_f64().unwrap() < -1e-3);
    assert_eq!(r.optimum["verification"]["outcome"], "autorotating");
}

#[test]
fn an_infeasible_problem_reports_its_least_infeasible_point() {
    let d = Design::new(
        Config::preset("thesis-geometry").unwrap(),
        vec![Bound::parse("geometry.rod.mass_fraction=0.15:0.3").unwrap()],
        Objective::parse("w_d").unwrap(),
        vec![Constraint::parse("beta_deg<2").unwrap()],
        1e-3,
    )
    .unwrap();
    let r = design::optimize(&d, &Search::default(), "test").unwrap();
    assert!(!r.feasible);
    assert_eq!(r.optimum["feasible"], false);
    assert!(
        r.optimum["note"].as_str().unwrap().contains("beta_deg"),
        "{}",
        r.optimum["note"]
    );
    // The trace records every evaluation as infeasible.
    let c = r.trace.col("feasible").unwrap();
    assert!(r.trace.rows.iter().all(|row| row[c] == "false"));
}

const FREE: [&str; 4] = [
    "aero.sinusoidal.a",
    "aero.sinusoidal.b",
    "aero.sinusoidal.c",
    "aero.cm",
];
const TRUTH: [f64; 4] = [1.7, 1.8, 1.45, -0.015];
const SIGMA: [(Quantity, f64); 4] = [
    (Quantity::WD, 0.01),
    (Quantity::Omega, 0.01),
    (Quantity::BetaDeg, 0.1),
    (Quantity::ThetaDeg, 0.1),
];

fn sinusoidal() -> Config {
    Config::default()
        .with_overrides(&["aero.polar=sinusoidal"])
        .unwrap()
}

/// The "measurements": samara's own equilibrium at the true parameters.
fn synthetic() -> Vec<Target> {
    let mut cfg = sinusoidal();
    for (k, v) in FREE.iter().zip(TRUTH) {
        cfg = cfg.with_number(k, v).unwrap();
    }
    let seed = Seed::from_config(&cfg).unwrap();
    let eq = steady::solve_case(&seed, &cfg, 30.0).unwrap();
    let q = eq.quantities(&seed);
    SIGMA
        .iter()
        .map(|&(quantity, sigma)| Target {
            quantity,
            value: quantity.steady_value(&q).unwrap(),
            sigma,
        })
        .collect()
}

#[test]
fn fit_recovers_the_parameters_of_exact_measurements() {
    let keys: Vec<String> = FREE.iter().map(|s| s.to_string()).collect();
    let f = design::fit(&sinusoidal(), &keys, &synthetic()).unwrap();
    for (k, (&got, &want)) in f.values.iter().zip(&TRUTH).enumerate() {
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{}: {got} vs {want}",
            FREE[k]
        );
    }
    assert!(f.chi2 < 1e-6, "chi2 = {}", f.chi2);
    assert_eq!(f.dof, 0);
    assert!(f.stable);
    assert!(f.std_errors.iter().all(|s| s.is_finite() && *s > 0.0));
}

#[test]
fn fit_standard_errors_cover_the_truth_under_known_noise() {
    let keys: Vec<String> = FREE.iter().map(|s| s.to_string()).collect();
    let exact = synthetic();
    let mut covered = 0;
    for trial in 0..10u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(1000 + trial);
        let noisy: Vec<Target> = exact
            .iter()
            .map(|t| Target {
                value: t.value + Normal::new(0.0, t.sigma).unwrap().sample(&mut rng),
                ..*t
            })
            .collect();
        let f = design::fit(&sinusoidal(), &keys, &noisy).unwrap();
        // The truth lies within two standard errors of every estimate.
        let ok = (0..4).all(|k| (f.values[k] - TRUTH[k]).abs() <= 2.0 * f.std_errors[k]);
        covered += ok as usize;
    }
    assert!(covered >= 9, "covered in {covered} of 10 trials");
}

#[test]
fn the_longest_flight_is_the_flight_samara_flies_for_that_design() {
    let base = Config::default()
        .with_overrides(&["release.height=40", "integrator.t_end=200"])
        .unwrap();
    let d = Design::new(
        base.clone(),
        vec![Bound::parse("geometry.rod.dx=0:0.3").unwrap()],
        Objective::parse("-flight_time").unwrap(),
        vec![],
        1e-3,
    )
    .unwrap();
    let r = design::optimize(
        &d,
        &Search {
            scan: 7,
            max_iters: 30,
            ..Search::default()
        },
        "test",
    )
    .unwrap();
    assert!(r.feasible);
    let dx = r.optimum["design"]["geometry.rod.dx"].as_f64().unwrap();
    let t = r.optimum["objective_value"].as_f64().unwrap();
    // The same flight, flown here from the design's configuration.
    let cfg = base.with_number("geometry.rod.dx", dx).unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    let landing =
        samara::flight::sim::simulate_member(&seed, &cfg, 0, &mut samara::flight::sim::NoObserver)
            .unwrap()
            .landing
            .unwrap();
    assert_eq!(t, landing.time);
    // No feasible evaluation flew longer (the objective is maximised).
    let (cv, cf) = (
        r.trace.col("objective").unwrap(),
        r.trace.col("feasible").unwrap(),
    );
    for row in &r.trace.rows {
        if row[cf] == "true" {
            assert!(row[cv].parse::<f64>().unwrap() <= t, "{row:?}");
        }
    }
    // A slower descent is a longer flight: about H / w_d plus the start.
    let w = r.optimum["steady"]["w_d"].as_f64().unwrap();
    assert!(
        (t - 40.0 / w).abs() < 0.15 * t,
        "t = {t}, H/w_d = {}",
        40.0 / w
    );
}
