//! Measured seeds (MODEL §13) against closed forms: the thesis planform
//! written as a polygon converges to the exact mass properties of §4 at
//! second order; a rectangle's lamina and an ellipsoid nut have textbook
//! moments; scaling the whole seed leaves every non-dimensional result
//! unchanged; an image rendered from a known polygon gives it back.

use approx::assert_relative_eq;
use nalgebra::Matrix3;
use samara::config::MeasuredConfig;
use samara::model::geometry::Geometry;
use samara::model::mass::MassProperties;
use samara::model::specimen::Specimen;
use samara::model::trace::{self, ImageScale};
use samara::{Config, Seed};
use std::f64::consts::PI;

/// A configuration holding the measured seed `m` (through TOML, as a user
/// writes it).
fn config(m: &MeasuredConfig, extra: &str) -> Config {
    let mut t = toml::Table::new();
    t.insert("measured".into(), toml::Value::try_from(m).unwrap());
    let text = format!("{}\n{extra}", toml::to_string(&t).unwrap());
    Config::from_toml_str(&text, None).unwrap()
}

/// The thesis planform (MODEL §3, nominal) as a polygon in mm for
/// `c = 10 mm`: the nut's lower half disk and the quarter circle each in
/// `n` segments, the trapezium's trailing edge and the straight leading
/// edge exact.
fn thesis_polygon(n: usize) -> Vec<[f64; 2]> {
    let c = 10.0;
    let r_n = 0.3 * c;
    let b = c / (1.0 - 0.54);
    let y_star = 0.54 * b;
    let mut p = Vec::new();
    for k in 0..=n {
        let t = PI + PI * k as f64 / n as f64;
        p.push([r_n * t.cos(), r_n * t.sin()]);
    }
    p.push([-r_n + c, y_star]);
    for k in 1..=n {
        let t = 0.5 * PI * k as f64 / n as f64;
        p.push([-r_n + c * t.cos(), y_star + c * t.sin()]);
    }
    p
}

/// The thesis seed's measurements (MODEL §3–§4, nominal) for `c = 10 mm`
/// and a material density of 1000 kg/m³, with its outline traced in `n`
/// segments per arc.
fn thesis_measured(n: usize) -> (MeasuredConfig, MassProperties) {
    let exact = MassProperties::exact(&Geometry::new(&Default::default()).unwrap());
    let mg = |m_nd: f64| m_nd * 1000.0 * 1e-6 * 1e6; // rho_s c³ with c = 1 cm, in mg
    let m = MeasuredConfig {
        outline_mm: thesis_polygon(n),
        mass_mg: mg(exact.m_total),
        nut_length_mm: 6.0,
        nut_width_mm: 6.0,
        nut_thickness_mm: 2.0 * 0.44 * 3.0,
        nut_mass_mg: Some(mg(exact.m_nut)),
        vein_diameter_mm: 0.3,
        vein_share: exact.m_rod / (exact.m_rod + exact.m_wing()),
        vein_length_fraction: 0.8,
        wing_thickness_mm: 0.035,
        ..Default::default()
    };
    (m, exact)
}

/// Largest difference of the inertia per unit mass and the CG, relative
/// to the largest moment per unit mass.
fn mass_error(a: &MassProperties, b: &MassProperties) -> f64 {
    let (ia, ib): (Matrix3<f64>, Matrix3<f64>) = (a.inertia_b / a.m_total, b.inertia_b / b.m_total);
    let scale = ib.amax();
    let di = (ia - ib).amax() / scale;
    let dg = (a.cg_c - b.cg_c).amax() / scale.sqrt();
    di.max(dg)
}

#[test]
fn the_thesis_planform_as_a_polygon_converges_to_the_exact_mass_properties_at_second_order() {
    let err = |n: usize| {
        let (m, exact) = thesis_measured(n);
        let sp = Specimen::new(&m).unwrap();
        // c is the largest chord, 10 mm, whatever n.
        assert_relative_eq!(sp.chord_m, 0.01, max_relative = 1e-12);
        mass_error(&MassProperties::measured(&sp), &exact)
    };
    let e: Vec<f64> = [8, 16, 32].iter().map(|&n| err(n)).collect();
    for w in e.windows(2) {
        let order = (w[0] / w[1]).log2();
        assert!((order - 2.0).abs() < 0.15, "order {order} from {e:?}");
    }
    let fine = err(1024);
    // What is left is the plate's own thickness (t²/12, which a lamina
    // leaves out: 4e-7) and the footprint polygon's 4e-7.
    assert!(fine < 1e-6, "{fine:e}");
}

