//! The optional terms of MODEL §11, each against closed-form physics.
//!
//! Sources: quadratic drag, `W = ½ C_D A V²` at terminal speed, with the
//! projected area of an oblate spheroid `π sqrt((r h n_x)² + (r h n_y)² +
//! (r² n_z)²)` (broadside `π r²`, edge-on `π r h`); the cross-flow
//! principle for a cylinder (broadside force `½ C_D D L V²`, none along
//! its axis); a body sliding against quadratic friction,
//! `m du/dt = −k u²`, so `u(t) = u₀ / (1 + (k/m) u₀ t)`; axial momentum
//! theory, `T = 2 A v_i (V − v_i)` in the windmill-brake state; Prandtl's
//! tip-loss factor (Glauert 1935; one blade), 1 far inside the disk and 0
//! at its edge.

use nalgebra::Vector3;
use samara::config::{Config, InflowKind, MethodKind};
use samara::flight::dynamics::{Dynamics, State};
use samara::flight::integrate::{run, Control, Tolerances};
use samara::model::aero::Loads;
use samara::model::terms::inflow::{induced_velocity, TipLoss};
use samara::Seed;
use std::f64::consts::PI;

/// The thesis seed with only the terms `set` switches on: the wing strips
/// carry no load, and the inertia is made so large that the attitude
/// cannot change over the test (the terms' moments about G aside).
fn body_alone(set: impl Fn(&mut Config)) -> Seed {
    let mut cfg = Config::default();
    set(&mut cfg);
    let seed = Seed::from_config(&cfg).unwrap();
    let mut seed = seed.with_inertia(seed.mass.inertia_b * 1e12);
    seed.aero.wing = false;
    seed
}

fn fall(seed: &Seed, q: [f64; 4], t_end: f64) -> State {
    let y0 = State {
        x_lab: Vector3::zeros(),
        u_lab: Vector3::zeros(),
        q,
        omega_body: Vector3::zeros(),
    }
    .to_vec();
    let tol = Tolerances {
        rtol: 0.0,
        atol: 0.0,
    };
    let mut sys = Dynamics::new(seed);
    let (_, last, _) = run(&mut sys, MethodKind::Rk4, 0.0, y0, 0.05, t_end, tol, |_| {
        Control::Continue
    });
    State::from_vec(&last.y)
}

/// Flat, upper surface up (the nominal release): the fall is along −z_B.
const FLAT: [f64; 4] = [0.0, 0.0, 1.0, 0.0];
/// Turned 90° about y_B from flat: the fall is along x_B, in the wing plane.
const EDGE_ON: [f64; 4] = [
    -std::f64::consts::FRAC_1_SQRT_2,
    0.0,
    std::f64::consts::FRAC_1_SQRT_2,
    0.0,
];

#[test]
fn a_nut_alone_falls_at_its_terminal_speed_broadside_and_edge_on() {
    let seed = body_alone(|c| c.aero.terms.set_on("aero.nut_drag", true));
    let (r, h, cd) = (seed.geometry.r_n, seed.geometry.h_n, 0.5);
    for (q, area) in [(FLAT, PI * r * r), (EDGE_ON, PI * r * h)] {
        let v_t = (2.0 * seed.net_weight / (cd * area)).sqrt();
        // 20 time constants m V / W of the approach to terminal speed.
        let tau = seed.dyn_mass * v_t / seed.net_weight;
        let s = fall(&seed, q, 20.0 * tau);
        let fall_body = s.rotation().transpose() * Vector3::z();
        assert!(
            (q == FLAT && (fall_body.z + 1.0).abs() < 1e-9) || fall_body.z.abs() < 1e-9,
            "attitude {fall_body:?}"
        );
        let speed = s.u_lab.norm();
        assert!(
            (speed / v_t - 1.0).abs() < 1e-8,
            "speed {speed} vs sqrt(2W/(C_D A)) = {v_t}"
        );
        assert!(s.u_lab.x.abs() < 1e-6 * speed && s.u_lab.y.abs() < 1e-6 * speed);
    }
}

