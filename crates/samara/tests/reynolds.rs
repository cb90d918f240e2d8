//! The strips' chord Reynolds numbers (MODEL §15.4): `Re = |W| c / ν` in
//! SI, checked on a wing falling face-on without spin, where every strip
//! sees the descent speed, against MODEL §3.2's planform integrated in
//! closed form; the viscosity's default follows the fluid.

use nalgebra::Vector3;
use samara::config::{Config, UnitsConfig};
use samara::model::reynolds;
use samara::Seed;
use std::f64::consts::PI;

#[test]
fn a_face_on_fall_gives_each_strip_the_descent_speed_times_its_chord() {
    let cfg = Config::from_toml_str("[aero]\nstrips = 2000\n", None).unwrap();
    let seed = Seed::from_config(&cfg).unwrap();
    let units = UnitsConfig {
        chord_m: 0.03,
        ..UnitsConfig::default()
    };
    let w = 2.5;
    let re = reynolds::of(
        &seed,
        &Vector3::new(0.0, 0.0, -w),
        &Vector3::zeros(),
        &Vector3::new(0.0, 0.0, -1.0),
        &units,
    )
    .unwrap();
    // Area-weighted mean chord ∫c² dy / ∫c dy: the trapezium from 2 r_n to
    // 1 over y*, then the quarter circle of radius 1 (∫ √(1 − t²) dt = π/4,
    // ∫ (1 − t²) dt = 2/3).
    let g = &seed.geometry;
    let (a, h, ys) = (2.0 * g.r_n, g.h, g.y_star);
    let c2 = ys * (a * a + a * h + h * h / 3.0) + 2.0 / 3.0;
    let c1 = ys * (a + h / 2.0) + PI / 4.0;
    let scale = w * (9.81 * 0.03_f64).sqrt() * 0.03 / 1.5e-5;
    assert_eq!(re.viscosity_m2_s, 1.5e-5, "air's by default");
    // (2000 midpoint strips: the quarter circle's chord, a square root at
    // the tip, converges like h^1.5, about 2e-6 here.)
    assert!(
        (re.mean / (scale * c2 / c1) - 1.0).abs() < 1e-5,
        "{} vs {}",
        re.mean,
        scale * c2 / c1
    );
    // The range: the root chord 2 r_n is the narrowest, the chord 1 the
    // widest; 5 % of the area lies on chords within the first 5 % or so.
    assert!(re.p5 >= scale * a * (1.0 - 1e-9) && re.p5 < scale * (a + 0.2 * h));
    assert!(re.p95 <= scale * (1.0 + 1e-9) && re.p95 > scale * 0.9);
}

#[test]
fn the_viscosity_defaults_to_waters_in_a_liquid_and_is_checked() {
    let water = UnitsConfig {
        fluid_density: 998.0,
        ..UnitsConfig::default()
    };
    assert_eq!(water.kinematic_viscosity(), 1.0e-6);
    let given = UnitsConfig {
        viscosity: Some(3.0e-6),
        ..water
    };
    assert_eq!(given.kinematic_viscosity(), 3.0e-6);
    for bad in ["0.0", "-1e-6", "nan", "2.0"] {
        let e = Config::from_toml_str(&format!("[units]\nviscosity = {bad}\n"), None)
            .and_then(|c| Seed::from_config(&c).map(|_| c))
            .unwrap_err()
            .to_string();
        assert!(e.contains("units.viscosity"), "{bad}: {e}");
    }
}
