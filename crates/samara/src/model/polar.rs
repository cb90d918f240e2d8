//! Section polars `C_L(α)`, `C_D(α)`, `C_m(α)` (MODEL §5.1), swappable.
//!
//! Every polar is evaluated from the relative-wind components `(W_x, W_z)` in
//! the strip's `x–z` plane rather than from `α`, so that the sinusoidal one
//! needs no trigonometry at all (`sin 2α = 2 W_x W_z/|W|²`,
//! `cos 2α = (W_x² − W_z²)/|W|²`).

use crate::config::{AeroConfig, PolarKind};
use crate::error::{Error, Result};
use crate::model::lanes::{Lanes, Real};
use std::path::{Path, PathBuf};

pub use crate::model::dickinson::{atan2_first_quadrant, Dickinson1999, PolarEval};

/// The polars samara knows.
#[derive(Debug, Clone, PartialEq)]
pub enum Polar {
    /// Dickinson, Lehmann & Sane (1999) fits folded to the full circle, with
    /// a constant `C_m`.
    Dickinson1999(Dickinson1999),
    /// `C_L = a sin 2α`, `C_D = b − c cos 2α`, constant `C_m`.
    Sinusoidal(Sinusoidal),
    /// Linear interpolation in a user table.
    Table(TablePolar),
    /// The Dickinson fits made smooth on the whole circle.
    Dickinson1999Smooth(crate::model::smooth_polar::Dickinson1999Smooth),
}

impl Polar {
    /// Builds the polar the configuration names (reading the table file if
    /// any).
    pub fn from_config(cfg: &AeroConfig) -> Result<Polar> {
        if !cfg.cm.is_finite() {
            return Err(Error::invalid("aero.cm", cfg.cm, "must be a finite number"));
        }
        Ok(match cfg.polar {
            PolarKind::Dickinson1999 => Polar::Dickinson1999(Dickinson1999 { cm: cfg.cm }),
            PolarKind::Dickinson1999Smooth => Polar::Dickinson1999Smooth(
                crate::model::smooth_polar::Dickinson1999Smooth::new(cfg.cm),
            ),
            PolarKind::Sinusoidal => {
                let s = cfg.sinusoidal;
                for (k, v) in [("a", s.a), ("b", s.b), ("c", s.c)] {
                    if !v.is_finite() {
                        return Err(Error::invalid(
                            format!("aero.sinusoidal.{k}"),
                            v,
                            "must be a finite number",
                        ));
                    }
                }
                Polar::Sinusoidal(Sinusoidal {
                    a: s.a,
                    b: s.b,
                    c: s.c,
                    cm: cfg.cm,
                })
            }
            PolarKind::Table => {
                let path = cfg.table.as_ref().ok_or_else(|| {
                    Error::Config("aero.table: missing (aero.polar = \"table\" needs aero.table = \"file.csv\")".into())
                })?;
                Polar::Table(TablePolar::from_file(path, cfg.cm)?)
            }
        })
    }

    /// `[C_L, C_D, C_m]` at the angle of attack `alpha` [rad].
    pub fn at_alpha(&self, alpha: f64) -> [f64; 3] {
        let (s, c) = alpha.sin_cos();
        // sin(±π) is not exactly zero in floating point; the wind there runs
        // exactly along the plate.
        let s = if alpha.abs() == std::f64::consts::PI {
            0.0
        } else {
            s
        };
        match self {
            Polar::Dickinson1999(p) => p.eval(c, s, 1.0),
            Polar::Dickinson1999Smooth(p) => p.eval(c, s, 1.0),
            Polar::Sinusoidal(p) => p.eval(c, s, 1.0),
            Polar::Table(p) => p.eval(c, s, 1.0),
        }
    }

    /// Short name for reports.
    pub fn name(&self) -> &'static str {
        match self {
            Polar::Dickinson1999(_) => "dickinson1999",
            Polar::Dickinson1999Smooth(_) => "dickinson1999-smooth",
            Polar::Sinusoidal(_) => "sinusoidal",
            Polar::Table(_) => "table",
        }
    }
}

/// Folds an angle [deg] in (−180, 180] to the flat-plate quarter [0, 90]:
/// returns the folded angle and the sign `C_L` takes.
#[inline]
fn fold_flat_plate(alpha_deg: f64) -> (f64, f64) {
    let abs = alpha_deg.abs();
    let sign = if alpha_deg > 0.0 {
        1.0
    } else if alpha_deg < 0.0 {
        -1.0
    } else {
        0.0
    };
    if abs > 90.0 {
        (180.0 - abs, -sign)
    } else {
        (abs, sign)
    }
}

