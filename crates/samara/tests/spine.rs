//! Curved wings and their physics (MODEL §15): a spine of many hinges, the
//! three-quarter-chord rule against thin-aerofoil theory's closed form,
//! and the polar's drag scale and angle shift.

use nalgebra::Vector3;
use samara::config::{Kinematics, PolarKind};
use samara::studies::dataset::{self, rabault2019};
use samara::{Config, Seed};

fn rotor_with(sets: &[&str]) -> Seed {
    let cfg = Config::preset("thesis-geometry")
        .unwrap()
        .with_overrides(sets)
        .unwrap();
    Seed::from_config(&cfg).unwrap()
}

/// Hinges of zero angle bend nothing: the wing cut into pieces carries the
/// same loads and mass as the whole one. Not bit for bit: each piece's
/// moments are summed about its own hinge point and then moved, which
/// rounds differently; agreement to a few units of the last place.
#[test]
fn hinges_of_zero_angle_are_the_straight_wing() {
    let flat = rotor_with(&["rotor.wings=2", "rotor.dihedral_deg=10"]);
    let cut = rotor_with(&[
        "rotor.wings=2",
        "rotor.dihedral_deg=10",
        "rotor.hinges=[{station=0.3,angle_deg=0},{station=0.55,angle_deg=0},{station=0.8,angle_deg=0}]",
    ]);
    assert_eq!(cut.geometry.rotor.hinges.len(), 3);
    let close = |a: f64, b: f64, what: &str| {
        assert!(
            (a - b).abs() <= 1e-13 * a.abs().max(b.abs()).max(1e-3),
            "{what}: {a} vs {b}"
        );
    };
    close(flat.mass.m_total, cut.mass.m_total, "mass");
    for k in 0..3 {
        close(flat.mass.cg_c[k], cut.mass.cg_c[k], "cg");
        for l in 0..3 {
            close(
                flat.mass.inertia_b[(k, l)],
                cut.mass.inertia_b[(k, l)],
                "inertia",
            );
        }
    }
    let (u, w) = (Vector3::new(0.1, -0.05, -1.2), Vector3::new(0.3, -0.2, 2.0));
    let (a, b) = (
        flat.aero.loads(&u, &w, &Vector3::z()),
        cut.aero.loads(&u, &w, &Vector3::z()),
    );
    for k in 0..3 {
        close(a.force[k], b.force[k], "force");
        close(a.moment[k], b.moment[k], "moment");
    }
}

/// The arc resolved into `n` hinges: a polygon inscribed in it, whose mass
/// moments approach the arc's like `1/n²` (errors fall by four when `n`
/// doubles).
#[test]
fn the_arc_converges_like_one_over_n_squared() {
    let ds = &rabault2019::DATASET;
    let cal = (ds.calibration)();
    let izz = |n: u64| {
        let cfg = (ds.build)(&[0.0, 26.0, 2.16], &cal)
            .unwrap()
            .with_overrides(&[format!("rotor.spine.arc_hinges={n}")])
            .unwrap();
        let s = Seed::from_config(&cfg).unwrap();
        (s.mass.inertia_b[(2, 2)], s.mass.cg_c.z)
    };
    let v: Vec<(f64, f64)> = [4, 8, 16, 32].iter().map(|&n| izz(n)).collect();
    for q in [0, 1] {
        let pick = |i: usize| if q == 0 { v[i].0 } else { v[i].1 };
        let d1 = pick(1) - pick(0);
        let d2 = pick(2) - pick(1);
        let d3 = pick(3) - pick(2);
        for (a, b) in [(d1, d2), (d2, d3)] {
            let ratio = a / b;
            assert!((ratio - 4.0).abs() < 0.25, "{q}: ratio {ratio} ({a} / {b})");
        }
        // The default of 32 hinges is within 1e-3 of the converged value
        // (Richardson: the remaining error is about d3 / 3).
        assert!(
            (d3 / 3.0).abs() < 1e-3 * pick(3).abs(),
            "{q}: {d3} of {}",
            pick(3)
        );
    }
}