/// A `w × l` mm rectangle weighing 100 mg, its 6 × 8 × 4 mm nut of 60 mg
/// at the lower end.
fn rectangle_seed(w: f64, l: f64) -> MeasuredConfig {
    MeasuredConfig {
        outline_mm: vec![[0.0, 0.0], [w, 0.0], [w, l], [0.0, l]],
        mass_mg: 100.0,
        nut_length_mm: 8.0,
        nut_width_mm: 6.0,
        nut_thickness_mm: 4.0,
        nut_mass_mg: Some(60.0),
        ..Default::default()
    }
}

#[test]
fn a_rectangular_wing_and_an_ellipsoid_nut_have_their_textbook_moments() {
    // A 10 x 40 mm rectangle; the nut 6 x 8 x 4 mm at its lower end.
    let (w, l) = (10.0, 40.0);
    let m = rectangle_seed(w, l);
    let sp = Specimen::new(&m).unwrap();
    let mp = MassProperties::measured(&sp);
    // By hand, in mm and mg about the nut centre (5, 4): the lamina is the
    // rectangle less the ellipse 3 x 4, carrying 40 mg uniformly.
    let (ax, ay, az) = (3.0, 4.0, 2.0);
    let (xr, yr) = (5.0 - 5.0, 20.0 - 4.0); // rectangle centroid from the nut
    let a_rect = w * l;
    let a_ell = PI * ax * ay;
    let sigma = 40.0 / (a_rect - a_ell);
    let ixx_rect = sigma * a_rect * (l * l / 12.0 + yr * yr);
    let iyy_rect = sigma * a_rect * (w * w / 12.0 + xr * xr);
    let ixx_ell = sigma * a_ell * ay * ay / 4.0;
    let iyy_ell = sigma * a_ell * ax * ax / 4.0;
    let y_cg = sigma * (a_rect * yr) / 100.0;
    let nut = |p: f64, q: f64| 60.0 * (p * p + q * q) / 5.0;
    let ixx_o = ixx_rect - ixx_ell + nut(ay, az);
    let iyy_o = iyy_rect - iyy_ell + nut(ax, az);
    let izz_o = ixx_rect - ixx_ell + iyy_rect - iyy_ell + nut(ax, ay);
    let ixx_g = ixx_o - 100.0 * y_cg * y_cg;
    let izz_g = izz_o - 100.0 * y_cg * y_cg;
    // samara's are in rho_s c³ and rho_s c⁵ with c = w: compare per unit
    // mass, in mm².
    let c = sp.chord_m * 1e3;
    assert_relative_eq!(c, w, max_relative = 1e-12);
    let per_mass = |i: f64| i / mp.m_total * c * c;
    let tol = 2e-6; // the footprint polygon
    assert_relative_eq!(
        per_mass(mp.inertia_b[(0, 0)]),
        ixx_g / 100.0,
        max_relative = tol
    );
    assert_relative_eq!(
        per_mass(mp.inertia_b[(1, 1)]),
        iyy_o / 100.0,
        max_relative = tol
    );
    assert_relative_eq!(
        per_mass(mp.inertia_b[(2, 2)]),
        izz_g / 100.0,
        max_relative = tol
    );
    assert!(mp.inertia_b[(0, 1)].abs() < 1e-12 * mp.inertia_b.amax());
    assert_relative_eq!(mp.cg_c.y * c, y_cg, max_relative = tol);
    assert!(mp.cg_c.x.abs() < 1e-12);
    // Dynamic mass exact: m / (rho_f c³).
    let seed = Seed::from_config(&config(&m, "")).unwrap();
    assert_relative_eq!(
        seed.dyn_mass,
        100e-6 / (1.204 * sp.chord_m.powi(3)),
        max_relative = 1e-12
    );
    // Buoyancy from the nut and the wing at 0.1 mm.
    let v = 4.0 / 3.0 * PI * ax * ay * az + (a_rect - a_ell) * 0.1;
    assert_relative_eq!(
        seed.dyn_mass - seed.net_weight,
        v * 1e-9 / sp.chord_m.powi(3),
        max_relative = 1e-6
    );
}

