//! Published values of the 2019 thesis and the reference values of the
//! physics reference (docs/MODEL.md), for side-by-side comparison in reports.
//!
//! These are facts quoted for comparison, never used as results.

/// Thesis Table 2.1: part masses [rho_s c³] as printed (4 decimals).
pub mod table_2_1 {
    /// Quarter-circle wing mass `m_w1`.
    pub const M_W1: f64 = 0.0027;
    /// Trapezium wing mass `m_w2`.
    pub const M_W2: f64 = 0.0028;
    /// Nut mass.
    pub const M_NUT: f64 = 0.0498;
    /// Rod mass.
    pub const M_LER: f64 = 0.0061;
    /// Total mass.
    pub const M_S: f64 = 0.0615;
    /// CG in C as printed.
    pub const CG: [f64; 2] = [-0.0186, 0.1915];
}

/// Thesis Table 2.2: published inertia [rho_s c⁵] (not consistent with the
/// thesis's own geometry; MODEL §10.3).
pub mod table_2_2 {
    /// Chordwise principal moment.
    pub const I_PX: f64 = 0.0201;
    /// Spanwise principal moment.
    pub const I_PY: f64 = 0.0017;
    /// Normal principal moment.
    pub const I_PZ: f64 = 0.0215;
    /// Principal angle [deg].
    pub const GAMMA_DEG: f64 = 9.5797;
}

/// Thesis Table 3.1, "present simulation (with LER)": steady values. The
/// pitch is given in this project's sign convention (MODEL §10.7).
pub mod table_3_1 {
    /// Descent speed [sqrt(g c)].
    pub const W_D: f64 = 2.48;
    /// Spin rate [sqrt(g/c)].
    pub const OMEGA: f64 = 4.41;
    /// Tip speed ratio.
    pub const LAMBDA: f64 = 3.52;
    /// Coning [deg].
    pub const BETA_DEG: f64 = 12.01;
    /// Pitch [deg].
    pub const THETA_DEG: f64 = -20.40;
    /// Radius of gyration [c].
    pub const R_G: f64 = 0.016;
}

/// MODEL §8: the steady state of the `thesis` preset found by two
/// independent implementations of the specification.
pub mod model_8 {
    /// Descent speed.
    pub const W_D: f64 = 2.79260;
    /// Spin rate.
    pub const OMEGA: f64 = 3.54054;
    /// Coning [deg].
    pub const BETA_DEG: f64 = 17.023;
    /// Pitch [deg].
    pub const THETA_DEG: f64 = -17.128;
    /// Tip speed ratio.
    pub const LAMBDA: f64 = 2.5386;
}
