//! Blade-element loads against closed forms (MODEL §5).
//!
//! Sources: the planform integrals of MODEL §3.2 evaluated analytically here
//! (trapezium and quarter circle), the strip formulas of MODEL §5 steps 3–8
//! re-implemented in the test through `α` and the lift/drag unit vectors,
//! and the midpoint rule's known convergence orders.

use approx::assert_relative_eq;
use nalgebra::Vector3;
use proptest::prelude::*;
use samara::config::{AeroConfig, Config, GeometryConfig, PolarKind, SinusoidalConfig, StripRule};
use samara::model::aero::{Aero, Loads};
use samara::model::geometry::Geometry;
use samara::model::polar::Polar;
use std::f64::consts::PI;

const CG: [f64; 2] = [-0.018647, 0.191464];

fn geo() -> Geometry {
    Geometry::new(&GeometryConfig::default()).unwrap()
}

fn aero(n: usize, polar: PolarKind) -> Aero {
    let cfg = AeroConfig {
        strips: n,
        polar,
        ..Default::default()
    };
    Aero::new(&geo(), &Vector3::new(CG[0], CG[1], 0.0), &cfg).unwrap()
}

/// Analytic planform integrals over 0 ≤ y ≤ b: `∫c`, `∫y c`, `∫c²`, and
/// `∫ x_qc c` with `x_qc = −r_n + c/4` the quarter-chord line.
fn planform_integrals() -> (f64, f64, f64, f64) {
    let (r_n, big_r): (f64, f64) = (0.3, 0.54);
    let b = 1.0 / (1.0 - big_r);
    let ys = big_r * b;
    let (c0, s) = (2.0 * r_n, (1.0 - 2.0 * r_n) / ys);
    // Trapezium: c = c0 + s y on [0, y*].
    let i_c_t = c0 * ys + s * ys * ys / 2.0;
    let i_yc_t = c0 * ys * ys / 2.0 + s * ys.powi(3) / 3.0;
    let i_c2_t = c0 * c0 * ys + c0 * s * ys * ys + s * s * ys.powi(3) / 3.0;
    // Quarter circle: c = sqrt(1 − u²), u = y − y* on [0, 1]:
    // ∫sqrt(1−u²) = π/4, ∫u sqrt(1−u²) = 1/3, ∫(1−u²) = 2/3.
    let i_c_q = PI / 4.0;
    let i_yc_q = ys * PI / 4.0 + 1.0 / 3.0;
    let i_c2_q = 2.0 / 3.0;
    let i_c = i_c_t + i_c_q;
    let i_yc = i_yc_t + i_yc_q;
    let i_c2 = i_c2_t + i_c2_q;
    let i_xc = -r_n * i_c + i_c2 / 4.0;
    (i_c, i_yc, i_c2, i_xc)
}

#[test]
fn pure_descent_matches_planform_integrals() {
    // u_B = (0, 0, −w), ω = 0: every strip sees α = 90°, so with the
    // sinusoidal polar C_L = 0, C_D = b + c, and the force is
    // ½ w² (b + c) S_p along +z_B.
    let w = 2.5;
    let sin = SinusoidalConfig::default();
    let cd = sin.b + sin.c;
    let cm = -0.01;
    let (i_c, i_yc, i_c2, i_xc) = planform_integrals();
    // MODEL §3.2: planform with the nut's half disk = A_1 + A_2 + π r_n²/2.
    assert_relative_eq!(i_c, 1.583157 + PI * 0.09 / 2.0, max_relative = 1e-6);
    let q = 0.5 * w * w;
    let fz = q * cd * i_c;
    let mx = q * cd * (i_yc - CG[1] * i_c);
    let my = -q * cd * (i_xc - CG[0] * i_c) + q * cm * i_c2;
    let mut d = Vec::new();
    let a = aero(4000, PolarKind::Sinusoidal);
    let l = a
        .loads_detailed(
            &Vector3::new(0.0, 0.0, -w),
            &Vector3::zeros(),
            &Vector3::z(),
            &mut d,
        )
        .0;
    assert!(d.iter().all(|s| (s.alpha - PI / 2.0).abs() < 1e-12));
    assert!(l.force.x.abs() < 1e-12 * fz);
    assert_eq!(l.force.y, 0.0);
    assert_relative_eq!(l.force.z, fz, max_relative = 2e-5);
    assert_relative_eq!(l.moment.x, mx, max_relative = 2e-5);
    assert_relative_eq!(l.moment.y, my, max_relative = 2e-5);
    assert!(l.moment.z.abs() < 1e-12);
    // And the error shrinks as N grows.
    let coarse = aero(250, PolarKind::Sinusoidal).loads(
        &Vector3::new(0.0, 0.0, -w),
        &Vector3::zeros(),
        &Vector3::z(),
    );
    assert!((coarse.force.z - fz).abs() > (l.force.z - fz).abs());
}