/// The thesis wing with the lift slope `2π` and no drag: the sinusoidal
/// polar `C_L = π sin 2α`, `C_D = 0`.
fn lift_slope_two_pi() -> Config {
    let mut cfg = Config::preset("thesis").unwrap();
    cfg.aero.polar = PolarKind::Sinusoidal;
    cfg.aero.sinusoidal.a = std::f64::consts::PI;
    cfg.aero.sinusoidal.b = 0.0;
    cfg.aero.sinusoidal.c = 0.0;
    cfg
}

/// MODEL §15.3: a flat plate pitching at a steady rate `q` about its
/// quarter chord in a uniform stream `U` at a small angle `α` has
/// `C_L = 2π (α + q c / (2U))`. Every strip of a flat wing flown with the
/// lift slope `2π` (the sinusoidal polar `C_L = (π) sin 2α`, no drag) at
/// the three-quarter-chord rule gives it; at the quarter chord it misses
/// the pitch term.
#[test]
fn the_three_quarter_chord_rule_is_thin_aerofoil_theory() {
    let mut cfg = lift_slope_two_pi();
    cfg.aero.kinematics = Kinematics::ThreeQuarterChord;
    let seed = Seed::from_config(&cfg).unwrap();
    let s = seed.aero.wings.single().unwrap();
    // The stream comes along +x (the plate moves leading edge first, −x)
    // and from below at α; the plate pitches nose up about the quarter
    // chord of each strip: the body rotates about y through G, and the
    // stream at each quarter chord is corrected for it, so the quarter
    // chord sees exactly (U, −U α) — chosen per strip below.
    let (big_u, alpha, q): (f64, f64, f64) = (1.0, 0.004, 0.002);
    let mut d = Vec::new();
    for j in 0..s.n {
        let rx = s.rx[j];
        // Body velocity making the quarter chord of strip j move at
        // (−U, 0, −U tan α): v_qc = u + ω × r, with ω = (0, q, 0),
        // (ω × r)_x = q r_z = 0, (ω × r)_z = −q r_x.
        let u = Vector3::new(-big_u, 0.0, -big_u * alpha.tan() + q * rx);
        let w = Vector3::new(0.0, q, 0.0);
        seed.aero.loads_detailed(&u, &w, &Vector3::z(), &mut d);
        let c = d[j].chord;
        let want = 2.0 * std::f64::consts::PI * (alpha + q * c / (2.0 * big_u));
        let got = d[j].cl;
        // Small-angle closed form against sin 2α, atan: O(α³) apart.
        assert!((got - want).abs() < 1e-6, "strip {j}: C_L {got} vs {want}");
    }
    // The quarter-chord rule sees α alone.
    cfg.aero.kinematics = Kinematics::QuarterChord;
    let seed = Seed::from_config(&cfg).unwrap();
    let rx = seed.aero.wings.single().unwrap().rx[10];
    let u = Vector3::new(-big_u, 0.0, -big_u * alpha.tan() + q * rx);
    seed.aero
        .loads_detailed(&u, &Vector3::new(0.0, q, 0.0), &Vector3::z(), &mut d);
    assert!((d[10].cl - 2.0 * std::f64::consts::PI * alpha).abs() < 1e-6);
}