#[test]
fn a_rod_alone_falls_broadside_at_its_terminal_speed_and_feels_no_axial_flow() {
    let seed = body_alone(|c| c.aero.terms.set_on("aero.rod_drag", true));
    let rod = seed.geometry.rod.unwrap();
    let cd = 1.2;
    let v_t = (2.0 * seed.net_weight / (cd * rod.diameter * rod.length)).sqrt();
    let tau = seed.dyn_mass * v_t / seed.net_weight;
    let s = fall(&seed, FLAT, 20.0 * tau);
    assert!(
        (s.u_lab.norm() / v_t - 1.0).abs() < 1e-8,
        "speed {} vs sqrt(2W/(C_D D L)) = {v_t}",
        s.u_lab.norm()
    );
    // Flow along the rod axis (y_B) carries no load at all.
    let l = seed.aero.loads(
        &Vector3::new(0.0, 3.0, 0.0),
        &Vector3::zeros(),
        &Vector3::z(),
    );
    assert_eq!(l, Loads::default());
}

#[test]
fn a_wing_sliding_along_its_span_slows_as_quadratic_friction_predicts() {
    let mut seed = body_alone(|c| c.aero.terms.set_on("aero.spanwise_friction", true));
    seed.net_weight = 0.0;
    let st = &seed.aero.strips;
    let wetted: f64 = (0..st.n).map(|j| 2.0 * st.chord[j] * st.dy).sum();
    let k = 0.5 * 0.02 * wetted;
    let u0 = 2.0;
    let y0 = State {
        x_lab: Vector3::zeros(),
        u_lab: Vector3::new(0.0, u0, 0.0),
        q: FLAT,
        omega_body: Vector3::zeros(),
    }
    .to_vec();
    let mut sys = Dynamics::new(&seed);
    let tol = Tolerances {
        rtol: 0.0,
        atol: 0.0,
    };
    let mut worst: f64 = 0.0;
    run(&mut sys, MethodKind::Rk4, 0.0, y0, 0.01, 50.0, tol, |p| {
        let u = p.y[4];
        let exact = u0 / (1.0 + k / seed.dyn_mass * u0 * p.t);
        worst = worst.max((u / exact - 1.0).abs());
        Control::Continue
    });
    assert!(worst < 1e-9, "relative error {worst:e}");
    // The friction really acts: by t = 50 the slide lost over 10 %.
    let lost = 1.0 - 1.0 / (1.0 + k / seed.dyn_mass * u0 * 50.0);
    assert!(lost > 0.1, "{lost}");
}

#[test]
fn with_nut_drag_alone_the_kinetic_energy_only_decreases() {
    let mut cfg = Config::default();
    cfg.aero.terms.set_on("aero.nut_drag", true);
    let mut seed = Seed::from_config(&cfg).unwrap();
    seed.aero.wing = false;
    seed.net_weight = 0.0;
    let y0 = State {
        x_lab: Vector3::zeros(),
        u_lab: Vector3::new(1.0, -2.0, 3.0),
        q: [0.9, 0.1, 0.3, -0.2],
        omega_body: Vector3::new(2.0, -1.0, 4.0),
    }
    .to_vec();
    let energy = |y: &samara::flight::dynamics::StateVec| {
        let s = State::from_vec(y);
        0.5 * seed.dyn_mass * s.u_lab.norm_squared()
            + 0.5 * s.omega_body.dot(&(seed.inertia_dyn * s.omega_body))
    };
    let mut sys = Dynamics::new(&seed);
    let tol = Tolerances {
        rtol: 0.0,
        atol: 0.0,
    };
    let e0 = energy(&y0);
    let mut prev = e0;
    let mut rises = 0;
    run(&mut sys, MethodKind::Rk4, 0.0, y0, 0.002, 20.0, tol, |p| {
        let e = energy(&p.y);
        if e > prev * (1.0 + 1e-13) {
            rises += 1;
        }
        prev = e;
        Control::Continue
    });
    assert_eq!(rises, 0);
    assert!(prev < 0.9 * e0, "the drag dissipates: {prev} of {e0}");
}

fn all_terms() -> Config {
    let mut cfg = Config::preset("samara-plus").unwrap();
    cfg.aero.tip_loss = true;
    cfg
}

