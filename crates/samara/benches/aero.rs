//! Blade-element load evaluation at N = 100 strips, per polar, at a state
//! near the thesis's steady autorotation.

use criterion::{criterion_group, criterion_main, Criterion};
use nalgebra::Vector3;
use samara::config::{Config, InflowKind, PolarKind};
use samara::Seed;
use std::hint::black_box;

fn bench_loads(c: &mut Criterion) {
    let u = Vector3::new(0.35, -0.785, -2.64);
    let w = Vector3::new(0.05, 1.03, 3.39);
    let mut group = c.benchmark_group("aero_loads_n100");
    for (name, polar) in [
        ("sinusoidal", PolarKind::Sinusoidal),
        ("dickinson1999", PolarKind::Dickinson1999),
    ] {
        let mut cfg = Config::default();
        cfg.aero.polar = polar;
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
        });
    }
    // The fast ensembles' strips: 16 of the Gauss rule, 32 load points.
    let mut cfg = Config::default();
    cfg.aero.strips = 16;
    cfg.aero.strip_rule = samara::config::StripRule::Gauss;
    let seed = Seed::from_config(&cfg).unwrap();
    group.bench_function("gauss_16_strips", |b| {
        b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
    });
    // A 1°-spaced full-circle table (uniform spacing: direct indexing).
    let dir = std::env::temp_dir().join("samara-bench-polar.csv");
    let mut text = String::new();
    for k in -180..=180 {
        let a = (k as f64).to_radians();
        text += &format!(
            "{k},{},{}\n",
            1.8 * (2.0 * a).sin(),
            1.9 - 1.5 * (2.0 * a).cos()
        );
    }
    std::fs::write(&dir, text).unwrap();
    let mut cfg = Config::default();
    cfg.aero.polar = PolarKind::Table;
    cfg.aero.table = Some(dir);
    let seed = Seed::from_config(&cfg).unwrap();
    group.bench_function("table_1deg", |b| {
        b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
    });
    // The optional terms of MODEL §11, each alone and all together, with
    // gravity along the spin axis as in autorotation.
    let down = -w.normalize();
    type Set = fn(&mut Config);
    let terms: [(&str, Set); 7] = [
        ("smooth_polar", |c| {
            c.aero.polar = PolarKind::Dickinson1999Smooth
        }),
        ("nut_drag", |c| c.aero.terms.set_on("aero.nut_drag", true)),
        ("rod_drag", |c| c.aero.terms.set_on("aero.rod_drag", true)),
        ("spanwise_friction", |c| {
            c.aero.terms.set_on("aero.spanwise_friction", true)
        }),
        ("inflow", |c| c.aero.inflow = InflowKind::Momentum),
        ("samara_plus_terms", |c| {
            c.aero = Config::preset("samara-plus").unwrap().aero
        }),
        ("samara_plus_with_tip_loss", |c| {
            c.aero = Config::preset("samara-plus").unwrap().aero;
            c.aero.tip_loss = true;
        }),
    ];
    for (name, set) in terms {
        let mut cfg = Config::default();
        set(&mut cfg);
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &down))
        });
    }
    group.finish();
    // Rotors (MODEL §14): the same 100-strip wing, narrow at the root, once,
    // twice and three times about the nut; a load should cost N wings.
    let mut group = c.benchmark_group("rotor_loads_n100");
    for n in 1..=3 {
        let cfg =
            Config::from_toml_str(&format!("{NARROW}\n[rotor]\nwings = {n}\n"), None).unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(format!("wings_{n}"), |b| {
            b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
        });
    }
    // The two-wing rotor with its momentum inflow, and with the two-blade
    // tip loss too (MODEL §15.6): a few strip passes of the secant solve.
    for (name, tip) in [("wings_2_inflow", false), ("wings_2_inflow_tip_loss", true)] {
        let cfg = Config::from_toml_str(
            &format!(
                "{NARROW}\n[rotor]\nwings = 2\n[aero]\ninflow = \"momentum\"\ntip_loss = {tip}\n"
            ),
            None,
        )
        .unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(name, |b| {
            b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &down))
        });
    }
    group.finish();
    // A two-wing rotor whose spine has 2, 8 and 32 hinges (MODEL §15.1):
    // the same 100 strips per wing cut into 3, 9 and 33 pieces.
    let mut group = c.benchmark_group("spine_loads_n100");
    for n in [2, 8, 32] {
        let hinges: Vec<String> = (1..=n)
            .map(|k| format!("{{station={},angle_deg=2}}", k as f64 / (n + 1) as f64))
            .collect();
        let cfg = Config::from_toml_str(
            &format!(
                "{NARROW}\n[rotor]\nwings = 2\nhinges = [{}]\n",
                hinges.join(",")
            ),
            None,
        )
        .unwrap();
        let seed = Seed::from_config(&cfg).unwrap();
        group.bench_function(format!("hinges_{n}"), |b| {
            b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
        });
        if n == 32 {
            // The three-quarter-chord rule (MODEL §15.3): a second wind per
            // strip, its angle read by the polar, its pitch moment added.
            let cfg = Config::from_toml_str(
                &format!(
                    "{NARROW}\n[rotor]\nwings = 2\nhinges = [{}]\n[aero]\n\
                     kinematics = \"three-quarter-chord\"\ncamber = 0.1\n",
                    hinges.join(",")
                ),
                None,
            )
            .unwrap();
            let seed = Seed::from_config(&cfg).unwrap();
            group.bench_function("hinges_32_three_quarter_chord", |b| {
                b.iter(|| seed.aero.loads(black_box(&u), black_box(&w), &Vector3::z()))
            });
        }
    }
    group.finish();
}

/// A synthetic wing narrow at the root (tests/rotor.rs): up to four fit.
const NARROW: &str = r#"
[measured]
outline_mm = [[-1.5, 0], [1.5, 0], [1.5, 2], [1, 3.5], [4, 12], [4, 25], [2, 30], [-1, 30], [-1, 3.5], [-1.5, 2]]
mass_mg = 50
nut_length_mm = 3
nut_width_mm = 3
nut_thickness_mm = 2
nut_mass_mg = 30
"#;

criterion_group!(benches, bench_loads);
criterion_main!(benches);