#[test]
fn the_balance_point_gives_the_nut_mass_and_both_must_agree() {
    let (m, _) = thesis_measured(64);
    let sp = Specimen::new(&m).unwrap();
    let c_mm = sp.chord_m * 1e3;
    // The balance point the nut mass implies, from the nut end.
    let cg_mm = sp.cg()[1] * c_mm + 3.0;
    let from_cg = MeasuredConfig {
        nut_mass_mg: None,
        cg_mm: Some(cg_mm),
        ..m.clone()
    };
    let sp2 = Specimen::new(&from_cg).unwrap();
    assert!(sp2.nut_mass_from_cg);
    assert_relative_eq!(sp2.masses_kg[1], sp.masses_kg[1], max_relative = 1e-9);
    // Both, consistent: accepted; 5 % of the length apart: refused.
    let both = MeasuredConfig {
        cg_mm: Some(cg_mm + 0.01),
        ..m.clone()
    };
    Specimen::new(&both).unwrap();
    let length = sp.length() * c_mm;
    let apart = MeasuredConfig {
        cg_mm: Some(cg_mm + 0.05 * length),
        ..m.clone()
    };
    let e = Specimen::new(&apart).unwrap_err().to_string();
    assert!(
        e.contains("measured.nut_mass_mg") && e.contains("measured.cg_mm"),
        "{e}"
    );
}

#[test]
fn bad_measurements_are_refused_naming_the_input() {
    let (m, _) = thesis_measured(32);
    let cases: Vec<(MeasuredConfig, &str)> = vec![
        (
            MeasuredConfig {
                outline_mm: vec![[0.0, 0.0], [1.0, 1.0], [1.0, 0.0], [0.0, 1.0]],
                ..m.clone()
            },
            "crosses itself",
        ),
        (
            MeasuredConfig {
                nut_mass_mg: Some(m.mass_mg * 1.5),
                ..m.clone()
            },
            "measured.nut_mass_mg",
        ),
        (
            MeasuredConfig {
                nut_width_mm: 40.0,
                ..m.clone()
            },
            "measured.nut_width_mm",
        ),
        (
            MeasuredConfig {
                nut_length_mm: 50.0,
                ..m.clone()
            },
            "measured.nut_length_mm",
        ),
        (
            MeasuredConfig {
                nut_mass_mg: None,
                cg_mm: Some(-5.0),
                ..m.clone()
            },
            "measured.cg_mm",
        ),
        (
            MeasuredConfig {
                nut_mass_mg: None,
                ..m.clone()
            },
            "measured.nut_mass_mg",
        ),
        (
            MeasuredConfig {
                mass_mg: f64::NAN,
                ..m.clone()
            },
            "measured.mass_mg",
        ),
    ];
    for (bad, key) in cases {
        let e = Specimen::new(&bad).unwrap_err();
        assert!(e.is_input(), "{e}");
        assert!(e.to_string().contains(key), "{key}: {e}");
    }
}