#[test]
fn pure_spin_has_no_lift_and_resisting_torque() {
    for polar in [PolarKind::Sinusoidal, PolarKind::Dickinson1999] {
        let mut d = Vec::new();
        for omega in [0.5, 3.0, -2.0] {
            let l = aero(100, polar)
                .loads_detailed(
                    &Vector3::zeros(),
                    &Vector3::new(0.0, 0.0, omega),
                    &Vector3::z(),
                    &mut d,
                )
                .0;
            // The wind lies along the chord everywhere (α = 0 or 180°).
            assert!(
                d.iter().all(|s| s.cl == 0.0 && s.force.z == 0.0),
                "{polar:?}"
            );
            assert_eq!(l.force.z, 0.0);
            assert!(
                l.moment.z * omega < 0.0,
                "{polar:?}: torque must oppose the spin"
            );
        }
    }
}

/// Fits the slope of log(err) against log(N).
fn fitted_order(ns: &[usize], errs: &[f64]) -> f64 {
    let xs: Vec<f64> = ns.iter().map(|&n| (n as f64).ln()).collect();
    let ys: Vec<f64> = errs.iter().map(|e| e.ln()).collect();
    let (mx, my) = (
        xs.iter().sum::<f64>() / xs.len() as f64,
        ys.iter().sum::<f64>() / ys.len() as f64,
    );
    let num: f64 = xs.iter().zip(&ys).map(|(x, y)| (x - mx) * (y - my)).sum();
    let den: f64 = xs.iter().map(|x| (x - mx).powi(2)).sum();
    -num / den
}

fn load_norm(l: &Loads) -> f64 {
    (l.force.norm_squared() + l.moment.norm_squared()).sqrt()
}

fn convergence(u: Vector3<f64>, w: Vector3<f64>) -> f64 {
    let reference = aero(51_200, PolarKind::Sinusoidal).loads(&u, &w, &Vector3::z());
    let ns = [50, 100, 200, 400, 800];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let l = aero(n, PolarKind::Sinusoidal).loads(&u, &w, &Vector3::z());
            load_norm(&Loads {
                force: l.force - reference.force,
                moment: l.moment - reference.moment,
            }) / load_norm(&reference)
        })
        .collect();
    fitted_order(&ns, &errs)
}

#[test]
fn smooth_flow_converges_at_second_order() {
    // A flow whose relative wind vanishes linearly at the tip, so the strip
    // integrand is smooth up to the tip; y* = 0.54 b falls on a strip edge
    // for N a multiple of 50. The midpoint rule is then second order.
    let ry_tip: f64 = 2.173913043478261 - CG[1];
    let (wx, wz) = (0.7, 3.0);
    let u = Vector3::new(wz * ry_tip, 0.3, -wx * ry_tip);
    let w = Vector3::new(wx, 0.0, wz);
    let order = convergence(u, w);
    eprintln!("smooth-flow order {order:.4}");
    assert!((1.9..2.1).contains(&order), "order {order}");
}

#[test]
fn generic_flow_converges_at_order_one_and_a_half() {
    // Near the rounded tip the chord behaves as sqrt(b − y); the midpoint
    // rule on such an endpoint singularity converges as N^-1.5, which
    // dominates the N^-2 of the smooth part for a generic flow.
    let order = convergence(Vector3::new(0.4, -0.8, -2.8), Vector3::new(0.3, 1.0, 3.5));
    eprintln!("generic-flow order {order:.4}");
    assert!((1.35..1.65).contains(&order), "order {order}");
}

fn gauss(n: usize) -> Aero {
    let cfg = AeroConfig {
        strips: n,
        polar: PolarKind::Sinusoidal,
        strip_rule: StripRule::Gauss,
        ..Default::default()
    };
    Aero::new(&geo(), &Vector3::new(CG[0], CG[1], 0.0), &cfg).unwrap()
}

