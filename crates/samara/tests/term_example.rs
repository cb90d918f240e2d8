//! Issue 41, item 8: a new optional term written once, in this file alone,
//! as ARCHITECTURE.md's "A new physics term" says (in the library it is
//! this file's contents in `model/terms/` and a `mod` line in
//! `model/terms/mod.rs`). It declares its switch and coefficient
//! (`config::TERMS`) and its physics (`model::terms::ADDED`); nothing else
//! names it, and the configuration, the one validation, the rotor check,
//! the `samara-plus` preset, the lists of terms and the time simulation
//! all take it up.
//!
//! The term is a linear drag on G, `F = −k m u` (no moment), with the rate
//! `k` its coefficient: a body under gravity and this drag alone falls at
//! `w(t) = (g/k)(1 − e^{−k t})` (Stokes's law for a point mass; any
//! mechanics text), which the flight must reproduce.

use linkme::distributed_slice;
use nalgebra::Vector3;
use samara::config::{term_switches, Coefficient, Config, MethodKind, TermSwitch, TERMS};
use samara::flight::dynamics::{Dynamics, State};
use samara::flight::integrate::{run, Control, Tolerances};
use samara::model::aero::Loads;
use samara::model::terms::{added_kinds, AddedKind, AddedTerm, ADDED};
use samara::Seed;
use std::sync::Arc;

/// The term's data: the drag per unit velocity, `k m` [√(g/c) of mass].
#[derive(Debug, Clone, PartialEq)]
struct LinearDrag {
    per_velocity: f64,
}

impl AddedTerm for LinearDrag {
    fn add(&self, u: &Vector3<f64>, _: &Vector3<f64>, _: &Vector3<f64>, loads: &mut Loads) {
        loads.force -= self.per_velocity * u;
    }
}

#[distributed_slice(TERMS)]
static SWITCH: TermSwitch = TermSwitch {
    key: "aero.example_drag",
    on: "true",
    off: "false",
    name: "example drag",
    column: ("ex", 3),
    coefficients: &[Coefficient {
        key: "aero.example_rate",
        default: 0.25,
    }],
    shown: 5,
};

#[distributed_slice(ADDED)]
static KIND: AddedKind = AddedKind {
    key: "aero.example_drag",
    rotor: false,
    summed: 9,
    on: |c, _| c.terms.is_on("aero.example_drag"),
    // The seed's mass is 1 in the thesis's units (masses over the seed's).
    build: |b| {
        Arc::new(LinearDrag {
            per_velocity: b.cfg.terms.coefficient("aero.example_rate"),
        })
    },
};

fn config(sets: &[&str]) -> samara::Result<Config> {
    Config::default().with_overrides(sets)
}

#[test]
fn its_keys_are_read_checked_and_written_like_any_others() {
    let cfg = config(&["aero.example_drag=true", "aero.example_rate=0.5"]).unwrap();
    assert!(cfg.aero.terms.is_on("aero.example_drag"));
    assert_eq!(cfg.aero.terms.coefficient("aero.example_rate"), 0.5);
    // Off, at its default, unless set.
    let d = Config::default();
    assert!(!d.aero.terms.is_on("aero.example_drag"));
    assert_eq!(d.aero.terms.coefficient("aero.example_rate"), 0.25);
    // The one validation refuses a negative coefficient, by its key.
    let e = config(&["aero.example_rate=-1"]).unwrap_err().to_string();
    assert!(e.starts_with("aero.example_rate = -1"), "{e}");
    let e = config(&["aero.example_drag=2"]).unwrap_err().to_string();
    assert!(e.starts_with("aero.example_drag: invalid type"), "{e}");
    // Written in config.toml after the declared terms before it, and
    // read back the same.
    let text = toml::to_string(&cfg).unwrap();
    let at = |k: &str| text.find(k).unwrap_or_else(|| panic!("{k} in\n{text}"));
    assert!(at("spanwise_cf =") < at("example_drag = true"));
    assert!(at("example_drag = true") < at("example_rate = 0.5"));
    assert!(at("example_rate = 0.5") < at("inflow ="));
    assert_eq!(Config::from_toml_str(&text, None).unwrap(), cfg);
}

#[test]
fn the_lists_of_terms_and_the_rotor_check_take_it_up() {
    let keys: Vec<&str> = term_switches().iter().map(|t| t.key).collect();
    assert_eq!(
        keys,
        [
            "aero.nut_drag",
            "aero.rod_drag",
            "aero.spanwise_friction",
            "aero.example_drag",
            "aero.inflow"
        ]
    );
    assert_eq!(added_kinds().last().unwrap().key, "aero.example_drag");
    // `samara-plus` turns every declared switch on.
    let plus = Config::preset("samara-plus").unwrap();
    assert!(plus.aero.terms.is_on("aero.example_drag"));
    // Declared for one wing only: a rotor refuses it by its key.
    let e = Seed::from_config(&config(&["rotor.wings=2", "aero.example_drag=true"]).unwrap())
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("aero.example_drag = true"), "{e}");
}

#[test]
fn a_body_with_only_this_term_falls_as_stokes_law_predicts() {
    let k = 0.5;
    let cfg = config(&["aero.example_drag=true", &format!("aero.example_rate={k}")]).unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    assert_eq!(seed.aero.terms.added.len(), 1);
    // The wing carries no load, and the attitude cannot change.
    let mut seed = seed.with_inertia(seed.mass.inertia_b * 1e12);
    seed.aero.wing = false;
    // g along +z_lab (down) in units of g, on the seed's dynamic mass
    // (which is 1 with no added mass) and net weight.
    let (m, wt) = (seed.dyn_mass, seed.net_weight);
    let y0 = State {
        x_lab: Vector3::zeros(),
        u_lab: Vector3::zeros(),
        q: [0.0, 0.0, 1.0, 0.0],
        omega_body: Vector3::zeros(),
    }
    .to_vec();
    let tol = Tolerances {
        rtol: 0.0,
        atol: 0.0,
    };
    let mut sys = Dynamics::new(&seed);
    let mut worst: f64 = 0.0;
    run(&mut sys, MethodKind::Rk4, 0.0, y0, 0.01, 20.0, tol, |p| {
        let s = State::from_vec(&p.y);
        let exact = wt / k * (1.0 - (-k / m * p.t).exp());
        worst = worst.max((s.u_lab.z - exact).abs() / (wt / k));
        Control::Continue
    });
    // RK4 at dt = 0.01 on a rate of 0.5: a local error of (k dt)⁵/120,
    // 2.6e-15 a step; what is left is rounding.
    assert!(worst < 1e-12, "error {worst:e} of the terminal speed");
}