/// MODEL §15.3 at finite angles: thin-aerofoil theory sets the circulation
/// by the normal velocity at the three-quarter chord, but the force is the
/// Kutta–Joukowski force of the bound vortex at the quarter chord,
/// `ρ W × Γ`: normal to the quarter chord's wind `W`, with its dynamic
/// pressure. At `α = 0.15` and a pitch term `q c/(2U)` of 0.2 every strip's
/// force is normal to `W` (a force normal to the three-quarter chord's
/// wind would lean `atan(0.2/…)`, about 10°, forward of it) and equals
/// `½ |W|² c Δy C_L(α_k)` with `tan α_k = tan α + q c/(2U)`.
#[test]
fn the_three_quarter_chord_force_is_normal_to_the_quarter_chords_wind() {
    let mut cfg = lift_slope_two_pi();
    cfg.aero.kinematics = Kinematics::ThreeQuarterChord;
    let seed = Seed::from_config(&cfg).unwrap();
    let s = seed.aero.wings.single().unwrap();
    let (big_u, alpha): (f64, f64) = (1.0, 0.15);
    let mut d = Vec::new();
    let mut checked = 0;
    for j in 0..s.n {
        let c = s.chord[j];
        if c <= 0.0 {
            continue;
        }
        let q = 0.4 * big_u / c;
        let u = Vector3::new(-big_u, 0.0, -big_u * alpha.tan() + q * s.rx[j]);
        seed.aero
            .loads_detailed(&u, &Vector3::new(0.0, q, 0.0), &Vector3::z(), &mut d);
        let (f, w) = (d[j].force, Vector3::new(big_u, 0.0, big_u * alpha.tan()));
        assert!(
            f.dot(&w).abs() < 1e-12 * f.norm() * w.norm(),
            "strip {j}: force {f} leans off the normal of the wind {w}"
        );
        let alpha_k = (alpha.tan() + q * c / (2.0 * big_u)).atan();
        let cl = std::f64::consts::PI * (2.0 * alpha_k).sin();
        assert!(
            (d[j].cl - cl).abs() < 1e-12,
            "strip {j}: C_L {} vs {cl}",
            d[j].cl
        );
        assert!((d[j].q - 0.5 * w.norm_squared()).abs() < 1e-12);
        // The pitch term's moment about the quarter chord: the virtual
        // camber's `−π h/c` with `h/c = q c/(8U)` (the camber line whose
        // slope is the normal wind's rise along the chord), here
        // `−(π/4) (q c/2)/|W|` with the preset's constant `C_m` beside it.
        let cm = cfg.aero.cm - std::f64::consts::FRAC_PI_4 * (q * c / 2.0) / w.norm();
        assert!(
            (d[j].cm - cm).abs() < 1e-12,
            "strip {j}: C_m {} vs {cm}",
            d[j].cm
        );
        let want = w.norm_squared() * s.area(j) / 2.0 * cl;
        assert!(
            (f.norm() - want).abs() < 1e-12 * want,
            "strip {j}: |F| {} vs {want}",
            f.norm()
        );
        // The grouped loop the solvers use gives the same loads.
        let fast = seed
            .aero
            .loads(&u, &Vector3::new(0.0, q, 0.0), &Vector3::z());
        let slow = seed
            .aero
            .loads_detailed(&u, &Vector3::new(0.0, q, 0.0), &Vector3::z(), &mut d)
            .0;
        assert!((fast.force - slow.force).norm() < 1e-12 * slow.force.norm());
        assert!((fast.moment - slow.moment).norm() < 1e-12 * slow.moment.norm());
        checked += 1;
    }
    assert!(checked > 10);
}

/// A spine of many short pieces lays its strips out flat, each with its
/// own piece's frame (`model/strip_kernel.rs`): the loads must be those of
/// the pieces' own loops (`loads_detailed` flies wing 0 strip by strip and
/// wing 1 piece by piece), for the data set's seed (32 hinges, pitched,
/// three-quarter chord, cambered) and for the quarter-chord rule, at a
/// tilted, wobbling motion.
#[test]
fn a_flat_spine_gives_the_pieces_own_loads() {
    let ds = &rabault2019::DATASET;
    let mut cfg = (ds.build)(&[0.0, 26.0, 2.16], &(ds.calibration)()).unwrap();
    cfg.aero.inflow = samara::config::InflowKind::None;
    for kinematics in [Kinematics::ThreeQuarterChord, Kinematics::QuarterChord] {
        cfg.aero.kinematics = kinematics;
        let seed = Seed::from_config(&cfg).unwrap();
        let wings = &seed.aero.wings;
        assert!(wings.flat.is_some(), "32 hinges are laid out flat");
        let (u, w) = (
            Vector3::new(0.03, -0.02, -0.25),
            Vector3::new(0.05, 0.02, 0.3),
        );
        let fast = seed.aero.loads(&u, &w, &Vector3::z());
        let mut d = Vec::new();
        let slow = seed.aero.loads_detailed(&u, &w, &Vector3::z(), &mut d).0;
        let scale = slow.force.norm() + slow.moment.norm();
        assert!(
            (fast.force - slow.force).norm() + (fast.moment - slow.moment).norm() < 1e-12 * scale,
            "{kinematics:?}: {fast:?} vs {slow:?}"
        );
    }
    // A single fold keeps its pieces' own loop (bit for bit as before).
    let one = rotor_with(&["rotor.wings=2", "rotor.hinges=[{station=0.5,angle_deg=10}]"]);
    assert!(one.aero.wings.flat.is_none());
}