/// `C_L = a sin 2α`, `C_D = b − c cos 2α`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sinusoidal {
    /// Lift amplitude.
    pub a: f64,
    /// Mean drag.
    pub b: f64,
    /// Drag amplitude.
    pub c: f64,
    /// Constant pitching-moment coefficient.
    pub cm: f64,
}

impl Sinusoidal {
    #[inline(always)]
    fn core<T: Real>(&self, wx: T, wz: T, w2: T) -> [T; 3] {
        let inv = T::splat(1.0) / w2;
        let sin2 = wx * 2.0 * wz * inv;
        let cos2 = (wx * wx - wz * wz) * inv;
        [
            sin2 * self.a,
            T::splat(self.b) - cos2 * self.c,
            T::splat(self.cm),
        ]
    }
}

impl PolarEval for Sinusoidal {
    #[inline]
    fn eval(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3] {
        self.core(wx, wz, w2)
    }
    #[inline(always)]
    fn eval_lanes(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3] {
        self.core(wx, wz, w2)
    }
}

/// A tabulated polar, linearly interpolated in `α` [deg].
///
/// The table must cover the full circle `[−180°, 180°]`, or exactly the
/// quarter `[0°, 90°]`, in which case it is folded to the circle as a
/// symmetric flat plate, like `dickinson1999`. Tables covering anything
/// else are rejected (no extrapolation model is guessed for the user).
#[derive(Debug, Clone, PartialEq)]
pub struct TablePolar {
    /// File the table came from.
    pub path: PathBuf,
    alpha: Vec<f64>,
    cl: Vec<f64>,
    cd: Vec<f64>,
    cm: Option<Vec<f64>>,
    cm_const: f64,
    quarter: bool,
    /// `(first angle, spacing)` when the angles are equally spaced.
    uniform: Option<(f64, f64)>,
}

impl TablePolar {
    /// Reads `alpha_deg, cl, cd[, cm]` rows (comma- or tab-separated). An
    /// optional header line, blank lines and `#` comments are skipped.
    pub fn from_file(path: &Path, cm_const: f64) -> Result<TablePolar> {
        let text =
            crate::config::read_input_file(path, crate::config::MAX_TABLE_BYTES).map_err(|e| {
                Error::PolarTable {
                    path: path.to_path_buf(),
                    msg: format!("cannot read: {e}"),
                }
            })?;
        TablePolar::parse(&text, path, cm_const)
    }

