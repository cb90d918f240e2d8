//! Rotors of several wings (MODEL §14) against exact checks and a second
//! computation written here.
//!
//! Sources: MODEL §14.4's exact checks — the CG on the nut's axis for
//! `N ≥ 2`, transverse isotropy `I_xx = I_yy` for `N ≥ 3`, a non-spinning
//! fall under a drag-only polar, and `N = 1` the single wing; the mass
//! properties summed again over the outline's triangles with every vertex
//! turned into place (so no tensor is rotated as the library does); the
//! loads of one wing through the rotor's frame transform against the
//! single-wing loop; the terminal speed `W = ½ w² C_D S` of a drag-only
//! fall.

use nalgebra::{Matrix3, Vector3};
use samara::config::Config;
use samara::flight::sim::{run, NoObserver};
use samara::model::aero::{Aero, Strips, WingPanel, Wings};
use samara::stability::steady;
use samara::Seed;

/// A wing narrow at the root (so up to four fit about the nut), with a
/// vein and a nut round in the wing plane (so that three wings make an
/// isotropic rotor): synthetic numbers, not a real seed.
const NARROW: &str = r#"
[measured]
source = "synthetic: a wing narrow at the root, for the rotor checks"
outline_mm = [[-1.5, 0], [1.5, 0], [1.5, 2], [1, 3.5], [4, 12], [4, 25], [2, 30], [-1, 30], [-1, 3.5], [-1.5, 2]]
mass_mg = 50
nut_length_mm = 3
nut_width_mm = 3
nut_thickness_mm = 2
nut_mass_mg = 30
vein_diameter_mm = 0.3
vein_share = 0.3
wing_thickness_mm = 0.1
"#;

fn narrow(wings: u32, dihedral_deg: f64) -> Config {
    Config::from_toml_str(
        &format!("{NARROW}\n[rotor]\nwings = {wings}\ndihedral_deg = {dihedral_deg}\n"),
        None,
    )
    .unwrap()
}

/// `∫ r rᵀ dm` of a uniform triangle of mass `m` with vertices `v`.
fn triangle_second_moment(m: f64, v: [Vector3<f64>; 3]) -> Matrix3<f64> {
    let s = v[0] + v[1] + v[2];
    let sum: Matrix3<f64> = v.iter().map(|p| p * p.transpose()).sum();
    m / 12.0 * (sum + s * s.transpose())
}

/// Mass, first moment and `∫ r rᵀ dm` of a polygon lamina of areal
/// density `sigma` (signed fan from the polygon's first vertex), every
/// vertex put in place by the rigid motion `at` first.
fn lamina(
    poly: &[[f64; 2]],
    sigma: f64,
    at: &dyn Fn(Vector3<f64>) -> Vector3<f64>,
) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let (mut m, mut first, mut j) = (0.0, Vector3::zeros(), Matrix3::zeros());
    if poly.len() < 3 {
        return (m, first, j);
    }
    let v = |p: [f64; 2]| Vector3::new(p[0], p[1], 0.0);
    let o = poly[0];
    for i in 1..poly.len() - 1 {
        let (p, q) = (poly[i], poly[i + 1]);
        let a = 0.5 * ((p[0] - o[0]) * (q[1] - o[1]) - (q[0] - o[0]) * (p[1] - o[1]));
        let (ov, pv, qv) = (at(v(o)), at(v(p)), at(v(q)));
        let mt = sigma * a;
        m += mt;
        first += mt * (ov + pv + qv) / 3.0;
        j += triangle_second_moment(mt, [ov, pv, qv]);
    }
    (m, first, j)
}

/// The part of a polygon with `keep(p) >= 0` for the affine `keep`
/// (Sutherland–Hodgman against one line).
fn clip(poly: &[[f64; 2]], keep: &dyn Fn([f64; 2]) -> f64) -> Vec<[f64; 2]> {
    let mut out = Vec::new();
    for i in 0..poly.len() {
        let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
        let (a, b) = (keep(p), keep(q));
        if a >= 0.0 {
            out.push(p);
        }
        if (a >= 0.0) != (b >= 0.0) {
            let t = a / (a - b);
            out.push([p[0] + t * (q[0] - p[0]), p[1] + t * (q[1] - p[1])]);
        }
    }
    out
}