/// MODEL §15.4: with `aero.alpha_shift_deg` every strip's coefficients
/// are the polar's at `α + Δα`, and `aero.drag_scale` multiplies the drag.
#[test]
fn the_polar_shift_and_drag_scale_act_on_every_strip() {
    let base = Config::preset("thesis").unwrap();
    let mut cfg = base.clone();
    cfg.aero.alpha_shift_deg = 2.5;
    cfg.aero.drag_scale = 0.5;
    let plain = Seed::from_config(&base).unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    let (u, w) = (Vector3::new(-0.2, 0.0, -1.0), Vector3::new(0.1, 0.0, 1.5));
    let mut d = Vec::new();
    seed.aero.loads_detailed(&u, &w, &Vector3::z(), &mut d);
    let shift = 2.5f64.to_radians();
    for s in d.iter().filter(|s| s.q > 0.0) {
        let [cl, cd, _] = plain.aero.polar.at_alpha(s.alpha + shift);
        assert!((s.cl - cl).abs() < 1e-12, "{} vs {cl}", s.cl);
        assert!((s.cd - 0.5 * cd).abs() < 1e-12, "{} vs {}", s.cd, 0.5 * cd);
    }
}

/// MODEL §15.4: `aero.camber` is thin-aerofoil theory's cambered plate.
/// For the parabolic camber line `z = 4h (x/c)(1 − x/c)` the theory's
/// Fourier coefficients of the camber slope, `A_0 = α − (1/π)∫ z' dθ`,
/// `A_n = (2/π)∫ z' cos nθ dθ` (`x = c(1 − cos θ)/2`), give
/// `C_L = π (2A_0 + A_1)` and `C_m,c/4 = π (A_2 − A_1)/4` (e.g. Anderson,
/// *Fundamentals of Aerodynamics*, §4.8). Computed here by quadrature,
/// they must be what every strip of a flat wing with the lift slope `2π`
/// reports at a small `α` with `camber = h/c`.
#[test]
fn the_camber_key_is_thin_aerofoil_theorys_cambered_plate() {
    let (h, alpha): (f64, f64) = (0.001, 0.002);
    let pi = std::f64::consts::PI;
    // The theory, by the midpoint rule in θ (the integrands are smooth).
    let n = 20_000;
    let slope = |t: f64| 4.0 * h * (1.0 - (1.0 - t.cos()));
    let quad = |f: &dyn Fn(f64) -> f64| {
        (0..n)
            .map(|i| f((i as f64 + 0.5) * pi / n as f64))
            .sum::<f64>()
            * pi
            / n as f64
    };
    let a0 = alpha - quad(&slope) / pi;
    let a1 = 2.0 / pi * quad(&|t| slope(t) * t.cos());
    let a2 = 2.0 / pi * quad(&|t| slope(t) * (2.0 * t).cos());
    let (cl_theory, cm_theory) = (pi * (2.0 * a0 + a1), pi / 4.0 * (a2 - a1));
    let mut cfg = lift_slope_two_pi();
    cfg.aero.camber = h;
    cfg.aero.cm = 0.0;
    let seed = Seed::from_config(&cfg).unwrap();
    let u = Vector3::new(-1.0, 0.0, -alpha.tan());
    let mut d = Vec::new();
    seed.aero
        .loads_detailed(&u, &Vector3::zeros(), &Vector3::z(), &mut d);
    let strips: Vec<_> = d.iter().filter(|s| s.q > 0.0).collect();
    assert!(strips.len() > 10);
    for s in strips {
        // π sin 2(α + 2h) against 2π (α + 2h): π (2α + 4h)³/6 = 2.7e-7 apart.
        assert!(
            (s.cl - cl_theory).abs() < 1e-6,
            "C_L {} vs {cl_theory}",
            s.cl
        );
        assert!(
            (s.cm - cm_theory).abs() < 1e-9,
            "C_m {} vs {cm_theory}",
            s.cm
        );
    }
    assert!(
        (cm_theory + pi * h).abs() < 1e-9
            && (cl_theory - 2.0 * pi * (alpha + 2.0 * h)).abs() < 1e-9
    );
}