    /// Parses table text (see [`TablePolar::from_file`]).
    pub fn parse(text: &str, path: &Path, cm_const: f64) -> Result<TablePolar> {
        let err = |msg: String| Error::PolarTable {
            path: path.to_path_buf(),
            msg,
        };
        let (mut alpha, mut cl, mut cd, mut cm) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
        let mut ncols: Option<usize> = None;
        let mut seen_data = false;
        // The csv crate (quoted cells, a byte-order mark, comma or tab);
        // `#` starts a comment anywhere on a line.
        use crate::table::records::{records, Comments};
        let (rows, _) = records(text, Comments::ToEndOfLine, None)
            .map_err(|e| err(format!("not a table of alpha_deg, cl, cd[, cm] ({e})")))?;
        for (line_no, record) in &rows {
            let line_no = *line_no;
            let fields: Vec<&str> = record.iter().collect();
            let parsed: Vec<Option<f64>> = fields.iter().map(|f| f.parse::<f64>().ok()).collect();
            if !seen_data
                && parsed.iter().any(Option::is_none)
                && fields.iter().any(|f| f.chars().any(char::is_alphabetic))
            {
                // A header row such as `alpha_deg, cl, cd, cm`.
                let names: Vec<String> = fields.iter().map(|f| f.to_ascii_lowercase()).collect();
                if !(names.len() == 3 || names.len() == 4) {
                    return Err(err(format!(
                        "line {line_no}: header must name 3 or 4 columns (alpha_deg, cl, cd[, cm])"
                    )));
                }
                ncols = Some(names.len());
                continue;
            }
            seen_data = true;
            if !(fields.len() == 3 || fields.len() == 4) {
                return Err(err(format!(
                    "line {line_no}: expected 3 or 4 comma-separated values (alpha_deg, cl, cd[, cm]), found {}",
                    fields.len()
                )));
            }
            match ncols {
                Some(n) if n != fields.len() => {
                    return Err(err(format!(
                        "line {line_no}: {} values, but the table has {n} columns",
                        fields.len()
                    )))
                }
                _ => ncols = Some(fields.len()),
            }
            let mut vals = [0.0; 4];
            for (k, (f, p)) in fields.iter().zip(&parsed).enumerate() {
                match p {
                    Some(v) if v.is_finite() => vals[k] = *v,
                    _ => return Err(err(format!("line {line_no}: `{f}` is not a finite number"))),
                }
            }
            if let Some(&last) = alpha.last() {
                if vals[0] == last {
                    return Err(err(format!(
                        "line {line_no}: duplicate angle {} deg",
                        vals[0]
                    )));
                }
                if vals[0] < last {
                    return Err(err(format!(
                        "line {line_no}: angles must increase ({} deg after {last} deg)",
                        vals[0]
                    )));
                }
            }
            if vals[2] < 0.0 {
                return Err(err(format!(
                    "line {line_no}: cd = {} is negative (drag cannot push a section forward)",
                    vals[2]
                )));
            }
            alpha.push(vals[0]);
            cl.push(vals[1]);
            cd.push(vals[2]);
            if fields.len() == 4 {
                cm.push(vals[3]);
            }
        }
        if alpha.len() < 2 {
            return Err(err("needs at least two rows".into()));
        }
        let (lo, hi) = (alpha[0], alpha[alpha.len() - 1]);
        let tol = 1e-9;
        let quarter = if lo <= -180.0 + tol && hi >= 180.0 - tol {
            false
        } else if (lo - 0.0).abs() <= tol && (hi - 90.0).abs() <= tol {
            true
        } else {
            return Err(err(format!(
                "covers [{lo}, {hi}] deg; a table must cover the full circle [-180, 180] deg, \
                 or exactly [0, 90] deg (then folded as a symmetric flat plate)"
            )));
        };
        let step = (hi - lo) / (alpha.len() - 1) as f64;
        let uniform = alpha
            .iter()
            .enumerate()
            .all(|(k, &a)| (a - (lo + k as f64 * step)).abs() <= 1e-9 * step.max(1.0))
            .then_some((lo, step));
        Ok(TablePolar {
            path: path.to_path_buf(),
            alpha,
            cl,
            cd,
            cm: (!cm.is_empty()).then_some(cm),
            cm_const,
            quarter,
            uniform,
        })
    }

    /// Whether the table gives its own `C_m`.
    pub fn has_cm(&self) -> bool {
        self.cm.is_some()
    }

    /// Interpolates the table at `a` [deg] inside its range.
    #[inline]
    fn interp(&self, a: f64) -> [f64; 3] {
        let n = self.alpha.len();
        let a = a.clamp(self.alpha[0], self.alpha[n - 1]);
        let i = match self.uniform {
            Some((lo, step)) => (((a - lo) / step) as usize).min(n - 2),
            None => self.alpha.partition_point(|&x| x <= a).clamp(1, n - 1) - 1,
        };
        let (a0, a1) = (self.alpha[i], self.alpha[i + 1]);
        let t = (a - a0) / (a1 - a0);
        let lerp = |v: &[f64]| v[i] + t * (v[i + 1] - v[i]);
        let cm = self.cm.as_deref().map_or(self.cm_const, lerp);
        [lerp(&self.cl), lerp(&self.cd), cm]
    }
}