#[test]
fn scaling_the_seed_leaves_every_nondimensional_result_unchanged() {
    use samara::flight::sim::{simulate, NoObserver};
    let (m, _) = thesis_measured(64);
    let run = |k: f64| {
        let cfg = config(
            &MeasuredConfig {
                scale: k,
                ..m.clone()
            },
            "[integrator]\nt_end = 6\n[analysis]\nstop_when_tumbling = false\n",
        );
        let seed = Seed::from_config(&cfg).unwrap();
        let sim = simulate(&seed, &cfg, &mut NoObserver).unwrap();
        (cfg, seed, sim)
    };
    let (c1, s1, r1) = run(1.0);
    let (c3, s3, r3) = run(3.0);
    assert_relative_eq!(s1.dyn_mass, s3.dyn_mass, max_relative = 1e-12);
    assert_relative_eq!(s1.net_weight, s3.net_weight, max_relative = 1e-12);
    assert!((s1.inertia_dyn - s3.inertia_dyn).amax() < 1e-12 * s1.inertia_dyn.amax());
    let flat = |s: &samara::flight::dynamics::State| {
        let mut v: Vec<f64> = s.x_lab.iter().chain(s.u_lab.iter()).copied().collect();
        v.extend(s.q);
        v.extend(s.omega_body.iter());
        v
    };
    let (a, b) = (flat(&r1.final_state), flat(&r3.final_state));
    for i in 0..a.len() {
        assert!(
            (a[i] - b[i]).abs() < 1e-9 * (1.0 + a[i].abs()),
            "{i}: {a:?} {b:?}"
        );
    }
    // SI scales: lengths times k, speeds times sqrt(k), rates over sqrt(k).
    let (u1, u3) = (c1.units.unwrap(), c3.units.unwrap());
    assert_relative_eq!(u3.chord_m / u1.chord_m, 3.0, max_relative = 1e-12);
    let v = |u: &samara::config::UnitsConfig| (u.g * u.chord_m).sqrt();
    assert_relative_eq!(v(&u3) / v(&u1), 3f64.sqrt(), max_relative = 1e-12);
}

/// Renders a polygon [mm] into a grey image: a dark seed on a light,
/// noisy background, anti-aliased by 4 x 4 samples a pixel, after turning
/// it by `turn` and mirroring it when `mirror`.
fn render(poly: &[[f64; 2]], px_per_mm: f64, turn: f64, mirror: bool) -> image::GrayImage {
    let (c, s) = (turn.cos(), turn.sin());
    let pts: Vec<[f64; 2]> = poly
        .iter()
        .map(|q| {
            let x = if mirror { -q[0] } else { q[0] };
            [
                px_per_mm * (c * x - s * q[1]),
                px_per_mm * (s * x + c * q[1]),
            ]
        })
        .collect();
    let x0 = pts.iter().map(|q| q[0]).fold(f64::INFINITY, f64::min) - 20.0;
    let y0 = pts.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min) - 20.0;
    let x1 = pts.iter().map(|q| q[0]).fold(f64::NEG_INFINITY, f64::max) + 20.0;
    let y1 = pts.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max) + 20.0;
    let (w, h) = ((x1 - x0) as u32, (y1 - y0) as u32);
    let mut cover = vec![0u32; (w * h) as usize];
    const S: u32 = 4;
    for sy in 0..h * S {
        let y = y0 + (sy as f64 + 0.5) / S as f64;
        let mut xs: Vec<f64> = Vec::new();
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            if (a[1] > y) != (b[1] > y) {
                xs.push(a[0] + (y - a[1]) / (b[1] - a[1]) * (b[0] - a[0]));
            }
        }
        xs.sort_by(f64::total_cmp);
        for span in xs.chunks(2) {
            let (a, b) = ((span[0] - x0) * S as f64, (span[1] - x0) * S as f64);
            for sx in (a - 0.5).ceil().max(0.0) as u32..((b - 0.5).floor() as u32 + 1).min(w * S) {
                cover[((sy / S) * w + sx / S) as usize] += 1;
            }
        }
    }
    // A fixed pseudo-random noise of ±20 grey levels.
    let mut state = 0x2545_f491_4f6c_dd1du64;
    image::GrayImage::from_fn(w, h, |x, y| {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let noise = (state % 41) as f64 - 20.0;
        let f = cover[(y * w + x) as usize] as f64 / (S * S) as f64;
        image::Luma([(220.0 - 170.0 * f + noise).clamp(0.0, 255.0) as u8])
    })
}

fn area_and_centroid(p: &[[f64; 2]]) -> (f64, [f64; 2]) {
    let m = samara::plane::PlaneMoments::of_polygon(p);
    (m.a, m.centroid())
}