/// The data set's rows are checked by column, naming it.
#[test]
fn a_data_set_row_names_its_bad_column() {
    let ds = &rabault2019::DATASET;
    let bad = "base_angle_deg,radius_of_curvature_mm,loading_key_g\n0,26,2.16\n0,0,2.16\n";
    let e = dataset::read_rows(ds, bad, "rows.csv")
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("line 3") && e.contains("radius_of_curvature_mm"),
        "{e}"
    );
    let e = dataset::read_rows(ds, "base_angle_deg,loading_key_g\n0,1\n", "rows.csv")
        .unwrap_err()
        .to_string();
    assert!(e.contains("radius_of_curvature_mm"), "{e}");
    let e = dataset::read_rows(
        ds,
        "base_angle_deg,radius_of_curvature_mm,loading_key_g\n0,26,-1\n",
        "r",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("loading_key_g"), "{e}");
    let (_, rows) = dataset::read_rows(ds, ds.flights_csv, "flights").unwrap();
    assert_eq!(
        rows.len(),
        280,
        "the 280 flights of Rabault et al. (2019) at ψ = 0"
    );
}

/// `examples/seeds/rabault2019.toml` is the data set's standard case as its
/// builder makes it.
#[test]
fn the_example_seed_is_the_data_sets_standard_case() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples/seeds/rabault2019.toml");
    let file = Config::from_file(&path, Some("thesis-geometry")).unwrap();
    let ds = &rabault2019::DATASET;
    let built = (ds.build)(&[0.0, 26.0, 2.16], &(ds.calibration)()).unwrap();
    assert_eq!(file.to_toml_string(), built.to_toml_string());
}

/// MODEL §15.5: buoyancy acts at the centre of buoyancy. For the Rabault
/// seed (a flooded pod loaded with lead, plates of resin above it) `B` lies
/// on the axis above `G`, so buoyancy rights a tilted seed: at a tilt `ε`
/// its moment about `G` is `V |BG| sin ε`, turning the seed back upright.
/// Upright it is zero, so no equilibrium of the symmetric rotor moves.
#[test]
fn buoyancy_at_the_centre_of_buoyancy_rights_a_tilted_seed() {
    let ds = &rabault2019::DATASET;
    let cfg = (ds.build)(&[0.0, 26.0, 2.16], &(ds.calibration)()).unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    let arm = seed
        .buoyancy_arm
        .expect("a given volume puts buoyancy at B");
    // On the spin axis, above G (the wings rise toward +z_C, up in flight).
    assert!(
        arm.x.abs() < 1e-12 && arm.y.abs() < 1e-12 && arm.z > 0.0,
        "{arm}"
    );
    // Upright: gravity along −z_C in the body.
    let down = Vector3::new(0.0, 0.0, -1.0);
    assert!(seed.buoyancy_moment(&down).unwrap().norm() < 1e-15);
    // Tilted by ε about x_B: the moment is V |BG| sin ε about −x (back).
    let e = 10f64.to_radians();
    let tilted = Vector3::new(0.0, e.sin(), -e.cos());
    let m = seed.buoyancy_moment(&tilted).unwrap();
    let want = seed.mass.volume * arm.z * e.sin();
    assert!((m.x.abs() - want).abs() < 1e-14 * want, "{m} vs {want}");
    // Righting: the body starts to turn about the moment's direction, and
    // gravity seen in the body then moves as `dĝ/dt = −ω × ĝ` (the
    // reduced system's kinematics): back toward −z_C, its +y part shrinking.
    let d_down = -m.cross(&tilted);
    assert!(d_down.y < 0.0, "righting: {d_down}");
    // Without a given volume buoyancy stays at G (every earlier seed).
    assert!(Seed::from_config(&Config::preset("thesis").unwrap())
        .unwrap()
        .buoyancy_arm
        .is_none());
}