/// The rotor's mass properties summed independently: the lamina by
/// triangles, the nut ellipsoid and the vein rod by their closed forms,
/// each wing's vertices and vein ends turned into place.
fn by_triangles(cfg: &Config, seed: &Seed) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let one = Seed::from_config(&Config {
        rotor: Default::default(),
        ..cfg.clone()
    })
    .unwrap();
    let sp = seed.geometry.specimen().unwrap();
    let mp = &one.mass;
    let (m_lam, m_vein) = (mp.m_wing_quarter, mp.m_rod);
    let area = |poly: &[[f64; 2]]| {
        (0..poly.len())
            .map(|i| {
                let (p, q) = (poly[i], poly[(i + 1) % poly.len()]);
                0.5 * (p[0] * q[1] - q[0] * p[1])
            })
            .sum::<f64>()
    };
    let sigma = m_lam / (area(&sp.outline) - area(&sp.nut_part));
    let [ax, ay, az] = sp.nut_axes;
    let m_nut = mp.m_nut;
    // The nut: J of an ellipsoid is m/5 diag(a², b², c²).
    let mut m = m_nut;
    let mut first = Vector3::zeros();
    let mut j = Matrix3::from_diagonal(&Vector3::new(ax * ax, ay * ay, az * az)) * m_nut / 5.0;
    let rotor = &seed.geometry.rotor;
    // The fold: the part beyond y_f turned by its angle about the line
    // y = y_f across the wing (none: beyond the tip).
    let (y_f, fold) = match rotor.fold() {
        Some(f) => (f.y, f.angle),
        None => (f64::INFINITY, 0.0),
    };
    let (sf, cf) = fold.sin_cos();
    let bend = |p: Vector3<f64>| {
        if p.y <= y_f {
            p
        } else {
            let (dy, z) = (p.y - y_f, p.z);
            Vector3::new(p.x, y_f + cf * dy - sf * z, sf * dy + cf * z)
        }
    };
    for r in &rotor.axes {
        let at = |p: Vector3<f64>| r * bend(p);
        let inner = clip(&sp.outline, &|p| y_f - p[1]);
        let outer = clip(&sp.outline, &|p| p[1] - y_f);
        for (poly, s) in [(&inner, sigma), (&outer, sigma), (&sp.nut_part, -sigma)] {
            let (mw, fw, jw) = lamina(poly, s, &at);
            m += mw;
            first += fw;
            j += jw;
        }
        if let Some(v) = sp.vein {
            // A solid rod along its wing's span: J = m/12 L² s sᵀ about its
            // centre plus the cross-section's m d²/16 in the two normal
            // directions, then shifted to its centre; in two pieces about
            // the fold.
            let (lo, hi) = (v.y - 0.5 * v.length, v.y + 0.5 * v.length);
            let mut pieces = vec![(lo, hi.min(y_f))];
            if hi > y_f {
                pieces.push((y_f, hi));
            }
            for (a, b) in pieces {
                let mp = m_vein * (b - a) / v.length;
                let mid = Vector3::new(v.x, 0.5 * (a + b), 0.0);
                let c = at(mid);
                let s = at(mid + Vector3::y() * 1e-3 * (b - a)) - c;
                let s = s / s.norm();
                let l = b - a;
                let jc = mp * l * l / 12.0 * s * s.transpose()
                    + mp * v.diameter * v.diameter / 16.0
                        * (Matrix3::identity() - s * s.transpose());
                m += mp;
                first += mp * c;
                j += jc + mp * c * c.transpose();
            }
        }
    }
    let inertia_o = Matrix3::identity() * j.trace() - j;
    (m, first / m, inertia_o)
}

