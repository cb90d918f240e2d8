//! Steady descents of real (and directly simulated) samaras, as collected
//! in the thesis's Table 3.1 (docs/MODEL.md §11.7), non-dimensional: `w_d`
//! in `sqrt(g c)`, `Ω` in `sqrt(g/c)`, angles in degrees, pitch as a
//! magnitude. These are measurements to judge the model by, never inputs.

/// One measured samara.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Measured {
    /// Who measured it.
    pub source: &'static str,
    /// Species (or "model samara" for a simulation).
    pub species: &'static str,
    /// Reynolds number, when given.
    pub re: Option<f64>,
    /// Descent speed.
    pub w_d: f64,
    /// Spin rate.
    pub omega: f64,
    /// Tip-speed ratio, when given.
    pub lambda: Option<f64>,
    /// Coning angle [deg].
    pub beta_deg: f64,
    /// Pitch magnitude [deg], when given.
    pub theta_deg: Option<f64>,
}

impl Measured {
    /// A real maple (genus *Acer*): the rows the envelope is made of.
    pub fn is_maple(&self) -> bool {
        self.species.starts_with("Acer ")
    }
}

const fn row(
    source: &'static str,
    species: &'static str,
    re: Option<f64>,
    v: [f64; 2],
    lambda: Option<f64>,
    beta_deg: f64,
    theta_deg: Option<f64>,
) -> Measured {
    Measured {
        source,
        species,
        re,
        w_d: v[0],
        omega: v[1],
        lambda,
        beta_deg,
        theta_deg,
    }
}

/// The thesis's Table 3.1.
pub const TABLE_3_1: [Measured; 11] = [
    row(
        "Green (1980)",
        "Acer saccharum",
        Some(1673.0),
        [2.30, 6.73],
        Some(3.31),
        9.0,
        Some(5.8),
    ),
    row(
        "Green (1980)",
        "Acer negundo",
        Some(1833.0),
        [2.08, 6.14],
        Some(3.17),
        12.0,
        Some(12.6),
    ),
    row(
        "Green (1980)",
        "Acer rubrum",
        Some(723.0),
        [1.49, 5.96],
        Some(2.89),
        36.3,
        Some(12.5),
    ),
    row(
        "Green (1980)",
        "Acer saccharinum",
        Some(1880.0),
        [1.96, 4.47],
        Some(4.29),
        27.3,
        Some(10.6),
    ),
    row(
        "Azuma & Yasuda (1989)",
        "Acer palmatum var.",
        Some(1405.0),
        [2.35, 5.21],
        Some(2.27),
        27.6,
        Some(1.39),
    ),
    row(
        "Azuma & Yasuda (1989)",
        "Acer palmatum",
        Some(1473.0),
        [2.46, 8.54],
        Some(2.04),
        15.0,
        Some(0.90),
    ),
    row(
        "Salcedo & Vargas (2013)",
        "Swietenia macrophylla",
        Some(2302.0),
        [3.27, 2.38],
        Some(1.55),
        20.0,
        None,
    ),
    row(
        "Yasuda & Azuma (1997)",
        "Acer diabolicum",
        None,
        [2.03, 4.73],
        None,
        10.0,
        None,
    ),
    row(
        "Arranz et al. (2018), DNS",
        "model samara",
        Some(240.0),
        [3.01, 4.76],
        Some(2.96),
        10.06,
        Some(13.06),
    ),
    row(
        "Arranz et al. (2018), DNS",
        "model samara",
        Some(160.0),
        [3.24, 4.37],
        Some(2.52),
        11.49,
        Some(15.82),
    ),
    row(
        "Arranz et al. (2018), DNS",
        "model samara",
        Some(80.0),
        [3.89, 3.54],
        Some(1.66),
        15.72,
        Some(24.77),
    ),
];

/// The five judged quantities, in order: `w_d`, `Ω`, `λ`, `β`, `|θ|`.
pub const QUANTITIES: [&str; 5] = ["w_d", "omega", "lambda", "beta_deg", "theta_deg"];

/// The range `[lo, hi]` of each quantity over the maples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Envelope {
    /// Per quantity of [`QUANTITIES`].
    pub ranges: [(f64, f64); 5],
}

impl Envelope {
    /// The maple envelope of [`TABLE_3_1`].
    pub fn maples() -> Envelope {
        let mut ranges = [(f64::INFINITY, f64::NEG_INFINITY); 5];
        for m in TABLE_3_1.iter().filter(|m| m.is_maple()) {
            for (k, v) in values(m).into_iter().enumerate() {
                if let Some(v) = v {
                    ranges[k] = (ranges[k].0.min(v), ranges[k].1.max(v));
                }
            }
        }
        Envelope { ranges }
    }

    /// How far each value lies outside its range: 0 inside, `v − hi` above
    /// (positive), `v − lo` below (negative); `None` for a missing value.
    pub fn misses(&self, v: &[Option<f64>; 5]) -> [Option<f64>; 5] {
        let mut out = [None; 5];
        for k in 0..5 {
            out[k] = v[k].map(|x| {
                let (lo, hi) = self.ranges[k];
                if x > hi {
                    x - hi
                } else if x < lo {
                    x - lo
                } else {
                    0.0
                }
            });
        }
        out
    }
}

/// The five quantities of a measured row.
pub fn values(m: &Measured) -> [Option<f64>; 5] {
    [
        Some(m.w_d),
        Some(m.omega),
        m.lambda,
        Some(m.beta_deg),
        m.theta_deg,
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_maple_envelope_is_the_one_the_thesis_table_gives() {
        // docs/MODEL.md §11.7: w_d 1.49–2.46, Ω 4.47–8.54, λ 2.04–4.29,
        // β 9–36.3°, |θ| 0.9–12.6°.
        let e = Envelope::maples();
        let want = [
            (1.49, 2.46),
            (4.47, 8.54),
            (2.04, 4.29),
            (9.0, 36.3),
            (0.90, 12.6),
        ];
        assert_eq!(e.ranges, want);
        assert_eq!(TABLE_3_1.iter().filter(|m| m.is_maple()).count(), 7);
        let miss = e.misses(&[Some(2.79), Some(3.54), Some(2.54), Some(17.0), Some(17.1)]);
        assert!((miss[0].unwrap() - 0.33).abs() < 1e-12);
        assert!((miss[1].unwrap() - -0.93).abs() < 1e-12);
        assert_eq!(miss[2], Some(0.0));
        assert!((miss[4].unwrap() - 4.5).abs() < 1e-12);
    }
}
