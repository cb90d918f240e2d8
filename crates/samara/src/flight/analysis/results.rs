//! What the analysis of a run concludes: the outcome and regime, the
//! steady averages over whole revolutions, their window and amplitudes.

use serde::Serialize;

/// Outcome of a run (MODEL §7.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
    /// Spinning with bounded attitude.
    Autorotating,
    /// Tumbling, spin lost or too few revolutions.
    NotAutorotating,
    /// The state went non-finite.
    Diverged,
}

impl Outcome {
    /// The JSON/CSV spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Outcome::Autorotating => "autorotating",
            Outcome::NotAutorotating => "not_autorotating",
            Outcome::Diverged => "diverged",
        }
    }
}

/// Kind of autorotation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Regime {
    /// The last two revolution averages agree within the tolerance.
    Steady,
    /// Bounded but not converged (decaying transient or sustained wobble).
    Oscillating,
}

impl Regime {
    /// The JSON/CSV spelling.
    pub fn as_str(self) -> &'static str {
        match self {
            Regime::Steady => "steady",
            Regime::Oscillating => "oscillating",
        }
    }
}

/// Time averages over a window (trapezoidal).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Means {
    /// Descent speed.
    pub w_d: f64,
    /// Spin rate.
    pub omega: f64,
    /// `r_t Ω̄ / w̄_d`.
    pub lambda: f64,
    /// Coning [deg].
    pub beta_deg: f64,
    /// Pitch [deg].
    pub theta_deg: f64,
    /// Radius of gyration [c] (none if undefined somewhere in the window).
    pub r_gyration: Option<f64>,
    /// `|ω|`.
    pub omega_abs: f64,
    /// Mean force coefficients in B.
    pub cf: [Option<f64>; 3],
    /// Mean moment coefficients in B.
    pub cm: [Option<f64>; 3],
}

/// Peak-to-peak amplitudes over a window.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Amplitude {
    /// Descent speed.
    pub w_d: f64,
    /// Spin rate.
    pub omega: f64,
    /// Coning [deg].
    pub beta_deg: f64,
    /// Pitch [deg].
    pub theta_deg: f64,
}

/// The judged window at the end of a run.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Window {
    /// Start time.
    pub t_start: f64,
    /// End time.
    pub t_end: f64,
    /// Revolutions inside it.
    pub revolutions: f64,
    /// Means over it.
    pub mean: Means,
    /// Peak-to-peak amplitudes over it.
    pub amplitude: Amplitude,
    /// Smallest tip speed ratio (none if undefined somewhere).
    pub min_lambda: Option<f64>,
    /// Largest `|β|` [deg].
    pub max_abs_beta_deg: f64,
}

/// Steady values: averages over the last `K` revolutions.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Steady {
    /// Descent speed.
    pub w_d: f64,
    /// Spin rate.
    pub omega: f64,
    /// Tip speed ratio `r_t Ω̄/w̄_d`.
    pub lambda: f64,
    /// Coning [deg].
    pub beta_deg: f64,
    /// Pitch [deg].
    pub theta_deg: f64,
    /// Radius of gyration [c].
    pub r_gyration: Option<f64>,
    /// Total revolutions completed in the run.
    pub revolutions: f64,
    /// Revolutions averaged over (`K`).
    pub averaged_revolutions: usize,
    /// Start of the averaging window.
    pub t_start: f64,
    /// End of the averaging window.
    pub t_end: f64,
    /// `|ω|`.
    pub omega_abs: f64,
    /// Mean force coefficients in B.
    pub cf: [Option<f64>; 3],
    /// Mean moment coefficients in B.
    pub cm: [Option<f64>; 3],
    /// Relative change of the last two revolution averages of `w_d`.
    pub w_d_change: f64,
    /// Relative change of the last two revolution averages of `Ω`.
    pub omega_change: f64,
}

/// The judgement of a run.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Outcome.
    pub outcome: Outcome,
    /// Why it is not autorotating or diverged (none when autorotating).
    pub reason: Option<String>,
    /// Steady or oscillating, when autorotating.
    pub regime: Option<Regime>,
    /// Time the run ended.
    pub t_final: f64,
    /// Revolutions completed.
    pub revolutions: f64,
    /// Steady values (only when autorotating: a tumbling seed's averages are
    /// not physical, MODEL §10.8).
    pub steady: Option<Steady>,
    /// The judged window (its means are labelled as such, never steady).
    pub window: Option<Window>,
    /// Why the run ended before `t_end`, if it did.
    pub early_stop: Option<String>,
}