#[test]
fn mass_properties_of_two_and_three_wings_match_a_sum_over_triangles() {
    let folded = |n: u32, d: f64, station: f64, fold: f64| {
        Config::from_toml_str(
            &format!(
                "{NARROW}\n[rotor]\nwings = {n}\ndihedral_deg = {d}\nfold_station = {station}\nfold_deg = {fold}\n"
            ),
            None,
        )
        .unwrap()
    };
    for (n, d, station, fold) in [
        (2, 0.0, 0.5, 0.0),
        (2, 25.0, 0.5, 0.0),
        (3, 0.0, 0.5, 0.0),
        (3, 20.0, 0.5, 0.0),
        (4, -10.0, 0.5, 0.0),
        (1, 0.0, 0.6, 30.0),
        // The fold line crossing the vein and cutting the lamina's edges.
        (2, 10.0, 0.45, 35.0),
        (3, 0.0, 0.8, -20.0),
    ] {
        let cfg = folded(n, d, station, fold);
        let seed = Seed::from_config(&cfg).unwrap();
        let (m, cg, inertia_o) = by_triangles(&cfg, &seed);
        let mp = &seed.mass;
        assert!(
            (mp.m_total / m - 1.0).abs() < 1e-13,
            "N {n}: {} vs {m}",
            mp.m_total
        );
        assert!((mp.cg_c - cg).norm() < 1e-13, "N {n}: {} vs {cg}", mp.cg_c);
        let scale = inertia_o.norm();
        assert!(
            (mp.inertia_c - inertia_o).norm() < 1e-12 * scale,
            "N {n} dihedral {d}: {} vs {inertia_o}",
            mp.inertia_c
        );
    }
}

#[test]
fn the_cg_is_on_the_axis_and_three_or_more_wings_are_isotropic() {
    for (n, d) in [(2, 0.0), (2, 30.0), (3, 0.0), (3, 15.0), (4, 40.0)] {
        let seed = Seed::from_config(&narrow(n, d)).unwrap();
        let (cg, i) = (seed.mass.cg_c, seed.mass.inertia_b);
        let l = seed.overall_length();
        assert!(
            cg.x.abs() < 1e-14 * l && cg.y.abs() < 1e-14 * l,
            "N {n}: CG {cg}"
        );
        // A dihedral lifts the CG off the plane, along the axis.
        assert_eq!(cg.z == 0.0, d == 0.0, "N {n} dihedral {d}: CG {cg}");
        if n >= 3 {
            let s = i.norm();
            let (a, b) = (i[(0, 0)], i[(1, 1)]);
            assert!(
                (a - b).abs() < 1e-13 * s,
                "N {n} dihedral {d}: I_xx {a} I_yy {b}"
            );
            assert!(i[(0, 1)].abs() < 1e-13 * s, "N {n}: {i}");
            assert!(i[(0, 2)].abs() < 1e-13 * s && i[(1, 2)].abs() < 1e-13 * s);
        } else {
            // Two wings are not isotropic: the span direction is the easy axis.
            assert!(i[(1, 1)] < 0.5 * i[(0, 0)], "N 2: {i}");
        }
    }
}

#[test]
fn one_wing_through_the_rotor_transform_carries_the_single_wing_loads() {
    // The single-wing loop at G, against the same wing measured from the
    // nut centre and carried to G by the rotor's transform (one wing,
    // identity axes): a second route to the same sums.
    let cfg = Config::preset("thesis-geometry").unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    let cg = seed.mass.cg_c;
    let mut rotor = seed.aero.clone();
    rotor.strips = Strips::with_rule(
        &seed.geometry,
        &Vector3::zeros(),
        cfg.aero.strips,
        cfg.aero.strip_rule,
    )
    .unwrap();
    rotor.wings = Wings {
        panels: vec![WingPanel {
            wing: 0,
            axes: Matrix3::identity(),
            origin: -cg,
            part: 0,
        }],
        parts: vec![rotor.strips.clone()],
        flat: None,
        at_g: false,
    };
    // The seed's own wing is one piece at G, its strips those laid out
    // from the nut centre measured again from G.
    let own = Aero::new(&seed.geometry, &cg, &cfg.aero).unwrap();
    assert!(own.wings.at_g && own.wings.panels.len() == 1);
    assert_eq!(own.strips, rotor.strips);
    for (u, w) in [
        (Vector3::new(0.3, -0.2, -2.6), Vector3::new(0.4, -0.3, 3.2)),
        (Vector3::new(-1.0, 0.5, 1.0), Vector3::new(0.0, 0.0, -1.5)),
    ] {
        let a = seed.aero.loads(&u, &w, &Vector3::z());
        let b = rotor.loads(&u, &w, &Vector3::z());
        let s = a.force.norm() + a.moment.norm();
        assert!((a.force - b.force).norm() < 1e-13 * s, "{a:?} vs {b:?}");
        assert!((a.moment - b.moment).norm() < 1e-13 * s, "{a:?} vs {b:?}");
    }
}