#[test]
fn no_term_loads_a_seed_moving_with_the_air() {
    let seed = Seed::from_config(&all_terms()).unwrap();
    for down in [Vector3::z(), Vector3::new(0.3, -0.2, 0.9).normalize()] {
        let l = seed.aero.loads(&Vector3::zeros(), &Vector3::zeros(), &down);
        assert_eq!(l, Loads::default());
    }
    // ...and every term does load a moving one.
    let u = Vector3::new(-0.9, -0.8, -2.5);
    let w = Vector3::new(0.5, 1.0, 3.3);
    // Flat attitude, gravity along −z_B: the seed descends along its axis.
    let down = -Vector3::z();
    let base = {
        let c = Config {
            mass: all_terms().mass,
            ..Default::default()
        };
        Seed::from_config(&c).unwrap().aero.loads(&u, &w, &down)
    };
    for set in [
        |c: &mut Config| c.aero.terms.set_on("aero.nut_drag", true),
        |c: &mut Config| c.aero.terms.set_on("aero.rod_drag", true),
        |c: &mut Config| c.aero.terms.set_on("aero.spanwise_friction", true),
        |c: &mut Config| c.aero.inflow = InflowKind::Momentum,
    ] {
        let mut c = Config {
            mass: all_terms().mass,
            ..Default::default()
        };
        set(&mut c);
        let l = Seed::from_config(&c).unwrap().aero.loads(&u, &w, &down);
        assert!((l.force - base.force).norm() > 1e-3, "{c:?}");
    }
}

#[test]
fn the_solved_inflow_satisfies_momentum_theory() {
    // The thesis equilibrium state (MODEL §8) held fixed.
    let mut cfg = Config::default();
    cfg.aero.inflow = InflowKind::Momentum;
    let seed = Seed::from_config(&cfg).unwrap();
    let (beta, theta) = (17.023f64.to_radians(), -17.128f64.to_radians());
    let down = Vector3::new(
        beta.cos() * theta.sin(),
        -beta.sin(),
        -beta.cos() * theta.cos(),
    );
    let omega = -3.54054 * down;
    let u = Vector3::new(-0.87175, -0.78482, -2.53600);
    let mut d = Vec::new();
    let (loads, st) = seed.aero.loads_detailed(&u, &omega, &down, &mut d);
    let st = st.expect("a spinning seed has a disk");
    let n = st.n_hat;
    assert!(n.dot(&down) < 0.0 && (n.norm() - 1.0).abs() < 1e-15);
    // T = F_w · n̂ and the momentum balance, to 1e-9.
    assert!((loads.force.dot(&n) / st.thrust - 1.0).abs() < 1e-12);
    let momentum = 2.0 * st.area * st.v_i * (st.axial - st.v_i);
    assert!(
        (momentum / st.thrust - 1.0).abs() < 1e-9,
        "T = {} but 2 A v_i (V - v_i) = {momentum}",
        st.thrust
    );
    // The windmill-brake state, V ≥ 2 v_h, with v_i about a tenth of V.
    let vh = (st.thrust / (2.0 * st.area)).sqrt();
    assert!(st.axial > 2.0 * vh);
    assert!(
        st.v_i / st.axial > 0.05 && st.v_i / st.axial < 0.2,
        "{}",
        st.v_i / st.axial
    );
    // The disk: the tip's distance from the spin axis through G.
    let (tx, ty) = seed.geometry.tip();
    let tip = Vector3::new(tx, ty, 0.0) - seed.mass.cg_c;
    assert!(((tip - tip.dot(&n) * n).norm() - st.r_d).abs() < 1e-14);
    // The strips saw the air moving at −v_i n̂: inflow off, that velocity
    // added by hand, gives the same wing force.
    let plain = Seed::from_config(&Config::default()).unwrap();
    let by_hand = plain.aero.loads(&(u + st.v_i * n), &omega, &down);
    assert!((by_hand.force - loads.force).norm() < 1e-12 * loads.force.norm());
}