impl PolarEval for TablePolar {
    #[inline]
    fn eval(&self, wx: f64, wz: f64, _w2: f64) -> [f64; 3] {
        let alpha = wz.atan2(wx).to_degrees();
        if self.quarter {
            let (a, sign) = fold_flat_plate(alpha);
            let [cl, cd, cm] = self.interp(a);
            [if a == 0.0 { 0.0 } else { sign * cl }, cd, cm]
        } else {
            self.interp(alpha)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::dickinson::{DK_COS_CD, DK_COS_CL, DK_SIN_CD, DK_SIN_CL};
    use crate::model::lanes::LANES;
    use approx::assert_relative_eq;

    fn dk() -> Polar {
        Polar::Dickinson1999(Dickinson1999 { cm: -0.01 })
    }

    #[test]
    fn dickinson_at_45_degrees() {
        // MODEL §5.1: C_L(45°) = 1.8046, C_D(45°) = 1.7037.
        let [cl, cd, cm] = dk().at_alpha(45f64.to_radians());
        assert!((cl - 1.8046).abs() < 5e-5, "{cl}");
        assert!((cd - 1.7037).abs() < 5e-5, "{cd}");
        assert_eq!(cm, -0.01);
    }

    #[test]
    fn dickinson_symmetry_and_fold() {
        let p = dk();
        for deg in [1.0, 10.0, 33.0, 60.0, 89.0, 95.0, 120.0, 170.0, 179.0] {
            let a = f64::to_radians(deg);
            let [clp, cdp, _] = p.at_alpha(a);
            let [clm, cdm, _] = p.at_alpha(-a);
            assert_relative_eq!(clp, -clm, epsilon = 1e-12);
            assert_relative_eq!(cdp, cdm, epsilon = 1e-12);
            // Fold at ±90°: C_L(180° − a) = −C_L(a), C_D even about 90°.
            let [clf, cdf, _] = p.at_alpha(std::f64::consts::PI - a);
            assert_relative_eq!(clf, -clp, epsilon = 1e-9);
            assert_relative_eq!(cdf, cdp, epsilon = 1e-9);
        }
        assert_eq!(p.at_alpha(0.0)[0], 0.0);
        assert_eq!(p.at_alpha(std::f64::consts::PI)[0], 0.0);
        // The fit's values at the ends of its range (MODEL §5.1).
        assert!((Dickinson1999::fit(0.0).0 - 0.0270).abs() < 5e-5);
        assert!((Dickinson1999::fit(90.0).0 - 0.1010).abs() < 5e-5);
    }

    #[test]
    fn fast_dickinson_matches_the_libm_fit() {
        let p = Dickinson1999 { cm: 0.0 };
        let mut worst: f64 = 0.0;
        for k in 0..=200_000 {
            let alpha = -std::f64::consts::PI + k as f64 * std::f64::consts::TAU / 200_000.0;
            let (s, c) = alpha.sin_cos();
            for scale in [1e-3, 1.0, 37.0] {
                let (wx, wz) = (scale * c, scale * s);
                let [cl, cd, _] = p.eval(wx, wz, wx * wx + wz * wz);
                let deg = wz.atan2(wx).to_degrees();
                let (a, sign) = fold_flat_plate(deg);
                if a < 1e-9 {
                    // At the extension's own jump (wind along the plate) the
                    // side a rounding lands on is arbitrary; checked exactly below.
                    continue;
                }
                let (rl, rd) = Dickinson1999::fit(a);
                let rl = if a == 0.0 { 0.0 } else { sign * rl };
                worst = worst.max((cl - rl).abs()).max((cd - rd).abs());
            }
        }
        assert!(worst < 2e-14, "worst difference {worst:e}");
        // Exactly along the plate: no lift; exactly across: the fit at 90°.
        assert_eq!(p.eval(-2.0, 0.0, 4.0)[0], 0.0);
        assert_eq!(p.eval(2.0, 0.0, 4.0)[0], 0.0);
        let [cl, _, _] = p.eval(0.0, 1.0, 1.0);
        assert!((cl - Dickinson1999::fit(90.0).0).abs() < 1e-14);
        let [cl, _, _] = p.eval(0.0, -1.0, 1.0);
        assert!((cl + Dickinson1999::fit(90.0).0).abs() < 1e-14);
    }

    #[test]
    fn dickinson_phase_constants() {
        let cl = 0.13 * std::f64::consts::FRAC_PI_4 - 7.20f64.to_radians();
        let cd = 0.04 * std::f64::consts::FRAC_PI_4 - 9.82f64.to_radians();
        assert!((DK_SIN_CL - cl.sin()).abs() < 1e-17 && (DK_COS_CL - cl.cos()).abs() < 1e-16);
        assert!((DK_SIN_CD - cd.sin()).abs() < 1e-17 && (DK_COS_CD - cd.cos()).abs() < 1e-16);
    }

    #[test]
    fn atan2_first_quadrant_is_exact_to_rounding() {
        let mut worst: f64 = 0.0;
        for k in 0..=100_000 {
            let t = k as f64 / 100_000.0 * std::f64::consts::FRAC_PI_2;
            let (v, u) = (t.sin(), t.cos());
            worst = worst.max((atan2_first_quadrant(v, u) - v.atan2(u)).abs());
        }
        assert!(worst < 1e-15, "{worst:e}");
    }

    #[test]
    fn a_lane_group_gives_each_strip_its_own_bits() {
        let table = TablePolar::parse("0,0,0.1\n30,1.2,0.5\n90,0.2,2\n", Path::new("t"), -0.02);
        let polars = [
            dk(),
            Polar::Dickinson1999Smooth(crate::model::smooth_polar::Dickinson1999Smooth::new(-0.01)),
            Polar::Sinusoidal(Sinusoidal {
                a: 1.4,
                b: 1.1,
                c: 0.9,
                cm: 0.0,
            }),
            Polar::Table(table.unwrap()),
        ];
        // Every octant, both axes, the 7.5°/22.5°/37.5° seams of the
        // arctangent's reduction, and magnitudes far from 1.
        let mut winds = Vec::new();
        for k in 0..=96 {
            let t = (k as f64 * 3.75 - 180.0).to_radians();
            let r = [1e-3, 0.7, 3.0, 250.0][k % 4];
            winds.push((r * t.cos(), r * t.sin()));
        }
        for p in &polars {
            for group in winds.chunks(LANES) {
                let (mut x, mut z, mut q) = ([1.0; LANES], [0.0; LANES], [1.0; LANES]);
                for (l, &(wx, wz)) in group.iter().enumerate() {
                    (x[l], z[l], q[l]) = (wx, wz, wx * wx + wz * wz);
                }
                let out = with_each(p, |e| e.group(x.into(), z.into(), q.into()));
                for l in 0..LANES {
                    let one = with_each(p, |e| e.one(x[l], z[l], q[l]));
                    for c in 0..3 {
                        assert_eq!(
                            out[c].to_array()[l].to_bits(),
                            one[c].to_bits(),
                            "{} at ({}, {}) coefficient {c}",
                            p.name(),
                            x[l],
                            z[l]
                        );
                    }
                }
            }
        }
    }

    fn with_each<R>(p: &Polar, f: impl Fn(&dyn PolarEvalDyn) -> R) -> R {
        match p {
            Polar::Dickinson1999(p) => f(p),
            Polar::Dickinson1999Smooth(p) => f(p),
            Polar::Sinusoidal(p) => f(p),
            Polar::Table(p) => f(p),
        }
    }

    /// The two entry points of [`PolarEval`] behind one object type.
    trait PolarEvalDyn {
        fn one(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3];
        fn group(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3];
    }

    impl<P: PolarEval> PolarEvalDyn for P {
        fn one(&self, wx: f64, wz: f64, w2: f64) -> [f64; 3] {
            self.eval(wx, wz, w2)
        }
        fn group(&self, wx: Lanes, wz: Lanes, w2: Lanes) -> [Lanes; 3] {
            self.eval_lanes(wx, wz, w2)
        }
    }

    #[test]
    fn table_errors_name_the_line() {
        let p = Path::new("t.csv");
        let e =
            TablePolar::parse("alpha_deg,cl,cd\n-180,0,1\n0,0,NaN\n180,0,1\n", p, 0.0).unwrap_err();
        assert!(e.to_string().contains("line 3"), "{e}");
        let e = TablePolar::parse("-180,0,1\n10,0,1\n5,0,1\n180,0,1\n", p, 0.0).unwrap_err();
        assert!(
            e.to_string().contains("line 3") && e.to_string().contains("increase"),
            "{e}"
        );
        let e = TablePolar::parse("-180,0,1\n10,0,1\n10,0,1\n180,0,1\n", p, 0.0).unwrap_err();
        assert!(e.to_string().contains("duplicate"), "{e}");
        let e = TablePolar::parse("-90,0,1\n90,0,1\n", p, 0.0).unwrap_err();
        assert!(e.to_string().contains("full circle"), "{e}");
    }

    #[test]
    fn table_interpolates_and_folds() {
        let p = Path::new("t.csv");
        let t = TablePolar::parse("0,0,0\n90,1,2\n", p, -0.02).unwrap();
        let [cl, cd, cm] = t.eval(1.0, 1.0, 2.0);
        assert_relative_eq!(cl, 0.5, epsilon = 1e-12);
        assert_relative_eq!(cd, 1.0, epsilon = 1e-12);
        assert_eq!(cm, -0.02);
        let [cl, _, _] = t.eval(-1.0, 1.0, 2.0); // 135° folds to 45°, lift flips
        assert_relative_eq!(cl, -0.5, epsilon = 1e-12);
        // Non-uniform table with its own C_m.
        let t =
            TablePolar::parse("-180,0,1,0\n0,0,1,0.1\n30,1,1,0.2\n180,0,1,0\n", p, 0.0).unwrap();
        let [cl, _, cm] = t.eval(15f64.to_radians().cos(), 15f64.to_radians().sin(), 1.0);
        assert_relative_eq!(cl, 0.5, epsilon = 1e-9);
        assert_relative_eq!(cm, 0.15, epsilon = 1e-9);
    }
}