#[test]
fn one_flat_wing_in_a_rotor_section_flies_bit_for_bit_as_without_it() {
    let plain = Config::preset("thesis").unwrap();
    let with = Config::from_toml_str("[rotor]\nwings = 1\ndihedral_deg = 0.0\n", None).unwrap();
    assert_eq!(plain, with);
    // Written out, the default rotor leaves no trace: runs written before
    // rotors existed keep their configuration.
    assert!(!plain.to_toml_string().contains("rotor"));
    let (_, a) = run(&plain, &mut NoObserver).unwrap();
    let (_, b) = run(&with, &mut NoObserver).unwrap();
    assert_eq!(a.final_state, b.final_state);
}

#[test]
fn a_rotor_under_a_drag_only_polar_falls_without_spin_at_its_terminal_speed() {
    // C_L = 0 and C_D = 1.2 at every angle: flat wings cannot drive a spin.
    // (Coned wings can: the spanwise wind is dropped, so a coned wing's
    // drag is normal to it, with a radial part acting off the axis at the
    // quarter-chord line — not an exact zero, so not checked here.)
    let sets = [
        "aero.polar=sinusoidal",
        "aero.sinusoidal.a=0",
        "aero.sinusoidal.b=1.2",
        "aero.sinusoidal.c=0",
        "initial.omega0=0",
        "integrator.t_end=40",
    ];
    for cfg in [
        Config::preset("thesis-geometry")
            .unwrap()
            .with_overrides(&["rotor.wings=2"])
            .unwrap(),
        narrow(3, 0.0),
    ] {
        let cfg = cfg.with_overrides(&sets).unwrap();
        let (seed, r) = run(&cfg, &mut NoObserver).unwrap();
        let f = &r.final_flight;
        assert!(
            f.omega_abs < 1e-9,
            "{} wings spin {}",
            seed.geometry.rotor.wings,
            f.omega_abs
        );
        // W = ½ w² C_D S with S the area the strips carry, all wings.
        let s: f64 = (0..seed.aero.strips.n)
            .map(|j| seed.aero.strips.area(j))
            .sum::<f64>()
            * seed.geometry.rotor.wings as f64;
        // From rest, m dw/dt = W − ½ C_D S w²: w = w_t tanh((W/m) t / w_t).
        let w_t = (2.0 * seed.net_weight / (1.2 * s)).sqrt();
        let w = w_t * (seed.net_weight / seed.dyn_mass * f.t / w_t).tanh();
        assert!((f.w_d / w - 1.0).abs() < 1e-7, "w_d {} vs {w}", f.w_d);
        // Level: the axis stays vertical.
        assert!(
            f.beta.abs() < 1e-9 && f.theta.abs() < 1e-9,
            "{} {}",
            f.beta,
            f.theta
        );
    }
}

#[test]
fn a_symmetric_rotor_autorotates_on_its_axis_without_lateral_motion() {
    for (d, fold) in [(0.0, 0.0), (15.0, 0.0), (10.0f64, 20.0f64)] {
        let cfg = Config::preset("thesis-geometry")
            .unwrap()
            .with_overrides(&[
                "rotor.wings=2".to_string(),
                format!("rotor.dihedral_deg={d}"),
                format!("rotor.fold_deg={fold}"),
            ])
            .unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        let eq = steady::solve_case(&seed, &cfg, 30.0).unwrap();
        let q = eq.quantities(&seed);
        assert!(q.omega > 0.5 && q.w_d > 0.5, "{q:?}");
        // The spin axis is the nut's axis: no sideways motion of the CG
        // (no radius of gyration), the wings cone at their dihedral.
        assert!(
            q.u_body[0].abs() < 1e-9 && q.u_body[1].abs() < 1e-9,
            "{q:?}"
        );
        assert!(q.r_gyration < 1e-9, "{q:?}");
        assert!(
            (q.beta_deg - d).abs() < 1e-7 && q.theta_deg.abs() < 1e-7,
            "{q:?}"
        );
        // λ is read at wing 0's tip, raised with its wing about the nut.
        let (tx, ty) = seed.geometry.tip();
        let (dr, fr) = (d.to_radians(), fold.to_radians());
        // Folded at mid-span: the tip's segment beyond the fold line bent
        // by the fold angle, then the wing raised by the dihedral.
        let y_f = 0.5 * seed.geometry.b;
        let (yy, zz) = (y_f + (ty - y_f) * fr.cos(), (ty - y_f) * fr.sin());
        let tip = Vector3::new(
            tx,
            yy * dr.cos() - zz * dr.sin(),
            yy * dr.sin() + zz * dr.cos(),
        );
        assert!((seed.tip_radius - (tip - seed.mass.cg_c).norm()).abs() < 1e-14);
    }
}