#[test]
fn the_empirical_branch_joins_momentum_theory_continuously() {
    let (t, a): (f64, f64) = (3.0, 2.0);
    let vh = (t / (2.0 * a)).sqrt();
    let v = |x: f64| induced_velocity(t, a, x * vh) / vh;
    for x0 in [1.5, 0.0] {
        let (lo, hi) = (v(x0 - 1e-9), v(x0 + 1e-9));
        assert!((lo - hi).abs() < 1e-8, "jump at V/v_h = {x0}: {lo} vs {hi}");
    }
    // At V = 2 v_h momentum theory has a square-root slope: the gap closes
    // as sqrt(δ), and from both sides to 1.
    for d in [1e-6, 1e-10] {
        let (lo, hi) = (v(2.0 - d), v(2.0 + d));
        assert!((lo - 1.0).abs() < 4.0 * d, "{lo}");
        assert!((hi - 1.0).abs() < 2.0 * d.sqrt(), "{hi}");
    }
    assert!((v(2.0) - 1.0).abs() < 1e-12 && (v(0.0) - 1.0).abs() < 1e-12);
    assert!((v(1.5) - 2.5).abs() < 1e-12);
    // Momentum theory exactly on its branches (windmill brake and climb).
    for x in [2.5, 4.0, 30.0] {
        let vi = v(x) * vh;
        let vv = x * vh;
        assert!(
            (2.0 * a * vi * (vv - vi) / t - 1.0).abs() < 1e-12,
            "x = {x}"
        );
    }
    let vi = v(-1.0) * vh;
    assert!((2.0 * a * vi * (vi + vh) / t - 1.0).abs() < 1e-12);
    assert_eq!(induced_velocity(-1.0, a, 3.0), 0.0);
}

#[test]
fn prandtl_factor_is_one_inside_and_vanishes_at_the_tip() {
    let tl = TipLoss {
        n_hat: Vector3::z(),
        r_d: 2.0,
        blades: 1.0,
        offset: Vector3::zeros(),
    };
    let wind = Vector3::new(1.0, 0.0, 0.3);
    let f = |r: f64| tl.factor(&Vector3::new(r, 0.0, 0.4), &wind);
    assert!((f(0.05) - 1.0).abs() < 1e-12);
    let mut prev = 1.0;
    for k in 1..100 {
        let x = f(2.0 * k as f64 / 100.0);
        assert!(x <= prev && x > 0.0, "not decreasing at {k}");
        prev = x;
    }
    assert!(f(1.9999) < 0.02, "{}", f(1.9999));
    assert_eq!(f(2.0), 0.0);
    // The closed form at one point: r = 1, sin φ = 0.3/|W|.
    let sphi = 0.3 / wind.norm();
    let want = 2.0 / PI * (-(2.0 - 1.0) / (2.0 * sphi)).exp().acos();
    assert!((f(1.0) - want).abs() < 1e-15);
}

/// Issue 41: the switches of the optional terms are declared once, each in
/// its term's file (`config::term_switches`). Each one's values are valid and do what they
/// say (on, the term is built for the thesis seed with a rod; off, it is
/// not), and the `samara-plus` preset turns on exactly these.
#[test]
fn every_declared_switch_turns_its_term_on_and_off() {
    let switches = samara::config::term_switches();
    let keys: Vec<&str> = switches.iter().map(|t| t.key).collect();
    assert_eq!(
        keys,
        [
            "aero.nut_drag",
            "aero.rod_drag",
            "aero.spanwise_friction",
            "aero.inflow"
        ]
    );
    for t in switches {
        let on = Config::default()
            .with_overrides(&[&t.set_on(), "geometry.rod.enabled=true"])
            .unwrap();
        let off = Config::default()
            .with_overrides(&[&format!("{}={}", t.key, t.off), "geometry.rod.enabled=true"])
            .unwrap();
        assert!(
            Seed::from_config(&on).unwrap().aero.terms.any(),
            "{}",
            t.key
        );
        assert!(
            !Seed::from_config(&off).unwrap().aero.terms.any(),
            "{}",
            t.key
        );
    }
    let plus = Config::preset("samara-plus").unwrap();
    for t in switches.iter().filter(|t| t.is_flag()) {
        assert!(plus.aero.terms.is_on(t.key), "{}", t.key);
    }
    assert_eq!(plus.aero.inflow, InflowKind::Momentum);
    assert!(!plus.aero.tip_loss);
}
