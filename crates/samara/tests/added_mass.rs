//! The fluid's added mass (MODEL §15.5): it joins the mass matrix, so it
//! leaves every equilibrium where it was and moves the eigenvalues.
//!
//! Sources: the added mass of a flat plate per unit span, `π ρ c² / 4`
//! across it, and of a sphere, half the fluid it displaces (Newman 1977,
//! *Marine Hydrodynamics*, §4.13 and §4.7); the plate's planform from MODEL
//! §3.2, whose `∫ c² dy` is integrated here in closed form.

use nalgebra::Vector3;
use samara::config::Config;
use samara::flight::dynamics::{Dynamics, State};
use samara::flight::integrate::OdeSystem;
use samara::stability::steady::{self, Reduced, Z};
use samara::Seed;
use std::f64::consts::PI;

/// A flat two-winged rotor of the thesis planform in a fluid half as dense
/// as the seed's material, with the sinusoidal polar (no lift across a
/// plate falling face-on, so that falling flat without spin is an
/// equilibrium), and 2000 strips whose edges meet the planform's kink.
fn flat_rotor(added: &str) -> Seed {
    let text = format!(
        "[fluid]\ndensity_ratio = 2.0\nadded_mass = \"{added}\"\n\
         [rotor]\nwings = 2\n[aero]\npolar = \"sinusoidal\"\nstrips = 2000\n"
    );
    Seed::from_config(&Config::from_toml_str(&text, None).unwrap()).unwrap()
}

/// The face-on terminal fall: `u_B = (0, 0, −w)` with the weight balanced,
/// found by bisection on the heave rate.
fn face_on_fall(seed: &Seed) -> Z {
    let at = |w: f64| Z::from_column_slice(&[0.0, 0.0, -w, 0.0, 0.0, 0.0, 0.0, 0.0, -1.0]);
    let rate = |w: f64| Reduced { seed }.eval(0.0, &at(w)).0[2];
    let (mut lo, mut hi) = (1e-6, 50.0);
    assert!(rate(lo) < 0.0 && rate(hi) > 0.0);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if rate(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    at(0.5 * (lo + hi))
}

#[test]
fn a_flat_plates_heave_mode_gains_exactly_its_added_mass() {
    let (off, on) = (flat_rotor("off"), flat_rotor("on"));
    // The closed form: two wings of `π/4 ∫ c² dy` each (MODEL §3.2's
    // trapezium from chord 2 r_n to 1, then the quarter circle of radius 1,
    // whose `∫ (1 − t²) dt = 2/3`) and the nut, an oblate spheroid of
    // semi-axes (r_n, r_n, h_n), adding half its volume.
    let g = &off.geometry;
    let (a, h, ys) = (2.0 * g.r_n, g.h, g.y_star);
    let c2 = ys * (a * a + a * h + h * h / 3.0) + 2.0 / 3.0;
    let pod = 0.5 * 4.0 / 3.0 * PI * g.r_n * g.r_n * g.h_n;
    let m_a = 2.0 * PI / 4.0 * c2 + pod;
    let am = on.added_mass.as_ref().expect("on");
    assert!(
        ((am.strips + am.pod) / m_a - 1.0).abs() < 1e-6,
        "{} vs {m_a}",
        am.strips + am.pod
    );
    // The fall is the same with and without it, and is an equilibrium.
    let (z_off, z_on) = (face_on_fall(&off), face_on_fall(&on));
    assert!((z_off[2] - z_on[2]).abs() < 1e-12);
    let (rates, _) = Reduced { seed: &on }.eval(0.0, &z_on);
    assert!(rates.norm() < 1e-9, "not an equilibrium: {rates}");
    // Heave decouples from every other motion, so its eigenvalue is the
    // Jacobian's (2, 2) entry; the fluid divides it by `(m + m_a)/m`. (Its
    // row's entry 8, the weight's response to `|g|`, is the trivial mode's
    // direction off the unit sphere, which nothing feeds.)
    let j_off = steady::reduced_jacobian(&off, &z_off);
    let j_on = steady::reduced_jacobian(&on, &z_on);
    for j in [&j_off, &j_on] {
        for k in (0..9).filter(|&k| k != 2) {
            assert!(j[(k, 2)].abs() < 1e-7, "fed from heave at {k}");
            assert!(k == 8 || j[(2, k)].abs() < 1e-7, "feeds heave at {k}");
        }
        assert!(j.row(8).norm() < 1e-9);
    }
    let m = off.dyn_mass;
    let (l_off, l_on) = (j_off[(2, 2)], j_on[(2, 2)]);
    assert!(l_off < 0.0);
    assert!(
        (l_on / l_off - m / (m + m_a)).abs() < 1e-6,
        "{l_on} / {l_off} against {}",
        m / (m + m_a)
    );
}

fn rabault(added: &str) -> Seed {
    rabault_case(added).1
}

fn rabault_case(added: &str) -> (Config, Seed) {
    let mut cfg = Config::from_file(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/seeds/rabault2019.toml"
        )),
        None,
    )
    .unwrap();
    cfg.fluid.added_mass = match added {
        "on" => samara::config::AddedMassRule::On,
        "off" => samara::config::AddedMassRule::Off,
        _ => samara::config::AddedMassRule::Auto,
    };
    let seed = Seed::from_config(&cfg).unwrap();
    (cfg, seed)
}