#[test]
fn wings_that_do_not_fit_and_terms_for_one_wing_are_refused_by_key() {
    let base = Config::preset("thesis-geometry").unwrap();
    let err = |sets: &[&str]| match base.with_overrides(sets) {
        Err(e) => e.to_string(),
        Ok(c) => Seed::from_config(&c)
            .map(|_| String::new())
            .unwrap_or_else(|e| e.to_string()),
    };
    for (sets, key) in [
        (&["rotor.wings=0"][..], "rotor.wings = 0"),
        (&["rotor.wings=100"], "rotor.wings = 100"),
        (&["rotor.dihedral_deg=95"], "rotor.dihedral_deg = 95"),
        (&["rotor.dihedral_deg=nan"], "rotor.dihedral_deg"),
        // The thesis wing spans 180° about the nut at its root.
        (&["rotor.wings=3"], "rotor.wings = 3: the wings overlap"),
        (
            &["rotor.fold_station=0", "rotor.fold_deg=20"],
            "rotor.fold_station = 0",
        ),
        (&["rotor.fold_station=1.5"], "rotor.fold_station = 1.5"),
        (&["rotor.fold_deg=120"], "rotor.fold_deg = 120"),
        // 0.1 of the span is inside the nut's radius.
        (
            &["rotor.fold_station=0.1", "rotor.fold_deg=20"],
            "rotor.fold_station = 0.1: puts the fold line",
        ),
        (
            &["rotor.wings=2", "aero.spanwise_friction=true"],
            "aero.spanwise_friction",
        ),
    ] {
        let e = err(sets);
        assert!(e.starts_with(key), "{sets:?}: {e}");
    }
    // Five narrow wings do not fit; four do.
    assert!(Seed::from_config(&narrow(4, 0.0)).is_ok());
    let e = Config::from_toml_str(&format!("{NARROW}\n[rotor]\nwings = 5\n"), None)
        .and_then(|c| Seed::from_config(&c))
        .unwrap_err()
        .to_string();
    assert!(e.contains("at most 4 fit"), "{e}");
    // Nut drag acts on the one nut and stays available.
    assert!(Seed::from_config(
        &base
            .with_overrides(&["rotor.wings=2", "aero.nut_drag=true"])
            .unwrap()
    )
    .is_ok());
}

