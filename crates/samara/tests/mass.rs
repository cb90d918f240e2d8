//! Mass properties against published and independent values.
//!
//! Sources: docs/MODEL.md §4.1–4.3 (nominal exact values, checked there by
//! quadrature and Monte Carlo), thesis Table 2.1 (masses and CG, printed to
//! 4 decimals), and a test-only slicing quadrature written here from the
//! definitions (`∫ r rᵀ dm` over each solid), sharing no code with the
//! production closed forms.

use approx::assert_relative_eq;
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use samara::config::{Config, GeometryConfig};
use samara::model::geometry::Geometry;
use samara::model::mass::{parallel_axis, with_rod_mass_fraction, MassProperties};

fn nominal() -> MassProperties {
    MassProperties::exact(&Geometry::new(&GeometryConfig::default()).unwrap())
}

#[test]
fn nominal_masses_and_cg_match_model_4_1_and_4_2() {
    let m = nominal();
    // MODEL §4.1, to the printed digits.
    assert!((m.m_wing_quarter - 0.0027489).abs() < 5e-8);
    assert!((m.m_wing_trapezium - 0.0027922).abs() < 5e-8);
    assert!((m.m_nut - 0.0497628).abs() < 5e-8);
    assert!((m.m_rod - 0.0061466).abs() < 5e-8);
    assert!((m.m_total - 0.0614505).abs() < 5e-8);
    assert!((m.volume - 0.0565332).abs() < 5e-8);
    // MODEL §4.2.
    assert!((m.cg_c.x - -0.018647).abs() < 5e-7);
    assert!((m.cg_c.y - 0.191464).abs() < 5e-7);
    assert_eq!(m.cg_c.z, 0.0);
}

#[test]
fn thesis_table_2_1_to_its_printed_digits() {
    let m = nominal();
    let r4 = |v: f64| (v * 1e4).round() / 1e4;
    assert_eq!(r4(m.m_wing_quarter), 0.0027);
    assert_eq!(r4(m.m_wing_trapezium), 0.0028);
    assert_eq!(r4(m.m_nut), 0.0498);
    assert_eq!(r4(m.m_rod), 0.0061);
    assert_eq!(r4(m.m_total), 0.0615);
    assert_eq!(r4(m.cg_c.x), -0.0186);
    assert_eq!(r4(m.cg_c.y), 0.1915);
}