#[test]
fn the_gauss_rule_carries_the_planform_exactly() {
    // Its two points per strip carry the strip's ∫c and ∫y c (the Gauss
    // rule of the measure c dy integrates 1 and y exactly) for any N, and
    // ∫c² shared in proportion.
    let (i_c, i_yc, i_c2, _) = planform_integrals();
    let mut errs = Vec::new();
    for n in [1, 2, 3, 5, 8, 16, 37] {
        let s = &gauss(n).strips;
        assert_eq!((s.n, s.count), (2 * n, n));
        let area: f64 = (0..s.n).map(|j| s.area(j)).sum();
        let first: f64 = (0..s.n).map(|j| s.area(j) * s.y_c[j]).sum();
        assert_relative_eq!(area, i_c, max_relative = 1e-7);
        assert_relative_eq!(first, i_yc, max_relative = 1e-7);
        // Pure descent with the sinusoidal polar: ½ w² (b + c) S_p along z.
        let w = 2.5;
        let l = gauss(n).loads(
            &Vector3::new(0.0, 0.0, -w),
            &Vector3::zeros(),
            &Vector3::z(),
        );
        let cd90 = SinusoidalConfig::default().b + SinusoidalConfig::default().c;
        assert_relative_eq!(l.force.z, 0.5 * w * w * cd90 * i_c, max_relative = 1e-7);
        // ∫c² is not carried exactly (the rule's weight times the chord at
        // its node): its error in the pitching moment about y, the one
        // load that holds it, shrinks as the strips narrow.
        let q = 0.5 * w * w;
        let i_xc = -0.3 * i_c + i_c2 / 4.0;
        let my = -q * cd90 * (i_xc - CG[0] * i_c) + q * AeroConfig::default().cm * i_c2;
        errs.push(((l.moment.y - my) / my).abs());
    }
    assert!(errs.windows(2).skip(2).all(|e| e[1] < e[0]), "{errs:?}");
    assert!(errs[errs.len() - 1] < 1e-4, "{errs:?}");
}

fn gauss_convergence(u: Vector3<f64>, w: Vector3<f64>) -> (f64, f64) {
    let reference = aero(51_200, PolarKind::Sinusoidal).loads(&u, &w, &Vector3::z());
    let ns = [4, 8, 16, 32];
    let errs: Vec<f64> = ns
        .iter()
        .map(|&n| {
            let l = gauss(n).loads(&u, &w, &Vector3::z());
            load_norm(&Loads {
                force: l.force - reference.force,
                moment: l.moment - reference.moment,
            }) / load_norm(&reference)
        })
        .collect();
    (fitted_order(&ns, &errs), errs[2])
}

#[test]
fn the_gauss_rule_converges_at_fourth_order_and_beats_100_midpoint_strips_with_16() {
    // The smooth flow that holds the midpoint rule to second order: the
    // Gauss rule of the measure c dy takes the tip's square root and the
    // kink at y* (a strip edge) into its weights, and what is left is
    // smooth. The reference is the midpoint rule on 51 200 strips.
    let ry_tip: f64 = 2.173913043478261 - CG[1];
    let (wx, wz) = (0.7, 3.0);
    let smooth = (
        Vector3::new(wz * ry_tip, 0.3, -wx * ry_tip),
        Vector3::new(wx, 0.0, wz),
    );
    let (order, _) = gauss_convergence(smooth.0, smooth.1);
    eprintln!("gauss smooth-flow order {order:.4}");
    assert!(order > 3.4, "order {order}");
    // A generic flow crosses α = 90° somewhere along the span, a kink of
    // the load per unit chord inside a strip: second order there, but with
    // a small constant (what `--accuracy fast` relies on).
    let (u, w) = (Vector3::new(0.4, -0.8, -2.8), Vector3::new(0.3, 1.0, 3.5));
    let (order, err16) = gauss_convergence(u, w);
    let reference = aero(51_200, PolarKind::Sinusoidal).loads(&u, &w, &Vector3::z());
    let l = aero(100, PolarKind::Sinusoidal).loads(&u, &w, &Vector3::z());
    let err100 = load_norm(&Loads {
        force: l.force - reference.force,
        moment: l.moment - reference.moment,
    }) / load_norm(&reference);
    eprintln!("gauss generic-flow order {order:.4}: 16 strips {err16:.3e}, 100 midpoint strips {err100:.3e}");
    assert!(order > 1.8, "order {order}");
    assert!(
        err16 < 0.2 * err100,
        "16 Gauss strips {err16:e}, 100 midpoint strips {err100:e}"
    );
}