/// The symmetry of a rotor of `N` equal wings, in its linearisation: the
/// body-frame system `(u, ω, g)` commutes with the turn `S = R_z(2π/N)`
/// applied to each vector, so at an equilibrium on the axis its Jacobian
/// does too. For `N = 2` (`S = diag(−1, −1, 1)`) that decouples the axial
/// motion (`u_z`, `r`) from the lateral; for `N ≥ 3` it makes the lateral
/// block complex-linear as well (it commutes with a quarter turn). The
/// Jacobian is by central differences: checked to 1e-6 of its size.
#[test]
fn a_symmetric_rotors_linearisation_commutes_with_its_turns() {
    let cases = [
        (
            Config::preset("thesis-geometry")
                .unwrap()
                .with_overrides(&["rotor.wings=2", "rotor.dihedral_deg=15"])
                .unwrap(),
            2,
        ),
        (narrow(3, 10.0), 3),
        (narrow(4, 10.0), 4),
    ];
    for (cfg, n) in cases {
        let seed = Seed::from_config(&cfg).unwrap();
        let eq = steady::solve_case(&seed, &cfg, 30.0).unwrap();
        let z = steady::z_of(&eq.x);
        let a = steady::reduced_jacobian(&seed, &z);
        let turn = |angle: f64| {
            let (s, c) = angle.sin_cos();
            let r = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
            let mut m = nalgebra::SMatrix::<f64, 9, 9>::zeros();
            for b in 0..3 {
                m.fixed_view_mut::<3, 3>(3 * b, 3 * b).copy_from(&r);
            }
            m
        };
        let s = turn(2.0 * std::f64::consts::PI / n as f64);
        // The equilibrium itself is on the axis: S z = z.
        assert!((s * z - z).norm() < 1e-9 * z.norm(), "N {n}: {z}");
        let scale = a.norm();
        let c = a * s - s * a;
        assert!(
            c.norm() < 1e-6 * scale,
            "N {n}: |AS - SA| = {} of {scale}",
            c.norm()
        );
        if n >= 3 {
            let q = turn(std::f64::consts::FRAC_PI_2);
            let c = a * q - q * a;
            assert!(
                c.norm() < 1e-6 * scale,
                "N {n}: |AQ - QA| = {} of {scale}",
                c.norm()
            );
        } else {
            // A single wing is not symmetric: its Jacobian does not commute
            // with the half turn (the check can fail).
            let one = Config::preset("thesis").unwrap();
            let s1 = Seed::from_config(&one).unwrap();
            let e1 = steady::solve_case(&s1, &one, 30.0).unwrap();
            let a1 = steady::reduced_jacobian(&s1, &steady::z_of(&e1.x));
            assert!((a1 * s - s * a1).norm() > 1e-2 * a1.norm());
        }
    }
}

/// MODEL §15.7: a rotor coned by construction reads its own dihedral as
/// `β` when it flies upright, so the tumbling limit is taken out of the
/// room the dihedral leaves: `δ + β_max (90° − δ)/90°`.
#[test]
fn the_coning_limit_of_a_rotor_sits_above_its_own_dihedral() {
    use samara::flight::analysis::coning_limit_deg;
    assert_eq!(coning_limit_deg(75.0, 0.0), 75.0);
    assert!(
        (coning_limit_deg(75.0, 10f64.to_radians()) - (10.0 + 75.0 * 80.0 / 90.0)).abs() < 1e-12
    );
    assert!((coning_limit_deg(75.0, (-60f64).to_radians()) - 85.0).abs() < 1e-12);
    assert!((coning_limit_deg(75.0, 90f64.to_radians()) - 90.0).abs() < 1e-12);
    // The three-wing example at a 60° dihedral spins upright with β = 60°
    // exactly; a limit of 50° on the key would call it tumbling, the
    // rotor's own limit (76.7°) does not.
    let base = Config::from_file(
        std::path::Path::new(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../examples/seeds/three-wing-rotor.toml"
        )),
        None,
    )
    .unwrap();
    let cfg = base
        .with_overrides(&["rotor.dihedral_deg=60", "analysis.beta_max_deg=50"])
        .unwrap();
    let (_, r) = run(&cfg, &mut NoObserver).unwrap();
    let w = r.summary.window.as_ref().unwrap();
    assert!(
        (w.max_abs_beta_deg - 60.0).abs() < 1e-6,
        "{}",
        w.max_abs_beta_deg
    );
    assert_eq!(
        r.summary.outcome.as_str(),
        "autorotating",
        "{:?}",
        r.summary.reason
    );
}

