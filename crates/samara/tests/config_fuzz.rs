//! Random configuration documents and overrides never panic: they either
//! build a seed or fail with a typed error that names a key.

use proptest::prelude::*;
use samara::config::Config;
use samara::Seed;

const SECTIONS: &[&str] = &[
    "",
    "geometry",
    "geometry.rod",
    "mass",
    "mass.principal",
    "mass.tensor",
    "fluid",
    "aero",
    "aero.sinusoidal",
    "initial",
    "initial.state",
    "integrator",
    "analysis",
    "output",
    "units",
    "bogus",
];
const KEYS: &[&str] = &[
    "preset",
    "nut_radius",
    "nut_oblateness",
    "max_chord_position",
    "dx",
    "dy",
    "mass_fraction",
    "inertia",
    "I_px",
    "gamma_deg",
    "xy",
    "cg",
    "cg_x",
    "density_ratio",
    "strips",
    "polar",
    "cm",
    "a",
    "omega0",
    "x_lab",
    "q",
    "method",
    "dt",
    "t_end",
    "judge_revolutions",
    "chord_m",
    "enabled",
    "zzz",
];
const VALUES: &[&str] = &[
    "0",
    "-1",
    "0.25",
    "1e300",
    "nan",
    "-inf",
    "\"thesis\"",
    "\"thesis-geometry\"",
    "\"principal\"",
    "\"tensor\"",
    "\"fixed\"",
    "\"sinusoidal\"",
    "\"table\"",
    "\"rk4\"",
    "true",
    "[1, 2, 3]",
    "[0, 0, 0, 0]",
    "{ a = 1 }",
    "100000",
    "18446744073709551615",
    "\"\"",
];

fn document() -> impl Strategy<Value = String> {
    proptest::collection::vec((0..SECTIONS.len(), 0..KEYS.len(), 0..VALUES.len()), 0..8).prop_map(
        |items| {
            let mut doc = String::new();
            for (s, k, v) in items {
                if !SECTIONS[s].is_empty() {
                    doc += &format!("[{}]\n", SECTIONS[s]);
                }
                doc += &format!("{} = {}\n", KEYS[k], VALUES[v]);
            }
            doc
        },
    )
}

fn exercise(cfg: &Config) {
    if let Ok(seed) = Seed::from_config(cfg) {
        let _ = cfg.integrator.validate();
        assert!(seed.mass.m_total > 0.0);
    }
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 500,
        rng_seed: proptest::test_runner::RngSeed::Fixed(0x5a3a4a),
        .. ProptestConfig::default()
    })]

    #[test]
    fn random_documents_never_panic(doc in document()) {
        match Config::from_toml_str(&doc, None) {
            Ok(cfg) => exercise(&cfg),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }

    #[test]
    fn random_text_never_panics(doc in "\\PC{0,200}") {
        let _ = Config::from_toml_str(&doc, None);
    }

    #[test]
    fn random_overrides_never_panic(sets in proptest::collection::vec("[a-z_.]{0,30}=[ -~]{0,20}", 0..4)) {
        if let Ok(cfg) = Config::default().with_overrides(&sets) {
            exercise(&cfg);
        }
    }
}