/// Strip loads from MODEL §5 steps 3–8 written out through α.
fn reference_loads(a: &Aero, u: &Vector3<f64>, w: &Vector3<f64>) -> Loads {
    let s = a.wings.single().unwrap();
    let mut total = Loads::default();
    for j in 0..s.n {
        let r = s.r(j);
        let mut v = u + w.cross(&r);
        v.y = 0.0;
        let wind = -v;
        let speed = wind.norm();
        if speed == 0.0 {
            continue;
        }
        let alpha = wind.z.atan2(wind.x);
        let [cl, cd, cm] = a.polar.at_alpha(alpha);
        let what = wind / speed;
        let lhat = Vector3::new(-what.z, 0.0, what.x);
        let q = 0.5 * speed * speed;
        let f = q * s.chord[j] * s.dy * (cl * lhat + cd * what);
        let m = q * s.chord[j].powi(2) * s.dy * cm * Vector3::y();
        total.force += f;
        total.moment += r.cross(&f) + m;
    }
    total
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 200,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a3a4a),
        .. ProptestConfig::default()
    })]

    /// For random states the loads equal the MODEL's strip sum computed
    /// independently, and the moment equals Σ r_j × f_j + m_j of the
    /// reported strip forces.
    #[test]
    fn loads_match_independent_strip_sum(
        ux in -5.0f64..5.0, uy in -5.0f64..5.0, uz in -5.0f64..5.0,
        wx in -6.0f64..6.0, wy in -6.0f64..6.0, wz in -6.0f64..6.0,
        which in 0usize..3,
    ) {
        let polar = [
            PolarKind::Sinusoidal,
            PolarKind::Dickinson1999,
            PolarKind::Dickinson1999Smooth,
        ][which];
        let a = aero(37, polar);
        let (u, w) = (Vector3::new(ux, uy, uz), Vector3::new(wx, wy, wz));
        let mut d = Vec::new();
        let l = a.loads_detailed(&u, &w, &Vector3::z(), &mut d).0;
        let plain = a.loads(&u, &w, &Vector3::z());
        let r = reference_loads(&a, &u, &w);
        let scale = 1.0 + load_norm(&r);
        // The fast lane loop sums in another order than the detailed loop.
        prop_assert!((plain.force - l.force).norm() <= 1e-13 * scale);
        prop_assert!((plain.moment - l.moment).norm() <= 1e-13 * scale);
        prop_assert!((l.force - r.force).norm() <= 1e-12 * scale);
        prop_assert!((l.moment - r.moment).norm() <= 1e-12 * scale);
        let mut m = Vector3::zeros();
        for (j, s) in d.iter().enumerate() {
            m += a.wings.single().unwrap().r(j).cross(&s.force) + s.pitch_moment * Vector3::y();
        }
        prop_assert!((m - l.moment).norm() <= 1e-12 * scale);
        prop_assert!(l.force.iter().chain(l.moment.iter()).all(|x| x.is_finite()));
    }
}

#[test]
fn table_reproducing_sinusoidal_matches_it() {
    let sin = SinusoidalConfig::default();
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("sin.csv");
    let mut text = String::from("alpha_deg,cl,cd\n");
    for k in -180..=180 {
        let a = (k as f64).to_radians();
        text += &format!(
            "{k},{},{}\n",
            sin.a * (2.0 * a).sin(),
            sin.b - sin.c * (2.0 * a).cos()
        );
    }
    std::fs::write(&path, text).unwrap();
    let tab = Aero::new(
        &geo(),
        &Vector3::new(CG[0], CG[1], 0.0),
        &AeroConfig {
            polar: PolarKind::Table,
            table: Some(path.clone()),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(tab.polar, Polar::Table(_)));
    let ana = aero(100, PolarKind::Sinusoidal);
    for (u, w) in [
        (Vector3::new(0.4, -0.8, -2.8), Vector3::new(0.3, 1.0, 3.5)),
        (Vector3::new(1.0, 0.0, -1.0), Vector3::new(0.0, 0.0, 1.0)),
        (Vector3::new(-2.0, 0.5, 0.3), Vector3::new(-1.0, 2.0, -0.5)),
    ] {
        let (lt, la) = (
            tab.loads(&u, &w, &Vector3::z()),
            ana.loads(&u, &w, &Vector3::z()),
        );
        let rel = load_norm(&Loads {
            force: lt.force - la.force,
            moment: lt.moment - la.moment,
        }) / load_norm(&la);
        assert!(rel < 1e-3, "relative difference {rel}");
    }
    // Through the configuration, too.
    let cfg = Config::default()
        .with_overrides(&[
            "aero.polar=table".to_string(),
            format!("aero.table=\"{}\"", path.display()),
        ])
        .unwrap();
    let seed = samara::Seed::from_config(&cfg).unwrap();
    assert_eq!(seed.aero.polar.name(), "table");
}