/// MODEL §15.6: the momentum inflow and tip loss of MODEL §11 for a rotor.
/// A one-winged rotor (a zero-angle hinge sends it down the rotor's load
/// path) gives the one-wing loads, inflow and tip loss to rounding.
#[test]
fn a_one_winged_rotor_has_the_inflow_and_tip_loss_of_the_single_wing() {
    let physics = "[aero]\ninflow = \"momentum\"\ntip_loss = true\n";
    let single = Seed::from_config(&Config::from_toml_str(physics, None).unwrap()).unwrap();
    let rotor = Seed::from_config(
        &Config::from_toml_str(
            &format!("{physics}[rotor]\n[[rotor.hinges]]\nstation = 0.5\nangle_deg = 0.0\n"),
            None,
        )
        .unwrap(),
    )
    .unwrap();
    assert!(!rotor.aero.wings.at_g && single.aero.wings.at_g);
    let down = steady::gravity(0.29711, -0.29894);
    let omega = -3.54054 * down;
    let u = Vector3::new(-0.87175, -0.78482, -2.53600);
    let (mut d1, mut d2) = (Vec::new(), Vec::new());
    let (l1, s1) = single.aero.loads_detailed(&u, &omega, &down, &mut d1);
    let (l2, s2) = rotor.aero.loads_detailed(&u, &omega, &down, &mut d2);
    let (s1, s2) = (s1.unwrap(), s2.unwrap());
    assert!(
        (s1.v_i - s2.v_i).abs() < 1e-10 * s1.v_i,
        "{} vs {}",
        s1.v_i,
        s2.v_i
    );
    // Both disks reach the wing tip.
    assert!((s1.r_d - s2.r_d).abs() < 1e-13, "{} vs {}", s1.r_d, s2.r_d);
    let close = |a: Vector3<f64>, b: Vector3<f64>| (a - b).norm() < 1e-10 * a.norm();
    assert!(close(l1.force, l2.force), "{} vs {}", l1.force, l2.force);
    assert!(
        close(l1.moment, l2.moment),
        "{} vs {}",
        l1.moment,
        l2.moment
    );
    assert!(close(l1.force, rotor.aero.loads(&u, &omega, &down).force));
    assert_eq!(d1.len(), d2.len());
}

/// A flat two-winged rotor spinning upright: the solved inflow satisfies
/// momentum theory on the disk its wing tips sweep (MODEL §3.2's tip at
/// `(−r_n, b)`), and every strip's tip loss is
/// Prandtl's factor for two blades at its own radius and inflow angle.
#[test]
fn a_two_winged_rotor_has_two_blade_prandtl_tip_loss_on_its_own_disk() {
    let seed = Seed::from_config(
        &Config::from_toml_str(
            "[rotor]\nwings = 2\n[aero]\ninflow = \"momentum\"\ntip_loss = true\n",
            None,
        )
        .unwrap(),
    )
    .unwrap();
    let down = Vector3::new(0.0, 0.0, -1.0);
    let omega = Vector3::new(0.0, 0.0, 3.0);
    let u = Vector3::new(0.0, 0.0, -2.5);
    let mut d = Vec::new();
    let (loads, st) = seed.aero.loads_detailed(&u, &omega, &down, &mut d);
    let st = st.unwrap();
    // The tip, the planform's farthest point from the nut centre here.
    let g = &seed.geometry;
    let n = seed.aero.strips.count;
    let dy = g.b / n as f64;
    let r_d = (g.r_n * g.r_n + g.b * g.b).sqrt();
    assert!((st.r_d - r_d).abs() < 1e-12, "{} vs {r_d}", st.r_d);
    assert!((st.area - std::f64::consts::PI * r_d * r_d).abs() < 1e-12);
    let momentum = 2.0 * st.area * st.v_i * (st.axial - st.v_i);
    assert!((momentum / st.thrust - 1.0).abs() < 1e-9);
    assert!((loads.force.dot(&st.n_hat) / st.thrust - 1.0).abs() < 1e-9);
    for (j, sd) in d.iter().enumerate() {
        let yj = (j as f64 + 0.5) * dy;
        let xj = g.x_le() + 0.25 * g.chord(yj);
        let r = (xj * xj + yj * yj).sqrt();
        let sin_phi = sd.alpha.sin().abs();
        let f = 2.0 / std::f64::consts::PI
            * (-2.0 * (r_d - r) / (2.0 * r * sin_phi))
                .exp()
                .min(1.0)
                .acos();
        assert!(
            (sd.tip_factor - f).abs() < 1e-12,
            "strip {j}: {} vs {f}",
            sd.tip_factor
        );
    }
    assert!(d[n - 1].tip_factor < 0.5 && d[0].tip_factor > 0.999);
}