#[test]
fn nominal_inertia_matches_model_4_3() {
    let m = nominal();
    let i = m.inertia_b;
    for (got, want) in [
        (i[(0, 0)], 0.0139158),
        (i[(0, 1)], 0.00060569),
        (i[(1, 0)], 0.00060569),
        (i[(1, 1)], 0.0020607),
        (i[(2, 2)], 0.0156290),
        (i[(0, 2)], 0.0),
        (i[(1, 2)], 0.0),
    ] {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
    assert!((m.principal.i_py - 0.0020299).abs() < 1e-6);
    assert!((m.principal.i_px - 0.0139466).abs() < 1e-6);
    assert!((m.principal.i_pz - 0.0156290).abs() < 1e-6);
    assert!((m.principal.gamma_deg - 2.917).abs() < 0.01);
}

#[test]
fn thesis_preset_imposes_table_2_2() {
    // MODEL §4.6: in B axes I_xx = 0.0195904, I_yy = 0.0022096, I_zz = 0.0215, I_xy = +0.0030194.
    let seed = samara::Seed::from_config(&Config::preset("thesis").unwrap()).unwrap();
    let i = seed.mass.inertia_b;
    assert!((i[(0, 0)] - 0.0195904).abs() < 1e-7);
    assert!((i[(1, 1)] - 0.0022096).abs() < 1e-7);
    assert!((i[(2, 2)] - 0.0215).abs() < 1e-12);
    assert!((i[(0, 1)] - 0.0030194).abs() < 1e-7);
    assert!((seed.mass.principal.gamma_deg - 9.5797).abs() < 1e-9);
    // The CG is the geometry's in both presets.
    assert!((seed.mass.cg_c.x - -0.018647).abs() < 5e-7);
}

/// Raw moments `∫dm, ∫r dm, ∫r rᵀ dm` of a body about the C origin.
#[derive(Default, Clone, Copy)]
struct Raw {
    m: f64,
    first: Vector3<f64>,
    second: Matrix3<f64>,
}

impl std::ops::Add for Raw {
    type Output = Raw;
    fn add(self, o: Raw) -> Raw {
        Raw {
            m: self.m + o.m,
            first: self.first + o.first,
            second: self.second + o.second,
        }
    }
}

/// The wing plate by rows: for each of `n` rows in y (midpoint rule), the
/// x-extent is [x_LE, x_TE(y)] minus the chord of the nut's half disk, and
/// the x integrals of 1, x, x² over those intervals are taken exactly.
/// The trailing edge is written here from MODEL §3.2, not taken from the
/// library.
fn wing_by_rows(r_n: f64, big_r: f64, t: f64, n: usize) -> Raw {
    let b = 1.0 / (1.0 - big_r);
    let ys = big_r * b;
    let x_te = |y: f64| {
        if y <= ys {
            r_n + (1.0 - 2.0 * r_n) * y / ys
        } else {
            -r_n + (1.0 - (y - ys).powi(2)).max(0.0).sqrt()
        }
    };
    let seg = |a: f64, bb: f64| -> [f64; 3] {
        [
            bb - a,
            (bb * bb - a * a) / 2.0,
            (bb.powi(3) - a.powi(3)) / 3.0,
        ]
    };
    let mut raw = Raw::default();
    // Rows are split at y = r_n and y = y* so the integrands are smooth per piece;
    // the kinks of sqrt at the ends converge as n^-1.5, and the counts are large.
    let pieces = [(0.0, r_n), (r_n, ys), (ys, b)];
    for (y0, y1) in pieces {
        let dy = (y1 - y0) / n as f64;
        for k in 0..n {
            let y = y0 + (k as f64 + 0.5) * dy;
            let mut s = seg(-r_n, x_te(y));
            if y < r_n {
                let h = (r_n * r_n - y * y).sqrt();
                let d = seg(-h, h);
                for i in 0..3 {
                    s[i] -= d[i];
                }
            }
            let (a, sx, sxx) = (s[0] * dy, s[1] * dy, s[2] * dy);
            raw.m += t * a;
            raw.first += t * Vector3::new(sx, y * a, 0.0);
            raw.second += t * Matrix3::new(
                sxx,
                y * sx,
                0.0,
                y * sx,
                y * y * a,
                0.0,
                0.0,
                0.0,
                t * t / 12.0 * a,
            );
        }
    }
    raw
}

/// The oblate-spheroid nut by z-slices (midpoint rule): each slice is a
/// disk of radius r(z) with `∫x² = ∫y² = π r⁴/4` per unit thickness.
fn nut_by_slices(r_n: f64, h_n: f64, density: f64, n: usize) -> Raw {
    let mut raw = Raw::default();
    let dz = 2.0 * h_n / n as f64;
    for k in 0..n {
        let z = -h_n + (k as f64 + 0.5) * dz;
        let r2 = r_n * r_n * (1.0 - z * z / (h_n * h_n));
        let a = std::f64::consts::PI * r2 * dz;
        let q = std::f64::consts::PI * r2 * r2 / 4.0 * dz;
        raw.m += density * a;
        raw.second += density * Matrix3::from_diagonal(&Vector3::new(q, q, z * z * a));
    }
    raw
}

/// The rod by polar cells of its cross-section (midpoint rule in radius
/// and angle), extruded along y over [y0, y1].
fn rod_by_cells(x_c: f64, y_c: f64, d: f64, len: f64, density: f64, n: usize) -> Raw {
    let mut raw = Raw::default();
    let (y0, y1) = (y_c - len / 2.0, y_c + len / 2.0);
    let r = d / 2.0;
    let dr = r / n as f64;
    let dphi = 2.0 * std::f64::consts::PI / (4 * n) as f64;
    // Along y the density is uniform: ∫dy = L, ∫y dy, ∫y² dy exactly.
    let (l, sy, syy) = (
        y1 - y0,
        (y1 * y1 - y0 * y0) / 2.0,
        (y1.powi(3) - y0.powi(3)) / 3.0,
    );
    for i in 0..n {
        let rho = (i as f64 + 0.5) * dr;
        for j in 0..4 * n {
            let phi = (j as f64 + 0.5) * dphi;
            let da = rho * dr * dphi;
            let (x, z) = (x_c + rho * phi.cos(), rho * phi.sin());
            let dm = density * da;
            raw.m += dm * l;
            raw.first += dm * Vector3::new(x * l, sy, z * l);
            raw.second += dm
                * Matrix3::new(
                    x * x * l,
                    x * sy,
                    x * z * l,
                    x * sy,
                    syy,
                    z * sy,
                    x * z * l,
                    z * sy,
                    z * z * l,
                );
        }
    }
    raw
}

/// Inertia about the CG from raw moments: `I = tr(J) U − J` with
/// `J = ∫ (r − G)(r − G)ᵀ dm`.
fn inertia_about_cg(raw: &Raw) -> (Vector3<f64>, Matrix3<f64>) {
    let g = raw.first / raw.m;
    let j = raw.second - raw.m * g * g.transpose();
    (g, Matrix3::identity() * j.trace() - j)
}

fn independent(cfg: &GeometryConfig) -> (f64, Vector3<f64>, Matrix3<f64>) {
    let r_n = cfg.nut_radius;
    let h_n = cfg.nut_oblateness * r_n;
    let b = 1.0 / (1.0 - cfg.max_chord_position);
    let mut raw = wing_by_rows(r_n, cfg.max_chord_position, cfg.wing_thickness, 20_000)
        + nut_by_slices(r_n, h_n, cfg.nut_density_ratio, 4000);
    if cfg.rod.enabled {
        raw = raw
            + rod_by_cells(
                -r_n + cfg.rod.dx,
                0.4 * b + cfg.rod.dy,
                cfg.rod.diameter,
                cfg.rod.length_fraction * b,
                cfg.rod.density_ratio,
                60,
            );
    }
    let (g, i) = inertia_about_cg(&raw);
    (raw.m, g, i)
}

fn assert_close_to_independent(cfg: &GeometryConfig) {
    let mp = MassProperties::exact(&Geometry::new(cfg).unwrap());
    let (m, g, i) = independent(cfg);
    // The independent midpoint sums (20 000 rows, 4000 slices) converge
    // at second order, slowed by the quarter circle's square-root edge at
    // the tip: they agree with the closed forms to between 1e-8 and 1e-6
    // (1e-8 fails), so 1e-6.
    assert_relative_eq!(mp.m_total, m, max_relative = 1e-6);
    let scale = mp.inertia_b.trace();
    for k in 0..3 {
        assert!(
            (mp.cg_c[k] - g[k]).abs() <= 1e-6 * g[k].abs() + 1e-9,
            "cg[{k}]: {} vs {}",
            mp.cg_c[k],
            g[k]
        );
        for l in 0..3 {
            let (a, e) = (mp.inertia_b[(k, l)], i[(k, l)]);
            assert!(
                (a - e).abs() <= 1e-6 * e.abs() + 1e-7 * scale,
                "I[{k}{l}]: production {a} vs independent {e}"
            );
        }
    }
}

#[test]
fn nominal_agrees_with_independent_quadrature() {
    assert_close_to_independent(&GeometryConfig::default());
}

fn valid_geometry() -> impl Strategy<Value = GeometryConfig> {
    (
        0.1f64..0.45,
        0.15f64..1.0,
        0.35f64..0.8,
        0.001f64..0.02,
        0.5f64..2.0,
        (
            0.005f64..0.06,
            0.2f64..1.0,
            0.0f64..1.0,
            0.0f64..1.0,
            1.0f64..10.0,
        ),
    )
        .prop_map(|(r_n, ob, big_r, t, rho_n, (d, lf, ux, uy, rho_r))| {
            let b = 1.0 / (1.0 - big_r);
            let mut g = GeometryConfig {
                nut_radius: r_n,
                nut_oblateness: ob,
                max_chord_position: big_r,
                wing_thickness: t,
                nut_density_ratio: rho_n,
                ..Default::default()
            };
            g.rod.diameter = d;
            g.rod.length_fraction = lf;
            g.rod.density_ratio = rho_r;
            // Place the rod anywhere its ends stay on the span...
            let len = lf * b;
            let lo = len / 2.0 - 0.4 * b;
            let hi = b - len / 2.0 - 0.4 * b;
            g.rod.dy = lo + uy * (hi - lo);
            // ...and its axis inside the chord at both ends.
            let y_c = 0.4 * b + g.rod.dy;
            let ys = big_r * b;
            let x_te = |y: f64| {
                if y <= ys {
                    r_n + (1.0 - 2.0 * r_n) * y / ys
                } else {
                    -r_n + (1.0 - (y - ys).powi(2)).max(0.0).sqrt()
                }
            };
            let te = x_te(y_c - len / 2.0).min(x_te(y_c + len / 2.0));
            g.rod.dx = ux * (te + r_n) * 0.999;
            g
        })
        .prop_filter("geometry must validate", |g| Geometry::new(g).is_ok())
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 64,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a3a4a),
        .. ProptestConfig::default()
    })]

    /// Over random valid geometries and rod placements the production mass
    /// properties agree with the independent quadrature within 1e-6.
    #[test]
    fn random_geometries_agree_with_independent_quadrature(g in valid_geometry()) {
        assert_close_to_independent(&g);
    }

    /// Invariants: positive-definite tensor, triangle inequality, the
    /// parallel-axis shift to the nut centre and back is the identity, and
    /// the rod-mass parameterisation at its own nominal fraction changes
    /// nothing.
    #[test]
    fn invariants(g in valid_geometry()) {
        let geo = Geometry::new(&g).unwrap();
        let mp = MassProperties::exact(&geo);
        let p = mp.principal;
        prop_assert!(p.i_px > 0.0 && p.i_py > 0.0 && p.i_pz > 0.0);
        let tol = 1e-12 * (p.i_px + p.i_py + p.i_pz);
        prop_assert!(p.i_px <= p.i_py + p.i_pz + tol);
        prop_assert!(p.i_py <= p.i_px + p.i_pz + tol);
        prop_assert!(p.i_pz <= p.i_px + p.i_py + tol);
        // Shift to the nut centre gives the tensor summed about it, and back.
        let to_c = mp.inertia_b + parallel_axis(mp.m_total, &mp.cg_c);
        let scale = mp.inertia_c.norm();
        prop_assert!((to_c - mp.inertia_c).norm() <= 1e-12 * scale);
        let back = to_c - parallel_axis(mp.m_total, &mp.cg_c);
        prop_assert!((back - mp.inertia_b).norm() <= 1e-12 * scale);
        // Rod-mass parameterisation at f = nominal.
        let f = mp.m_rod / mp.m_total;
        let tuned = MassProperties::exact(&with_rod_mass_fraction(&geo, f).unwrap());
        prop_assert!((tuned.m_total - mp.m_total).abs() <= 1e-14 * mp.m_total);
        prop_assert!((tuned.cg_c - mp.cg_c).norm() <= 1e-13);
        prop_assert!((tuned.inertia_b - mp.inertia_b).norm() <= 1e-12 * scale);
    }
}

#[test]
fn rod_mass_fraction_keeps_total_mass_and_volumes() {
    // MODEL §4.7: constant total mass and volumes; m_LER = f m_s.
    let geo = Geometry::new(&GeometryConfig::default()).unwrap();
    let base = MassProperties::exact(&geo);
    for f in [0.0, 0.025, 0.1, 0.25, 0.5] {
        let g = with_rod_mass_fraction(&geo, f).unwrap();
        let mp = MassProperties::exact(&g);
        assert_relative_eq!(mp.m_total, base.m_total, max_relative = 1e-14);
        assert_relative_eq!(
            mp.m_rod,
            f * base.m_total,
            max_relative = 1e-12,
            epsilon = 1e-15
        );
        assert_relative_eq!(mp.volume, base.volume, max_relative = 1e-14);
        // The rod lies ahead of the CG and outboard of the nut: a heavier
        // rod moves the CG towards the leading edge and the tip.
        if f > 0.1 {
            assert!(mp.cg_c.x < base.cg_c.x && mp.cg_c.y > base.cg_c.y);
        }
    }
}