#[test]
fn an_image_of_a_known_seed_gives_it_back_turned_mirrored_or_noisy() {
    let poly = thesis_polygon(64);
    let (a0, [gx, gy]) = area_and_centroid(&poly);
    let y_end = poly.iter().map(|q| q[1]).fold(f64::INFINITY, f64::min);
    // MODEL §13.1: an image's span axis is the region's long principal
    // axis. Where the known polygon puts its centroid along that axis,
    // from the nut end (the end farther from the centroid).
    let m = samara::plane::PlaneMoments::of_polygon(&poly);
    let (cxx, cyy, cxy) = (
        m.sxx / m.a - gx * gx,
        m.syy / m.a - gy * gy,
        m.sxy / m.a - gx * gy,
    );
    let phi = 0.5 * (2.0 * cxy).atan2(cxx - cyy);
    let along: Vec<f64> = poly
        .iter()
        .map(|q| (q[0] - gx) * phi.cos() + (q[1] - gy) * phi.sin())
        .collect();
    let (lo, hi) = (
        along.iter().copied().fold(f64::INFINITY, f64::min),
        along.iter().copied().fold(f64::NEG_INFINITY, f64::max),
    );
    let cy0 = (-lo).max(hi);
    assert!(
        phi.to_degrees().abs() > 60.0,
        "the long axis is near y: {phi}"
    );
    let px_per_mm = 20.0;
    let pixel = 1.0 / px_per_mm;
    let perimeter: f64 = (0..poly.len())
        .map(|i| {
            let (a, b) = (poly[i], poly[(i + 1) % poly.len()]);
            ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
        })
        .sum();
    for (turn, mirror) in [(0.0, false), (0.7, false), (2.5, true), (-1.2, true)] {
        let img = render(&poly, px_per_mm, turn, mirror);
        let t = trace::trace_gray(
            "rendered",
            &img,
            ImageScale::MmPerPixel(pixel),
            false,
            false,
        )
        .unwrap();
        let (a, [cx, cy]) = area_and_centroid(&t.outline_mm);
        // Area within a tenth of a pixel along the perimeter; the centroid
        // from the nut end within a pixel.
        assert!(
            (a - a0).abs() < 0.1 * pixel * perimeter,
            "turn {turn}: area {a} against {a0}"
        );
        assert!(
            (cy - cy0).abs() < pixel,
            "turn {turn}: centroid {cy} against {cy0}"
        );
        // The leading edge is straight: the tip lies on the leading side
        // of the centroid (x below it), whatever the turn or mirror.
        let tip = t
            .outline_mm
            .iter()
            .max_by(|p, q| p[1].total_cmp(&q[1]))
            .unwrap();
        assert!(
            tip[0] < cx,
            "turn {turn}: the leading edge is on the wrong side"
        );
        // Simplified to half a pixel: far fewer points than traced.
        assert!(
            t.outline_mm.len() * 4 < t.traced_points,
            "{}",
            t.outline_mm.len()
        );
    }
    // The overall length as the scale gives the same seed.
    let img = render(&poly, px_per_mm, 0.3, false);
    let length = poly.iter().map(|q| q[1]).fold(f64::NEG_INFINITY, f64::max) - y_end;
    let t =
        trace::trace_gray("rendered", &img, ImageScale::LengthMm(length), false, false).unwrap();
    assert_relative_eq!(t.mm_per_pixel, pixel, max_relative = 0.01);
}

#[test]
fn images_without_one_dominant_seed_are_refused_saying_why() {
    let blank = image::GrayImage::from_pixel(50, 40, image::Luma([200]));
    let e = trace::trace_gray(
        "blank.png",
        &blank,
        ImageScale::MmPerPixel(0.1),
        false,
        false,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("blank.png") && e.contains("no seed"), "{e}");
    let poly = thesis_polygon(16);
    let one = render(&poly, 10.0, 0.0, false);
    let (w, h) = one.dimensions();
    let mut two = image::GrayImage::from_pixel(2 * w, h, image::Luma([220]));
    image::imageops::replace(&mut two, &one, 0, 0);
    image::imageops::replace(&mut two, &one, w as i64, 0);
    let e = trace::trace_gray("two.png", &two, ImageScale::MmPerPixel(0.1), false, false)
        .unwrap_err()
        .to_string();
    assert!(e.contains("2 regions of similar size: crop"), "{e}");
}