#[test]
fn the_default_turns_it_on_in_water_and_off_in_air() {
    assert!(rabault("auto").added_mass.is_some());
    assert!(Seed::from_config(&Config::default())
        .unwrap()
        .added_mass
        .is_none());
}

#[test]
fn a_curved_rotor_in_water_keeps_its_equilibrium_and_changes_its_eigenvalues() {
    let ((cfg, off), on) = (rabault_case("off"), rabault("on"));
    let eq = steady::solve_case(&off, &cfg, 30.0).unwrap();
    // The same unknowns balance the forces with the fluid in the inertia.
    let r = steady::residual(&on, &eq.x);
    assert!(r.norm() < 1e-10, "residual {r}");
    let (s_off, s_on) = (steady::stability(&off, &eq), steady::stability(&on, &eq));
    let least = |s: &steady::Stability| {
        s.eigenvalues
            .iter()
            .map(|e| e[0])
            .fold(f64::NEG_INFINITY, f64::max)
    };
    // Four times the seed's mass in the fluid along the wing normal: every
    // mode is slower. The fastest decays at −4.0 without it and −1.0 with
    // it (in 1/time unit at the shipped calibration): more than halved.
    let fastest = |s: &steady::Stability| {
        s.eigenvalues
            .iter()
            .map(|e| e[0])
            .fold(f64::INFINITY, f64::min)
    };
    assert!(
        fastest(&s_on) > 0.5 * fastest(&s_off),
        "{} vs {}",
        fastest(&s_on),
        fastest(&s_off)
    );
    assert!((least(&s_on) - least(&s_off)).abs() > 1e-4);
}

#[test]
fn the_time_simulation_and_the_body_frame_system_agree_with_added_mass() {
    let seed = rabault("on");
    let (u, w) = (
        Vector3::new(0.03, -0.02, -0.25),
        Vector3::new(0.05, 0.02, 0.3),
    );
    // An attitude turned off the upright one; G's lab velocity from u_B.
    let q = [0.9, 0.1, 0.3, -0.2];
    let n = q.iter().map(|v: &f64| v * v).sum::<f64>().sqrt();
    let q = q.map(|v| v / n);
    let r = samara::flight::dynamics::rotation(&q);
    let state = State {
        x_lab: Vector3::zeros(),
        u_lab: r * u,
        q,
        omega_body: w,
    };
    let (d, _) = Dynamics::new(&seed).eval(0.0, &state.to_vec());
    let down = Vector3::new(r[(2, 0)], r[(2, 1)], r[(2, 2)]);
    let z = Z::from_column_slice(&[u.x, u.y, u.z, w.x, w.y, w.z, down.x, down.y, down.z]);
    let (dz, _) = Reduced { seed: &seed }.eval(0.0, &z);
    // Lab acceleration = R (du_B/dt + ω × u_B).
    let acc = Vector3::new(d[3], d[4], d[5]);
    let du = Vector3::new(dz[0], dz[1], dz[2]);
    assert!((r.transpose() * acc - (du + w.cross(&u))).norm() < 1e-12);
    for k in 0..3 {
        assert!((d[10 + k] - dz[3 + k]).abs() < 1e-12);
    }
}