#[test]
fn the_descent_factor_of_the_thesis_equilibrium_is_the_one_by_hand() {
    // MODEL §11.2: F ≈ 2.0 with L = 2.47 c. By hand from MODEL §8's
    // w_d = 2.79260, §6's net weight 18.37861 and L = r_n + b.
    let seed = Seed::from_config(&Config::default()).unwrap();
    let l = 0.3 + 1.0 / (1.0 - 0.54);
    let by_hand = 2.79260 / (2.0 * 18.37861 / (PI * l * l)).sqrt();
    assert_relative_eq!(seed.overall_length(), l, max_relative = 1e-12);
    assert_relative_eq!(seed.descent_factor(2.79260), by_hand, max_relative = 1e-6);
    assert!((by_hand - 2.02).abs() < 0.005, "{by_hand}");
}

#[test]
fn the_viewer_draws_a_measured_seeds_own_outline_and_nut() {
    let (m, _) = thesis_measured(16);
    let seed = Seed::from_config(&config(&m, "")).unwrap();
    let g = samara::present::viewer::seed_geometry(&seed.geometry, [0.0; 3]);
    let sp = seed.geometry.specimen().unwrap();
    let drawn = g["planform"].as_array().unwrap();
    assert_eq!(drawn.len(), sp.outline.len());
    assert_eq!(drawn[3][0].as_f64().unwrap(), sp.outline[3][0]);
    assert_eq!(g["nut"]["semi_axes"][1].as_f64().unwrap(), sp.nut_axes[1]);
}

#[test]
fn the_strips_of_the_thesis_polygon_converge_to_the_thesis_chords_beyond_the_nut() {
    // MODEL §13.4: a strip's chord is the wing's area in it over its
    // width. Beyond the nut (y > r_n) that is the thesis planform's mean
    // chord over the strip, integrated here by Simpson's rule on the
    // exact chord c(y) of MODEL §3.2; the polygon's error falls as 1/n².
    let geo = Geometry::new(&Default::default()).unwrap();
    let err = |n: usize| {
        let (m, _) = thesis_measured(n);
        let sp = Specimen::new(&m).unwrap();
        let (strips, dy) = sp.strips(100);
        let mut worst: f64 = 0.0;
        for &(y, chord, _) in &strips {
            let (a, b) = (y - 0.5 * dy, y + 0.5 * dy);
            if a <= geo.r_n + 1e-9 || b > geo.b {
                continue;
            }
            let k = 2000;
            let h = (b - a) / k as f64;
            let mean = (0..=k)
                .map(|i| {
                    let w = if i == 0 || i == k {
                        1.0
                    } else if i % 2 == 1 {
                        4.0
                    } else {
                        2.0
                    };
                    w * geo.chord(a + i as f64 * h)
                })
                .sum::<f64>()
                * h
                / 3.0
                / (b - a);
            worst = worst.max((chord - mean).abs());
        }
        worst
    };
    let (e1, e2, e3) = (err(16), err(32), err(64));
    for (a, b) in [(e1, e2), (e2, e3)] {
        let order = (a / b).log2();
        assert!(
            (order - 2.0).abs() < 0.3,
            "order {order} from {e1:e} {e2:e} {e3:e}"
        );
    }
    assert!(err(1024) < 1e-5, "{:e}", err(1024));
}

/// The perturbations of the robustness study, in closed form on the
/// rectangle of the test above: mass added at the nut moves the balance
/// point toward the nut by the lever rule; a wing cut square from the tip
/// keeps exactly the asked share of its area and of the lamina's mass, and
/// its cut lies where the rectangle's area says.
#[test]
fn added_mass_and_a_trimmed_wing_follow_the_lever_rule_and_the_area() {
    let (w, l) = (10.0, 40.0);
    let base = rectangle_seed(w, l);
    let sp0 = Specimen::new(&base).unwrap();
    let mp0 = MassProperties::measured(&sp0);
    // +50 mg at the nut centre (the C origin): y_G' = 100 y_G / 150.
    let heavy = Specimen::new(&MeasuredConfig {
        added_mass_mg: 50.0,
        ..base.clone()
    })
    .unwrap();
    assert_relative_eq!(heavy.masses_kg[0], 150e-6, max_relative = 1e-12);
    assert_relative_eq!(heavy.masses_kg[1], 110e-6, max_relative = 1e-12);
    let mp = MassProperties::measured(&heavy);
    assert_relative_eq!(mp.cg_c.y, mp0.cg_c.y * 100.0 / 150.0, max_relative = 1e-12);
    // Keep 40 % of the wing (the rectangle less the nut's footprint,
    // wholly below the cut): the cut y from the nut end [mm] solves
    // w y − A_nut = 0.4 (w l − A_nut).
    let cut = Specimen::new(&MeasuredConfig {
        wing_area_kept: 0.4,
        ..base.clone()
    })
    .unwrap();
    assert_relative_eq!(cut.wing.a, 0.4 * sp0.wing.a, max_relative = 1e-10);
    let c = sp0.chord_m * 1e3;
    let a_nut = w * l - sp0.wing.a * c * c;
    let y_cut = (0.4 * (w * l - a_nut) + a_nut) / w;
    // The C frame's y runs from the nut centre, 4 mm above the nut end.
    assert_relative_eq!((cut.y_range.1 * c) + 4.0, y_cut, max_relative = 1e-9);
    // The lamina keeps 40 % of its 40 mg; the nut is untouched.
    assert_relative_eq!(cut.masses_kg[3], 0.4 * 40e-6, max_relative = 1e-10);
    assert_relative_eq!(cut.masses_kg[0], 60e-6 + 16e-6, max_relative = 1e-10);
    // The reference chord stays the uncut seed's.
    assert_relative_eq!(cut.chord_m, sp0.chord_m, max_relative = 1e-15);
    // A cut into the nut, and out-of-range values, are refused by name.
    for (m, key) in [
        (
            MeasuredConfig {
                wing_area_kept: 0.01,
                ..base.clone()
            },
            "wing_area_kept",
        ),
        (
            MeasuredConfig {
                wing_area_kept: 1.5,
                ..base.clone()
            },
            "wing_area_kept",
        ),
        (
            MeasuredConfig {
                added_mass_mg: -1.0,
                ..base.clone()
            },
            "added_mass_mg",
        ),
    ] {
        let e = Specimen::new(&m).unwrap_err().to_string();
        assert!(e.contains(key), "{e}");
    }
}

#[test]
fn the_fast_accuracy_keeps_a_measured_seeds_strips() {
    // On a polygon the Gauss rule is not (yet) closer to the converged
    // loads than 100 midpoint strips (Sycamore A: 16 Gauss strips 1.7e-4
    // from 400 midpoint ones, 100 midpoint strips 6e-5): `--accuracy fast`
    // takes only the integrator for a measured seed.
    use samara::studies::disperse::Accuracy;
    let base = samara::model::library::SEEDS[0].config().unwrap();
    let (flown, sets) = Accuracy::Fast.apply(&base).unwrap();
    // The method, the step, and the late step with when it takes over.
    assert_eq!(sets.len(), 4, "{sets:?}");
    assert_eq!(flown.aero.strips, 100);
    assert_eq!(flown.integrator.method, samara::config::MethodKind::Rk4);
    // The step: at most a quarter time unit, and at least 7 a revolution
    // of the seed's own steady spin (solved here on its own).
    let seed = samara::model::seed::Seed::from_config(&base).unwrap();
    let eq = samara::stability::steady::solve_case(&seed, &base, 30.0).unwrap();
    let period = std::f64::consts::TAU / eq.quantities(&seed).omega.abs();
    let dt = flown.integrator.dt;
    assert!(
        dt <= 0.25 && period / dt >= 7.0 - 1e-9,
        "dt {dt}, period {period}"
    );
    // The late step: at most 0.3 and at least 6 a revolution, after 16.
    let (late, from) = (flown.integrator.late_dt, flown.integrator.late_from);
    assert!(
        late <= 0.3 && period / late >= 6.0,
        "late {late}, period {period}"
    );
    assert!(
        late > dt && from >= 16.0 * period,
        "from {from}, period {period}"
    );
    let (flown, sets) = Accuracy::Fast.apply(&samara::Config::default()).unwrap();
    assert_eq!(sets.len(), 6);
    assert_eq!((flown.aero.strips, flown.integrator.dt), (8, 0.25));
}
